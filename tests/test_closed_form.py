"""The closed-form IK template: the branch nearest the seed, shifted into the limits."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest
from robobasis.adapters.ur5 import UR5Adapter
from robobasis.adapters.ur5.analytic_ik import URAnalyticIK
from robobasis.core.kinematics.closed_form import (
    chained_nearest,
    nearest_within_limits,
    nearest_within_limits_many,
)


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


def _random_branches(rng: np.random.Generator, rows: int, count: int, n: int) -> np.ndarray:
    """rows x count x n branches in [-pi, pi), about a fifth of them absent (NaN), with
    joints exactly half a turn from 0 here and there (the tie)."""
    branches = rng.uniform(-math.pi, math.pi, (rows, count, n))
    branches[rng.random((rows, count)) < 0.2] = np.nan
    ties = rng.random(branches.shape) < 0.05
    branches[ties] = rng.choice([math.pi, -math.pi], int(ties.sum()))
    return branches


def _scalar_or_nan(
    row: np.ndarray, seed: np.ndarray, lower: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """The scalar pick of a row's existing branches, NaN where none fits."""
    pick = nearest_within_limits(row[~np.isnan(row).any(axis=1)], seed, lower, upper)
    return np.full(len(seed), np.nan) if pick is None else pick


def test_the_batched_picks_are_the_scalar_ones_to_the_bit(rng: np.random.Generator) -> None:
    """Row by row, nearest_within_limits_many picks what nearest_within_limits picks from
    the existing branches, bit for bit, and says where none fits (limits narrower and
    wider than a turn, absent branches, seeds at 0 for the half-turn tie)."""
    for _ in range(40):
        n = int(rng.integers(1, 8))
        lower = -rng.uniform(0.5, 7.0, n)
        upper = rng.uniform(0.5, 7.0, n)
        branches = _random_branches(rng, 50, int(rng.integers(1, 9)), n)
        seeds = rng.uniform(lower, upper, (50, n))
        seeds[::7] = 0.0
        picks, found = nearest_within_limits_many(branches, seeds, lower, upper)
        expected = np.array(
            [_scalar_or_nan(b, s, lower, upper) for b, s in zip(branches, seeds, strict=True)]
        )
        assert np.array_equal(found, ~np.isnan(expected).any(axis=1))
        assert np.array_equal(picks, expected, equal_nan=True)


def test_the_chained_picks_are_the_scalar_chain_to_the_bit(rng: np.random.Generator) -> None:
    """Along random walks that wrap past half a turn and switch branches, chained_nearest
    gives each row's scalar pick from the row before's (the first from the seed), bit for
    bit, and stops before the first row where no branch fits."""
    n, count = 6, 8
    lower, upper = np.full(n, -2 * math.pi), np.full(n, 2 * math.pi)
    lower[2], upper[2] = -math.pi, math.pi  # a joint whose limits the walk leaves
    for trial in range(30):
        walk = np.cumsum(rng.normal(0, 0.15, (60, n)), axis=0)
        branches = (
            np.mod(
                walk[:, None, :]
                + rng.uniform(-3, 3, (1, count, n)) * (np.arange(count) > 0)[:, None]
                + math.pi,
                2 * math.pi,
            )
            - math.pi
        )
        branches[rng.random((60, count)) < 0.1] = np.nan  # branches come and go
        if trial % 3 == 0:
            branches[40] = np.nan  # a row where nothing exists
        seed = walk[0] + rng.normal(0, 0.01, n)
        seed = np.clip(seed, lower, upper)
        expected = []
        previous = seed
        for row in branches:
            pick = _scalar_or_nan(row, previous, lower, upper)
            if np.isnan(pick).any():
                break
            expected.append(pick)
            previous = pick
        chained = chained_nearest(branches, seed, lower, upper)
        assert np.array_equal(chained, np.array(expected).reshape(-1, n))
        if trial % 3 == 0:
            assert len(chained) <= 40


def test_a_wrong_closed_form_never_reaches_a_path_or_a_pose(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A closed form that returns a wrong branch (every joint off by 0.05 rad, one pose at a
    time or many at once) is caught by FK: a path's steps fall back to the numeric solver
    and still meet the path, and a single solve is reported unreachable instead of
    succeeding."""
    adapter = UR5Adapter()
    model = adapter.model()
    solver = adapter.make_ik_solver(model)
    assert isinstance(solver, URAnalyticIK)
    right = URAnalyticIK._branches

    def wrong(self: URAnalyticIK, target: pin.SE3, seed: np.ndarray) -> list[tuple[float, ...]]:
        return [tuple(v + 0.05 for v in row) for row in right(self, target, seed)]

    right_many = URAnalyticIK._branches_many

    def wrong_many(self: URAnalyticIK, targets: np.ndarray) -> np.ndarray:
        return right_many(self, targets) + 0.05

    monkeypatch.setattr(URAnalyticIK, "_branches", wrong)
    monkeypatch.setattr(URAnalyticIK, "_branches_many", wrong_many)
    home = adapter.home_configuration(model)
    path = home + np.linspace(0, 0.3, 20)[:, None]
    targets = [model.fk(q) for q in path]
    result = solver.solve_path(targets, path[0])
    assert result.success and np.allclose(result.joints, path, atol=1e-4)
    single = solver.solve_pose(targets[5], path[4])
    assert not single.success
