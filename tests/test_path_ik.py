"""IK along a dense path at its key waypoints: every waypoint within the tolerance on a
separately built model, the last exact, far fewer solves, and the failures of a dense solve."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.benchmarks.dmp import demonstration
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.ik import IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.path_ik import (
    PATH_TOLERANCE,
    _Path,
    least_squares,
    solve_keyed_path,
)
from robobasis.core.learning.skills import Skill

from ._closed_form import one_step_at_a_time


def _rollout_in_base(registry: RobotRegistry, name: str) -> tuple[Any, np.ndarray, np.ndarray]:
    """A skill's rollout (the benchmark's demonstration) from home to a target, base frame."""
    robot = registry.robot(name)
    model = robot.model
    home = robot.adapter.home_configuration(model)
    start = model.fk(home)
    t, x = demonstration()
    skill = Skill.fit("wave", t, x, None, teacher="hp3jc")
    goal = start.translation + np.array([0.05, 0.05, -0.05])  # the dense solve succeeds too
    rollout = skill.rollout(start, goal, start.rotation)
    return robot, rollout.positions, rollout.rotations


class _Counting:
    """Counts the solver's path steps (the IK solves)."""

    def __init__(self, solver: IKSolver) -> None:
        self.solves = 0
        original = solver._path_step

        def counted(*args: Any) -> Any:
            self.solves += 1
            return original(*args)

        solver._path_step = counted  # type: ignore[method-assign, assignment]
        self._solver = solver

    def close(self) -> None:
        del self._solver._path_step  # the class's method again


def _keyed_solver(solver: IKSolver) -> IKSolver:
    """solver, or the numeric one on its model where solver solves whole paths at once (the
    UR5's closed form, which takes no keys): what a test of the keys' machinery needs."""
    dense = type(solver)._solve_dense is not IKSolver._solve_dense
    return LevenbergMarquardtIK(solver.model) if dense else solver


@pytest.mark.parametrize("name", ["ur5", "baxter", "hp3jc"])
def test_every_waypoint_is_within_the_tolerance_and_the_last_exact(
    registry: RobotRegistry, name: str
) -> None:
    """Along a skill's rollout (~1500 waypoints) every waypoint's tool pose, on a Pinocchio
    model built separately from the URDF, is within 0.1 mm and 1 mrad, the last within
    1e-6; the joints stay inside the limits and move less than 0.05 rad between waypoints;
    IK ran at under a twentieth of the waypoints (the Hermite curves between keys)."""
    robot, positions, rotations = _rollout_in_base(registry, name)
    model = robot.model
    counter = _Counting(robot.ik)
    try:
        result = solve_keyed_path(
            robot.ik, positions, rotations, robot.adapter.home_configuration(model)
        )
    finally:
        counter.close()
    assert result.success, result.reason
    joints = result.joints
    assert joints.shape == (len(positions), model.dof)
    check = IndependentFK(model)
    for k, q in enumerate(joints):
        pose = check.pose(q)
        assert np.linalg.norm(pose.translation - positions[k]) <= PATH_TOLERANCE[0]
        assert np.linalg.norm(pin.log3(pose.rotation.T @ rotations[k])) <= PATH_TOLERANCE[1]
    last = check.pose(joints[-1])
    assert np.linalg.norm(last.translation - positions[-1]) < 1e-6
    assert all(model.within_limits(q) for q in joints)
    assert np.abs(np.diff(joints, axis=0)).max() < 0.05
    assert counter.solves < len(positions) / 20


