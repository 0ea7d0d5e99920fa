"""IK: round trips, limits never violated, unreachable targets, redundancy along a path."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics import ik as ik_module
from robobasis.core.kinematics.ik import IKOptions, IKResult, IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.seed_table import seed_table


def test_pose_round_trip_on_random_reachable_poses(
    adapter: RobotAdapter, rng: np.random.Generator
) -> None:
    """50 random poses (FK of random in-limit configurations), random seeds: all solved."""
    model = adapter.model()
    ik = adapter.make_ik_solver(model)
    for _ in range(50):
        target = model.fk(model.random_configuration(rng))
        result = ik.solve_pose(target, model.random_configuration(rng))
        assert result.success, result.reason
        assert result.position_error < 1e-5 and result.rotation_error < 1e-5
        assert model.within_limits(result.joints)
        assert np.allclose(model.fk(result.joints).homogeneous, target.homogeneous, atol=1e-5)


def test_position_round_trip(adapter: RobotAdapter, rng: np.random.Generator) -> None:
    """Position-only IK reaches random reachable positions and reports rotation error 0."""
    model = adapter.model()
    ik = adapter.make_ik_solver(model)
    for _ in range(30):
        position = model.fk(model.random_configuration(rng)).translation
        result = ik.solve_position(position, model.random_configuration(rng))
        assert result.success, result.reason
        assert result.position_error < 1e-5 and result.rotation_error == 0.0
        assert model.within_limits(result.joints)


def test_target_reachable_only_outside_the_limits_fails_inside_them(
    hp3jc_model: RobotModel,
) -> None:
    """A pose that needs joint_l beyond its limit is a failure, never out-of-limit joints."""
    # Joint limits narrower than the arm's reach: joint_l at 150 deg is outside [-110, 110].
    q = np.radians([20.0, 150.0, -30.0, 10.0, 40.0, 0.0])
    assert not hp3jc_model.within_limits(q)
    target = hp3jc_model.fk(q)
    ik = LevenbergMarquardtIK(hp3jc_model, IKOptions(time_budget=0.2))
    result = ik.solve_pose(target, np.zeros(6))
    assert hp3jc_model.within_limits(result.joints)
    if result.success:  # another in-limit configuration reaching the same pose is fine
        assert result.position_error < 1e-5
    else:
        assert result.reason.startswith("unreachable")


def test_ik_never_returns_joints_outside_the_limits(
    adapter: RobotAdapter, rng: np.random.Generator
) -> None:
    """Over reachable, unreachable and out-of-limit targets, every answer is inside the limits."""
    model = adapter.model()
    ik = adapter.make_ik_solver(model, IKOptions(time_budget=0.005))
    lim = model.limits
    for _ in range(30):
        wide = rng.uniform(lim.lower - 1.0, lim.upper + 1.0)
        target = model.fk(np.clip(wide, -2 * math.pi, 2 * math.pi))
        target.translation = target.translation * rng.uniform(0.5, 1.5)
        result = ik.solve_pose(target, rng.uniform(lim.lower, lim.upper))
        assert model.within_limits(result.joints), model.limit_violations(result.joints)


def test_unreachable_target_is_an_ordinary_failure(adapter: RobotAdapter) -> None:
    """A target 5 m away fails with reason 'unreachable' and joints inside the limits."""
    model = adapter.model()
    ik = adapter.make_ik_solver(model, IKOptions(time_budget=0.01))
    result = ik.solve_pose(pin.SE3(np.eye(3), np.array([5.0, 0.0, 0.0])))
    assert not result.success
    assert result.reason.startswith("unreachable")
    assert result.position_error > 3.0
    assert model.within_limits(result.joints)
    assert not ik.solve_position([5.0, 0, 0]).success


@pytest.mark.parametrize("position", [[np.nan, 0, 0], [np.inf, 0, 0], [0, 0]])
def test_invalid_target_is_reported_not_raised(
    ur5_model: RobotModel, position: list[float]
) -> None:
    """NaN, infinite or mis-shaped targets give a failed result naming the problem."""
    ik = LevenbergMarquardtIK(ur5_model)
    result = ik.solve_position(position)
    assert not result.success and result.reason.startswith(
        "invalid target: position must be 3 finite"
    )
    assert ur5_model.within_limits(result.joints)


def test_non_rotation_orientation_is_invalid(ur5_model: RobotModel) -> None:
    """A target whose rotation matrix is not orthonormal is an invalid target."""
    bad = pin.SE3(np.eye(3) * 2.0, np.array([0.3, 0.1, 0.3]))
    result = LevenbergMarquardtIK(ur5_model).solve_pose(bad)
    assert result.reason.startswith("invalid target: orientation is not a rotation")


def test_reflection_and_nan_orientations_are_invalid(ur5_model: RobotModel) -> None:
    """An orthonormal matrix with determinant -1 (a mirror) and a NaN entry are no rotation."""
    mirror = np.diag([1.0, 1.0, -1.0])
    nan = np.eye(3)
    nan[1, 2] = np.nan
    for rotation in (mirror, nan, -np.eye(3)):
        target = pin.SE3(np.eye(3), np.array([0.3, 0.1, 0.3]))
        target.rotation = rotation
        result = LevenbergMarquardtIK(ur5_model).solve_pose(target)
        assert result.reason.startswith("invalid target: orientation is not a rotation")
        assert not result.success


def test_rotation_rounded_within_the_tolerance_is_accepted(
    ur5_model: RobotModel, rng: np.random.Generator
) -> None:
    """A rotation whose entries carry 1e-8 of rounding (a pose read from a file) is solved."""
    q = ur5_model.random_configuration(rng)
    target = ur5_model.fk(q)
    rounded = pin.SE3(target)
    rounded.rotation = target.rotation + rng.uniform(-1e-8, 1e-8, (3, 3))
    result = LevenbergMarquardtIK(ur5_model, IKOptions(rotation_tolerance=1e-6)).solve_pose(
        rounded, q
    )
    assert not result.reason.startswith("invalid target")


def test_same_call_gives_the_same_answer(
    baxter_model: RobotModel, rng: np.random.Generator
) -> None:
    """Restarts use a fixed seed: repeated calls return identical joints."""
    ik = LevenbergMarquardtIK(baxter_model)
    target = baxter_model.fk(baxter_model.random_configuration(rng))
    seed = baxter_model.random_configuration(rng)
    first, second = ik.solve_pose(target, seed), ik.solve_pose(target, seed)
    assert np.array_equal(first.joints, second.joints)


def _needs_restarts(
    model: RobotModel, ik: IKSolver, rng: np.random.Generator
) -> tuple[pin.SE3, np.ndarray, IKResult]:
    """A reachable target and a seed whose first attempt fails (the solve restarts)."""
    for _ in range(100):
        target = model.fk(model.random_configuration(rng))
        seed = model.random_configuration(rng)
        result = ik.solve_pose(target, seed)
        if result.success and result.restarts >= 2:
            return target, seed, result
    pytest.fail("no target among 100 needed two restarts")


class _SlowClock:
    """The ik module's `time`, on a machine where every reading of perf_counter is a second
    after the last (the process's own time module stays as it is)."""

    def __init__(self) -> None:
        self.now = 0.0

    def perf_counter(self) -> float:
        self.now += 1.0
        return self.now


def test_the_answer_does_not_depend_on_the_machines_speed(
    baxter_model: RobotModel, rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With the default options the search is bounded by attempts, not by the clock: on a
    machine where every attempt seems to take a second, a target that needs restarts gets
    the same joints as on this one."""
    ik = LevenbergMarquardtIK(baxter_model)
    assert ik.options.time_budget is None
    target, seed, here = _needs_restarts(baxter_model, ik, rng)
    monkeypatch.setattr("robobasis.core.kinematics.ik.time", _SlowClock())
    slow = ik.solve_pose(target, seed)
    assert slow.success and slow.restarts == here.restarts
    assert np.array_equal(slow.joints, here.joints)


def test_a_time_budget_ends_the_restarts_by_the_clock(
    baxter_model: RobotModel, rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A caller that sets time_budget trades that for a bound in seconds: on the same slow
    machine the target is given up after the first attempt, inside the limits."""
    target, seed, _ = _needs_restarts(baxter_model, LevenbergMarquardtIK(baxter_model), rng)
    ik = LevenbergMarquardtIK(baxter_model, IKOptions(time_budget=0.05))
    monkeypatch.setattr("robobasis.core.kinematics.ik.time", _SlowClock())
    result = ik.solve_pose(target, seed)
    assert not result.success and result.reason == "unreachable" and result.restarts == 0
    assert baxter_model.within_limits(result.joints)


def test_warm_started_path_is_continuous_on_seven_dof(baxter_model: RobotModel) -> None:
    """Along a 30 cm line in 300 steps, warm-started solutions with the posture pull never
    jump: the largest joint step stays below 0.02 rad (velocity-limit scale)."""
    ik = LevenbergMarquardtIK(baxter_model)
    q = np.array([0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0])
    start = baxter_model.fk(q)
    steps = []
    for s in np.linspace(0, 1, 300):
        target = pin.SE3(start.rotation, start.translation + s * np.array([0.0, 0.3, -0.1]))
        result = ik.solve_pose(target, q, posture=q)
        assert result.success, result.reason
        steps.append(np.abs(result.joints - q).max())
        q = result.joints
    assert max(steps) < 0.02


def test_seed_selects_the_nearby_solution(ur5_model: RobotModel, rng: np.random.Generator) -> None:
    """Seeded next to a solution, IK returns that solution, not another branch."""
    ik = LevenbergMarquardtIK(ur5_model)
    for _ in range(10):
        q = ur5_model.random_configuration(rng)
        q = np.clip(q, ur5_model.limits.lower + 0.05, ur5_model.limits.upper - 0.05)
        result = ik.solve_pose(ur5_model.fk(q), q + 0.02)
        assert np.allclose(result.joints, q, atol=1e-5)


def _far_problems(
    model: RobotModel, rng: np.random.Generator, count: int
) -> list[tuple[pin.SE3, np.ndarray]]:
    """Reachable pose targets and random seeds whose tool is farther than FAR_SEED from them."""
    problems: list[tuple[pin.SE3, np.ndarray]] = []
    for _ in range(10 * count):  # about four in five random seeds are far on Baxter
        target = model.fk(model.random_configuration(rng))
        seed = model.random_configuration(rng)
        error = pin.log6(model.fk(seed).actInv(target)).vector
        if float(error @ error) > ik_module.FAR_SEED:
            problems.append((target, seed))
            if len(problems) == count:
                return problems
    pytest.fail(f"fewer than {count} of {10 * count} random seeds were far from their target")


def test_a_far_seed_starts_from_the_table_entry_nearest_it(
    baxter_model: RobotModel, rng: np.random.Generator
) -> None:
    """A seed far from the target: the first attempt starts from the one of the table's
    entries nearest the target that is nearest the seed (its largest joint's move), and
    its solution is the answer when it converges."""
    ik = LevenbergMarquardtIK(baxter_model)
    checked = 0
    for target, seed in _far_problems(baxter_model, rng, 12):
        entries = seed_table(baxter_model).nearest(target, ik_module.TABLE_RESTARTS)
        first = entries[int(np.argmin(np.abs(entries - seed).max(axis=1)))]
        q, _, _, converged = ik._attempt_pose(baxter_model.in_root(target), first, None)
        if not converged:
            continue
        result = ik.solve_pose(target, seed)
        assert result.success and result.restarts == 0
        assert np.array_equal(result.joints, q)
        checked += 1
    assert checked >= 6  # about three in four first attempts converge


def test_a_warm_seed_starts_from_itself(baxter_model: RobotModel, rng: np.random.Generator) -> None:
    """A seed near a solution is no far seed: the solve starts from it and returns the
    solution next to it."""
    ik = LevenbergMarquardtIK(baxter_model)
    lim = baxter_model.limits
    for _ in range(10):
        q = np.clip(baxter_model.random_configuration(rng), lim.lower + 0.1, lim.upper - 0.1)
        seed = q + rng.uniform(-0.05, 0.05, baxter_model.dof)
        target = baxter_model.fk(q)
        wanted, _, _, converged = ik._attempt_pose(baxter_model.in_root(target), seed, None)
        result = ik.solve_pose(target, seed)
        assert converged and result.restarts == 0
        assert np.array_equal(result.joints, wanted)
        assert np.abs(result.joints - seed).max() < 0.2


def test_far_seeds_solve_in_fewer_iterations_from_the_table(
    baxter_model: RobotModel, monkeypatch: pytest.MonkeyPatch
) -> None:
    """60 Baxter poses from far random seeds: all solved, in fewer iterations in all than
    when every solve starts from its seed, with solutions about as near the seeds."""
    problems = _far_problems(baxter_model, np.random.default_rng(5), 60)
    ik = LevenbergMarquardtIK(baxter_model)

    def solve() -> tuple[int, float]:
        results = [ik.solve_pose(target, seed) for target, seed in problems]
        assert all(r.success for r in results)
        seeds = [seed for _, seed in problems]
        moves = [np.abs(r.joints - seed).max() for r, seed in zip(results, seeds, strict=True)]
        return sum(r.iterations for r in results), float(np.mean(moves))

    iterations, move = solve()
    monkeypatch.setattr(ik_module, "FAR_SEED", math.inf)
    iterations_from_seeds, move_from_seeds = solve()
    assert iterations < 0.85 * iterations_from_seeds
    assert move < 1.1 * move_from_seeds


def test_solve_path_verifies_every_waypoint_by_fk(
    baxter_model: RobotModel, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A waypoint the solver claims but misses (one joint 1e-4 rad off, the tool ~1e-5 m
    away) fails the path at that waypoint, by the FK check after the solves."""
    ik = LevenbergMarquardtIK(baxter_model)
    q = np.array([0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0])
    start = baxter_model.fk(q)
    targets = [
        pin.SE3(start.rotation, start.translation + s * np.array([0.0, 0.05, 0.0]))
        for s in np.linspace(0, 1, 8)
    ]
    clean = ik.solve_path(targets, q)
    assert clean.success, clean.reason
    honest = LevenbergMarquardtIK._path_step

    def off_at_five(self, target, seed, position_only):  # type: ignore[no-untyped-def]
        result = honest(self, target, seed, position_only)
        if target is targets[5]:
            result = result._replace(joints=result.joints + np.r_[0.0, 1e-4, np.zeros(5)])
        return result

    monkeypatch.setattr(LevenbergMarquardtIK, "_path_step", off_at_five)
    missed = ik.solve_path(targets, q)
    assert not missed.success
    assert missed.failed_index == 5 and "verification" in missed.reason
    assert len(missed.joints) == 5


FIRST_SOLVE_PROBE = """
import json, sys
import numpy as np
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.ik import IKOptions
case = json.loads(sys.argv[1])
robot = RobotRegistry.load(None).robot("baxter")
ik = robot.adapter.make_ik_solver(robot.model, IKOptions(time_budget=0.05))
before = "scipy.linalg" in sys.modules
result = ik.solve_pose(robot.model.fk(np.array(case["q"])), np.array(case["seed"]))
print(json.dumps({"scipy_before": before, "success": result.success,
                  "restarts": result.restarts, "reason": result.reason}))
"""


def test_a_processs_first_solve_may_restart(registry: RobotRegistry, tmp_path: Path) -> None:
    """The first solve of a process, whose first attempt fails, restarts and succeeds under
    a 50 ms time budget: importing scipy's LAPACK (0.2-0.5 s, on the first solve) is not
    restart time. It used to exhaust the budget, and the reachable target was reported
    unreachable."""
    baxter = registry.robot("baxter")  # the embedded defaults', as the probe's below
    model, ik = baxter.model, baxter.ik
    rng = np.random.default_rng(1)
    for _ in range(50):  # a target whose first attempt fails here, in a warm process
        q, seed = model.random_configuration(rng), model.random_configuration(rng)
        warm = ik.solve_pose(model.fk(q), seed)
        if warm.success and warm.restarts > 0:
            break
    else:
        pytest.fail("no target among 50 needed a restart")
    case = json.dumps({"q": q.tolist(), "seed": seed.tolist()})
    done = subprocess.run(  # in a folder without plugins.toml: the embedded defaults
        [sys.executable, "-c", FIRST_SOLVE_PROBE, case],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    first = json.loads(done.stdout)
    assert first["scipy_before"] is False  # the probe's solve is the one that imports it
    assert first["success"], first["reason"]
    assert first["restarts"] == warm.restarts


def test_solving_adds_no_attribute_to_a_solver(
    adapter: RobotAdapter, rng: np.random.Generator
) -> None:
    """Every attribute of a solver is made in its constructor: pose and position solves with
    restarts and a path add none (kept in __dict__ at first use, they slowed each attribute
    read)."""
    model = adapter.model()
    ik = adapter.make_ik_solver(model, IKOptions())
    made = set(vars(ik))
    for _ in range(3):
        target = model.fk(model.random_configuration(rng))
        ik.solve_pose(target, model.random_configuration(rng))
        ik.solve_position(target.translation, model.random_configuration(rng))
    q = model.random_configuration(rng)
    ik.solve_path([model.fk(q + 0.01 * k) for k in range(3)], q)
    assert set(vars(ik)) == made
