"""The UR5 adapter: example-robot-data's URDF and its closed-form IK."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.adapters.ur5 import UR5Adapter
from robobasis.adapters.ur5.analytic_ik import (
    _BASE_LINK_T_DH,
    UR5_GEOMETRY,
    URAnalyticIK,
    ur_ik_branches,
)
from robobasis.core.kinematics.dh import dh_forward_kinematics
from robobasis.core.kinematics.ik import IKResult, LevenbergMarquardtIK
from robobasis.core.kinematics.model import RobotModel
from robobasis.schemas.dh import DHJoint, DHTable

from ._closed_form import (
    assert_agrees_with_the_numeric_solver,
    assert_singular_wrists_solved_from_any_seed,
    one_step_at_a_time,
)


def _ur5_dh() -> DHTable:
    g = UR5_GEOMETRY
    rows = [
        (g.d1, 0, np.pi / 2),
        (0, g.a2, 0),
        (0, g.a3, 0),
        (g.d4, 0, np.pi / 2),
        (g.d5, 0, -np.pi / 2),
        (g.d6, 0, 0),
    ]
    return DHTable(
        joints=[
            DHJoint(name=f"j{i}", d=d, a=a, alpha=al, lower=-7, upper=7, velocity=3, effort=10)
            for i, (d, a, al) in enumerate(rows)
        ]
    )


def test_urdf_is_the_dh_chain_turned_by_pi(ur5_model: RobotModel, rng: np.random.Generator) -> None:
    """base_link -> tool0 equals Rz(pi) * (UR5 DH chain) for random configurations."""
    table = _ur5_dh()
    for _ in range(20):
        q = ur5_model.random_configuration(rng)
        expected = _BASE_LINK_T_DH.homogeneous @ dh_forward_kinematics(table, q)
        assert np.allclose(ur5_model.fk(q).homogeneous, expected, atol=1e-9)


def test_every_branch_reaches_the_pose(ur5_model: RobotModel, rng: np.random.Generator) -> None:
    """Every closed-form branch (up to 8; fewer near the workspace edge) has FK equal to the
    target, and the configuration the target came from is among them (mod 2 pi)."""
    counts = []
    for _ in range(50):
        q = ur5_model.random_configuration(rng)
        target = ur5_model.fk(q)
        dh_target = (_BASE_LINK_T_DH.inverse() * target).homogeneous
        branches = ur_ik_branches(dh_target, UR5_GEOMETRY)
        counts.append(branches.shape[0])
        for branch in branches:
            assert np.allclose(ur5_model.fk(branch).homogeneous, target.homogeneous, atol=1e-9)
        wrapped = np.mod(q + np.pi, 2 * np.pi) - np.pi
        assert (
            np.min(np.abs(np.mod(branches - wrapped + np.pi, 2 * np.pi) - np.pi).max(axis=1)) < 1e-7
        )
    assert max(counts) == 8


def test_closed_form_is_used_and_agrees_with_the_numeric_solver(rng: np.random.Generator) -> None:
    """The adapter supplies URAnalyticIK; both solvers find the branch next to the seed
    (branches lie >= 0.1 rad apart; near the stretched elbow the numeric solver meets the
    1e-6 m tolerance up to ~1e-4 rad in joint space)."""
    adapter = UR5Adapter()
    closed = adapter.make_ik_solver(adapter.model())
    assert isinstance(closed, URAnalyticIK)
    assert_agrees_with_the_numeric_solver(closed, rng, poses=20)


def _counted_path_steps(
    monkeypatch: pytest.MonkeyPatch, solver_class: type[LevenbergMarquardtIK]
) -> list[object]:
    """The arguments of every call of solver_class._path_step from now on (it still runs)."""
    calls: list[object] = []
    step = solver_class._path_step

    def counted(solver: LevenbergMarquardtIK, *args: Any) -> IKResult:
        calls.append(args)
        return step(solver, *args)

    monkeypatch.setattr(solver_class, "_path_step", counted)
    return calls


def test_a_path_is_followed_in_closed_form_on_the_continuous_branch(
    rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    """solve_path along a smooth joint path's poses: every waypoint from the closed form (no
    numeric step), the joints those of the path (1e-6 rad), as the numeric solver follows
    it (1e-3 rad); a position-only path takes the numeric step at every waypoint."""
    adapter = UR5Adapter()
    model = adapter.model()
    closed = adapter.make_ik_solver(model)
    lim = model.limits
    a, b = rng.uniform(lim.lower * 0.5, lim.upper * 0.5, (2, 6))
    path = a + np.linspace(0, 1, 60)[:, None] * (b - a)
    targets = [model.fk(q) for q in path]
    numeric_steps = _counted_path_steps(monkeypatch, LevenbergMarquardtIK)
    result = closed.solve_path(targets, path[0])
    assert result.success and not numeric_steps
    assert np.allclose(result.joints, path, atol=1e-6)
    position_only = closed.solve_path(targets, path[0], position_only=True)
    assert position_only.success and len(numeric_steps) == len(targets)
    monkeypatch.undo()
    numeric = LevenbergMarquardtIK(model).solve_path(targets, path[0])
    assert numeric.success and np.allclose(numeric.joints, path, atol=1e-3)


def test_the_batched_branches_are_the_scalar_ones(
    ur5_model: RobotModel, rng: np.random.Generator
) -> None:
    """Of random poses, _branches_many gives the scalar _branches in their order (to 1e-12
    rad: numpy's and math's trigonometry may differ in the last bit), NaN rows for the
    branches that do not exist; out of reach every row is NaN, and so at a stretched
    wrist (q5 = 0, where the scalar takes q6 from the seed) but nowhere else."""
    solver = URAnalyticIK(ur5_model)
    configurations = [ur5_model.random_configuration(rng) for _ in range(200)]
    for q in configurations[:40]:
        q[4] = 0.0
    targets = [ur5_model.fk(q) for q in configurations]
    targets.append(pin.SE3(np.eye(3), np.array([2.0, 0.0, 0.3])))
    batched = solver._branches_many(np.array([t.homogeneous for t in targets]))
    assert batched.shape == (len(targets), 8, 6)
    assert np.isnan(batched[-1]).all()
    left_to_the_seed = np.asarray(np.isnan(batched[:-1]).all(axis=(1, 2)))
    assert left_to_the_seed[:40].sum() >= 20 and not left_to_the_seed[40:].any()
    for target, rows in zip(targets[:-1], batched[:-1], strict=True):
        if np.isnan(rows).all():
            continue
        scalar = np.array(solver._branches(target, np.zeros(6))).reshape(-1, 6)
        existing = rows[~np.isnan(rows).any(axis=1)]
        assert existing.shape == scalar.shape
        assert np.allclose(existing, scalar, atol=1e-12, rtol=0)
        assert np.isnan(rows).all(axis=1).sum() == 8 - len(scalar)  # whole rows or none


def test_a_path_solved_at_once_is_the_chain_of_single_steps(
    ur5_model: RobotModel, rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    """_solve_dense along a path of poses (across half a turn of the wrist, a waypoint whose
    batched branches are wrong, so that FK sends it to the single step) equals _path_step
    taken waypoint after waypoint from the one before's solution (1e-12 rad)."""
    solver = URAnalyticIK(ur5_model)
    lim = ur5_model.limits
    a = rng.uniform(lim.lower * 0.4, lim.upper * 0.4)
    path = a + np.linspace(0, 1, 40)[:, None] * np.array([0.6, -0.4, 0.5, 0.8, 0.7, 4.0])
    poses = ur5_model.fk_many(path)
    right = URAnalyticIK._branches_many

    def wrong_at_seven(self: URAnalyticIK, targets: np.ndarray) -> np.ndarray:
        branches = right(self, targets)
        branches[7] += 0.05
        return branches

    monkeypatch.setattr(URAnalyticIK, "_branches_many", wrong_at_seven)
    single = _counted_path_steps(monkeypatch, URAnalyticIK)
    together = solver._solve_dense(poses, path[0], 0.25)
    assert together is not None and together.success
    assert len(single) == 1  # the wrong waypoint only
    one_by_one = one_step_at_a_time(solver, poses, path[0])
    assert one_by_one.success
    assert np.allclose(together.joints, one_by_one.joints, atol=1e-12, rtol=0)
    assert np.allclose(together.joints, path, atol=1e-6)


def test_a_stretched_wrist_is_solved_from_any_seed(
    ur5_model: RobotModel, rng: np.random.Generator
) -> None:
    """Poses with the wrist stretched (q5 = 0, where q6 is free and the closed form takes
    the seed's) are solved from random seeds, checked on a separately built model: where
    the seed's q6 fits no branch, the numeric solver takes over instead of the pose being
    called out of reach (7 of 300 were, before)."""
    assert_singular_wrists_solved_from_any_seed(URAnalyticIK(ur5_model), rng, 150)


def test_other_tool_frame_falls_back_to_the_numeric_solver() -> None:
    """With the tool frame moved to ee_link the closed form no longer applies."""
    adapter = UR5Adapter()
    solver = adapter.make_ik_solver(adapter.model().with_tool_frame("ee_link"))
    assert type(solver) is LevenbergMarquardtIK


def test_out_of_reach_names_the_reason(ur5_model: RobotModel) -> None:
    """A pose 2 m away: the closed form says out of reach, and nothing moves out of limits."""
    result = URAnalyticIK(ur5_model).solve_pose(pin.SE3(np.eye(3), np.array([2.0, 0, 0.3])))
    assert not result.success and result.reason == "unreachable: out of reach"