@pytest.mark.parametrize("name", ["ur5", "baxter"])
def test_a_graded_rollout_is_solved_on_its_own_times(registry: RobotRegistry, name: str) -> None:
    """A rollout thinned to graded blocks (dense where it moves, sparse where it settles)
    and solved with its times: every waypoint within the tolerance on a separately built
    model, the last exact, the joints inside the limits, with fewer IK solves than when the
    waypoints are taken as evenly timed (the curves between keys follow the path's timing).
    Given its indices as times, an evenly spaced path gets the joints it gets without
    times, bit for bit."""
    from robobasis.core.kinematics.path_ik import in_tolerances
    from robobasis.core.kinematics.polyline import graded

    robot, positions, rotations = _rollout_in_base(registry, name)
    model, home = robot.model, robot.adapter.home_configuration(robot.model)
    solver = _keyed_solver(robot.ik)
    times = np.arange(len(positions), dtype=float) * 0.004
    kept = graded(times, in_tolerances(positions, rotations), 0.15)
    assert len(kept) < len(positions) / 4
    solves = []
    for timing in (times[kept], None):
        counter = _Counting(solver)
        try:
            result = solve_keyed_path(solver, positions[kept], rotations[kept], home, times=timing)
        finally:
            counter.close()
        solves.append(counter.solves)
    assert solves[0] < solves[1], solves
    result = solve_keyed_path(solver, positions[kept], rotations[kept], home, times=times[kept])
    assert result.success, result.reason
    check = IndependentFK(model)
    for q, p, R in zip(result.joints, positions[kept], rotations[kept], strict=True):
        pose = check.pose(q)
        assert np.linalg.norm(pose.translation - p) <= PATH_TOLERANCE[0]
        assert np.linalg.norm(pin.log3(pose.rotation.T @ R)) <= PATH_TOLERANCE[1]
        assert model.within_limits(q)
    assert np.linalg.norm(check.pose(result.joints[-1]).translation - positions[-1]) < 1e-6
    even = solve_keyed_path(solver, positions[::3], rotations[::3], home)
    indexed = solve_keyed_path(
        solver,
        positions[::3],
        rotations[::3],
        home,
        times=np.arange(len(positions[::3]), dtype=float),
    )
    assert np.array_equal(even.joints, indexed.joints)


def test_times_that_do_not_fit_the_path_are_refused(registry: RobotRegistry) -> None:
    """Times of the wrong length, or not increasing, are refused by name before any IK."""
    from robobasis.core.errors import InvalidValue

    robot, positions, rotations = _rollout_in_base(registry, "ur5")
    home = robot.adapter.home_configuration(robot.model)
    with pytest.raises(InvalidValue, match="a path of 5 waypoints needs 5 times, got shape"):
        solve_keyed_path(robot.ik, positions[:5], rotations[:5], home, times=np.arange(4.0))
    for bad in ([0.0, 1.0, 1.0, 2.0, 3.0], [0.0, 1.0, np.nan, 2.0, 3.0]):
        with pytest.raises(InvalidValue, match="finite and increase"):
            solve_keyed_path(robot.ik, positions[:5], rotations[:5], home, times=np.array(bad))


def test_a_tight_tolerance_adds_keys_until_it_holds(registry: RobotRegistry) -> None:
    """At 1 um and 10 urad the interpolation between the first keys misses: the worst
    waypoints become keys until every waypoint is within the tolerance."""
    robot, positions, rotations = _rollout_in_base(registry, "ur5")
    solver = _keyed_solver(robot.ik)
    tight = (1e-6, 1e-5)
    loose = solve_keyed_path(
        solver, positions, rotations, robot.adapter.home_configuration(robot.model)
    )
    result = solve_keyed_path(
        solver,
        positions,
        rotations,
        robot.adapter.home_configuration(robot.model),
        tolerance=tight,
    )
    assert result.success and loose.success
    check = IndependentFK(robot.model)
    worst = max(
        np.linalg.norm(check.pose(q).translation - p)
        for q, p in zip(result.joints, positions, strict=True)
    )
    assert worst <= tight[0] * (1 + 1e-6)
    worst_loose = max(
        np.linalg.norm(check.pose(q).translation - p)
        for q, p in zip(loose.joints, positions, strict=True)
    )
    assert worst_loose > tight[0]  # the default tolerance did leave room


def test_a_waypoint_out_of_reach_fails_the_path_there(registry: RobotRegistry) -> None:
    """A straight line leaving the UR5's workspace fails at a waypoint beyond its reach
    (1 m from the base or more), with the solutions of the keys before it."""
    robot = registry.robot("ur5")
    model = robot.model
    home = robot.adapter.home_configuration(model)
    start = model.fk(home)
    s = np.linspace(0.0, 1.0, 200)[:, None]
    positions = start.translation + s * np.array([1.5, 0.0, 0.0])
    result = solve_keyed_path(robot.ik, positions, None, home)
    assert not result.success and result.failed_index is not None
    assert np.linalg.norm(positions[result.failed_index]) > 0.8
    assert result.joints.shape[1] == model.dof


