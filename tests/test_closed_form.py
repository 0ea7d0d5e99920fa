"""The closed-form IK template: the branch nearest the seed, shifted into the limits."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest
from robobasis.adapters.ur5 import UR5Adapter
from robobasis.adapters.ur5.analytic_ik import URAnalyticIK
from robobasis.core.kinematics.closed_form import nearest_within_limits


def test_nearest_branch_respects_the_limits() -> None:
    """Branches are shifted by 2 pi toward the seed, and one leaving a limit is skipped."""
    branches = np.array([[3.0, 0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0]])
    lower, upper = -np.ones(6) * 3.5, np.ones(6) * 3.5
    seed = np.array([-3.2, 0, 0, 0, 0, 0])
    # 3.0 - 2 pi = -3.28 is nearest the seed and inside [-3.5, 3.5]
    nearest = nearest_within_limits(branches, seed, lower, upper)
    assert nearest is not None and np.isclose(nearest[0], 3.0 - 2 * np.pi)
    upper[0] = 0.4
    lower[0] = -0.4
    assert nearest_within_limits(branches, seed, lower, upper) is None


def test_the_nearest_branch_is_the_brute_force_s(rng: np.random.Generator) -> None:
    """Over random branches and limits wider than a turn, the pick equals trying every
    2 pi shift of every joint of every branch (the oracle), or None for both."""
    for _ in range(300):
        lower = -rng.uniform(1.0, 7.0, 3)
        upper = rng.uniform(1.0, 7.0, 3)
        seed = rng.uniform(lower, upper)
        branches = rng.uniform(-math.pi, math.pi, (int(rng.integers(0, 8)), 3))
        best, best_d = None, math.inf
        for row in branches:
            for shifts in itertools.product((-2, -1, 0, 1, 2), repeat=3):
                v = row + 2 * math.pi * np.array(shifts)
                d = float(((v - seed) ** 2).sum())
                if ((v >= lower) & (v <= upper)).all() and d < best_d:
                    best, best_d = v, d
        found = nearest_within_limits(branches, seed, lower, upper)
        assert (found is None) == (best is None)
        if best is not None:
            assert found is not None and np.allclose(found, best, atol=1e-12)


def test_half_a_turn_from_the_seed_turns_the_negative_way() -> None:
    """A joint exactly half a turn from the seed, whichever side of pi its rounding puts it,
    turns the negative way (the HP3JC's wrist at Table 5.1's first pose: +pi and -pi from
    home are equally near, and the demonstration's path depends on which)."""
    lower, upper = np.full(2, -4.0), np.full(2, 4.0)
    seed = np.zeros(2)
    for value in (math.pi, math.pi - 1e-12, -math.pi, -math.pi + 1e-12):
        found = nearest_within_limits([(value, 0.5)], seed, lower, upper)
        assert found is not None and np.isclose(found[0], -math.pi, atol=1e-9)
    # the positive way where the negative one would leave the limits
    found = nearest_within_limits([(math.pi, 0.5)], seed, np.array([-3.0, -4.0]), upper)
    assert found is not None and np.isclose(found[0], math.pi)


def test_a_wrong_closed_form_never_reaches_a_path_or_a_pose(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A closed form that returns a wrong branch (every joint off by 0.05 rad) is caught by
    FK: a path's steps fall back to the numeric solver and still meet the path, and a single
    solve is reported unreachable instead of succeeding."""
    adapter = UR5Adapter()
    model = adapter.model()
    solver = adapter.make_ik_solver(model)
    assert isinstance(solver, URAnalyticIK)
    right = URAnalyticIK._branches

    def wrong(self: URAnalyticIK, target: pin.SE3, seed: np.ndarray) -> list[tuple[float, ...]]:
        return [tuple(v + 0.05 for v in row) for row in right(self, target, seed)]

    monkeypatch.setattr(URAnalyticIK, "_branches", wrong)
    home = adapter.home_configuration(model)
    path = home + np.linspace(0, 0.3, 20)[:, None]
    targets = [model.fk(q) for q in path]
    result = solver.solve_path(targets, path[0])
    assert result.success and np.allclose(result.joints, path, atol=1e-4)
    single = solver.solve_pose(targets[5], path[4])
    assert not single.success