def test_a_curve_that_leaves_the_limits_between_keys_gets_a_key_there(
    registry: RobotRegistry, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Keys inside the limits whose velocities would carry the curve past a joint's upper
    limit between them: the first waypoint beyond it is named, to become a key, and none
    is named where the curve stays inside."""
    robot = registry.robot("ur5")
    model = robot.model
    upper = model.limits.upper
    n = 11
    positions = np.zeros((n, 3))
    rotations = np.broadcast_to(np.eye(3), (n, 3, 3))
    path = _Path(model, positions, rotations, True, PATH_TOLERANCE, np.arange(n, dtype=float))
    near = upper - 0.01
    solved = {0: near, n - 1: near}
    monkeypatch.setattr(
        path,
        "velocities",
        lambda keys, solved: np.array(
            [np.full(model.dof, 0.05 if k == 0 else -0.05) for k in keys]
        ),
    )
    joints = np.zeros((n, model.dof))
    off = path.fill_and_check(joints, [(0, n - 1)], solved)
    beyond = np.flatnonzero((joints[1 : n - 1] > upper).any(axis=1))
    assert beyond.size and off == {0: 1 + int(beyond[0])}
    monkeypatch.setattr(path, "velocities", lambda keys, solved: np.zeros((len(keys), model.dof)))
    still = np.zeros((n, model.dof))
    path.fill_and_check(still, [(0, n - 1)], solved)
    assert np.allclose(still[1 : n - 1], near)  # equal keys at rest: the curve stays there


@pytest.mark.parametrize(
    ("name", "position_only"), [("ur5", False), ("baxter", False), ("baxter", True)]
)
def test_key_velocities_are_the_least_squares_joint_rates_of_the_path(
    registry: RobotRegistry, name: str, position_only: bool
) -> None:
    """Each key's joint velocity is numpy's lstsq of its Jacobian against the path's own
    velocity there (central differences of the waypoints over their times, evenly spaced or
    not; the rotation's by its log), the keys solved together as they come, each once."""
    model = registry.robot(name).model
    rng = np.random.default_rng(5)
    q0, q1 = model.random_configuration(rng), model.random_configuration(rng)
    s = np.linspace(0.0, 1.0, 200)[:, None]
    joints = q0 + (q1 - q0) * (3 * s**2 - 2 * s**3)
    poses = model.fk_many(joints)
    for times in (np.arange(200.0), np.cumsum(rng.uniform(0.001, 0.05, 200))):
        path = _Path(model, poses[:, :3, 3], poses[:, :3, :3], position_only, PATH_TOLERANCE, times)
        _check_key_velocities(model, path, joints, poses, times, position_only)


def _check_key_velocities(
    model: Any,
    path: _Path,
    joints: np.ndarray,
    poses: np.ndarray,
    times: np.ndarray,
    position_only: bool,
) -> None:
    keys = [0, 17, 60, 61, 150, 199]
    solved = {k: joints[k] for k in keys}
    first = path.velocities(keys[:3], solved)
    got = np.vstack([first, path.velocities(keys, solved)[3:]])
    for k, velocity in zip(keys, got, strict=True):
        a, b = max(k - 1, 0), min(k + 1, 199)
        span = times[b] - times[a]
        twist = (poses[b, :3, 3] - poses[a, :3, 3]) / span
        J = model.jacobian(joints[k])
        if position_only:
            J = J[:3]
        else:
            turn = pin.log3(poses[b, :3, :3] @ poses[a, :3, :3].T) / span
            twist = np.concatenate([twist, turn])
        expected = np.linalg.lstsq(J, twist, rcond=1e-9)[0]
        assert np.allclose(velocity, expected, rtol=1e-9, atol=1e-12), k


@pytest.mark.parametrize("shape", [(6, 7), (3, 6), (6, 6), (6, 5)])
def test_stacked_least_squares_is_lstsq_row_by_row(shape: tuple[int, int]) -> None:
    """least_squares of stacks mixing well conditioned rows, rows conditioned up to 1e7
    and rank-deficient ones (a singular value 0 or below rcond) is numpy's lstsq with
    rcond 1e-9 row by row, for wide (least-norm), square and tall systems; a stack of only
    rank-deficient rows too."""
    rng = np.random.default_rng(9)
    m, n = shape
    rank = min(m, n)
    conditions = [1.0, 10.0, 1e3, 1e5, 1e7, np.inf, 1e12]
    stacks = []
    for condition in conditions * 4:
        u, _ = np.linalg.qr(rng.normal(size=(m, m)))
        v, _ = np.linalg.qr(rng.normal(size=(n, n)))
        sigma = np.geomspace(1.0, 1.0 / condition if np.isfinite(condition) else 1.0, rank)
        if not np.isfinite(condition):
            sigma[-1] = 0.0
        stacks.append((u[:, :rank] * sigma) @ v[:, :rank].T * rng.uniform(0.1, 3.0))
    J = np.array(stacks)
    b = rng.normal(size=(len(J), m))
    # all the rows, then the rank-deficient ones alone (no usable inverse at all)
    for rows, rhs in ((J, b), (J[5::7], b[5::7])):
        got = least_squares(rows, rhs)
        for Jk, bk, xk in zip(rows, rhs, got, strict=True):
            expected = np.linalg.lstsq(Jk, bk, rcond=1e-9)[0]
            scale = max(np.abs(expected).max(), 1.0)
            assert np.allclose(xk, expected, rtol=0, atol=1e-7 * scale)


def _poses(positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    """N x 4 x 4 poses of positions and rotations."""
    poses = np.zeros((len(positions), 4, 4))
    poses[:, :3, :3], poses[:, :3, 3], poses[:, 3, 3] = rotations, positions, 1.0
    return poses


def test_a_closed_form_solves_every_waypoint_as_single_steps_do(
    registry: RobotRegistry,
) -> None:
    """The UR5's keyed path solves every waypoint by its closed form: along a skill's
    rollout the joints are those of single steps one after another (1e-12 rad), each
    waypoint met within 1e-6 m and 1e-6 rad on a separately built model; a line out of the
    arm's reach fails where the single steps fail, for the same reason, with the same
    solutions before."""
    robot, positions, rotations = _rollout_in_base(registry, "ur5")
    model, home = robot.model, robot.adapter.home_configuration(robot.model)
    keyed = solve_keyed_path(robot.ik, positions, rotations, home)
    dense = one_step_at_a_time(robot.ik, _poses(positions, rotations), home)
    assert keyed.success and dense.success
    assert np.allclose(keyed.joints, dense.joints, atol=1e-12, rtol=0)
    check = IndependentFK(model)
    for q, p, R in zip(keyed.joints, positions, rotations, strict=True):
        pose = check.pose(q)
        assert np.linalg.norm(pose.translation - p) < 1e-6
        assert np.linalg.norm(pin.log3(pose.rotation.T @ R)) < 1e-6
    start = model.fk(home)
    line = start.translation + np.linspace(0.0, 1.0, 60)[:, None] * np.array([1.5, 0.0, 0.0])
    turn = np.broadcast_to(start.rotation, (60, 3, 3))
    keyed = solve_keyed_path(robot.ik, line, turn, home)
    dense = one_step_at_a_time(robot.ik, _poses(line, turn), home)
    assert not keyed.success and not dense.success
    assert keyed.failed_index == dense.failed_index and keyed.reason == dense.reason
    assert keyed.failed_index is not None and np.linalg.norm(line[keyed.failed_index]) > 0.8
    assert np.allclose(keyed.joints, dense.joints, atol=1e-12, rtol=0)


def test_a_branch_switch_fails_the_dense_path_there(
    registry: RobotRegistry, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Where the continuous branch is gone from the closed form's answers (removed from
    waypoint 30 on), the nearest left is another arm posture: the keyed path of the UR5
    fails there with a joint jump, with the joints of the path before it, and solve_path
    (the same dense solve) says the same."""
    from robobasis.adapters.ur5.analytic_ik import URAnalyticIK

    robot = registry.robot("ur5")
    model = robot.model
    home = robot.adapter.home_configuration(model)
    path = home + np.linspace(0.0, 0.4, 50)[:, None] * np.array([1.0, 0.5, -0.5, 0.3, 0.2, 0.1])
    poses = model.fk_many(path)
    right = URAnalyticIK._branches_many

    def without_the_path_s(self: URAnalyticIK, targets: np.ndarray) -> np.ndarray:
        branches = right(self, targets)
        if len(targets) == len(path):  # the whole path's call
            for k in range(30, len(path)):
                gaps = np.abs((branches[k] - path[k] + np.pi) % (2 * np.pi) - np.pi).max(axis=1)
                branches[k, np.nanargmin(gaps)] = np.nan
        return branches

    monkeypatch.setattr(URAnalyticIK, "_branches_many", without_the_path_s)
    keyed = solve_keyed_path(robot.ik, poses[:, :3, 3], poses[:, :3, :3], home)
    dense = robot.ik.solve_path([pin.SE3(T) for T in poses], home)
    assert not keyed.success and keyed.failed_index == 30 and "joint jump" in keyed.reason
    assert (keyed.failed_index, keyed.reason) == (dense.failed_index, dense.reason)
    assert np.allclose(keyed.joints, path[:30], atol=1e-6)
