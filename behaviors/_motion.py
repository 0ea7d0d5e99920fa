"""Planning and executing tool motions: the part reach, align and home share.

A Cartesian path is a straight line sampled every 5 mm and 0.02 rad (orientation interpolated
on SO(3)), or a learned skill's rollout from the current pose to the target, thinned to an
even stride whose chords stay within a quarter of the path tolerance. Either is
followed by IK warm-started from sample to sample (robobasis.core.learning.transfer), so that
the joint path is continuous; a joint step larger than MAX_JOINT_STEP means the IK switched
branch (the path crosses a singularity or a limit) and the motion is refused before anything
moves.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.errors import ConfigError, UnknownNameError
from robobasis.core.execution.executor import ExecutionReport
from robobasis.core.execution.trajectory import JointTrajectory, time_parameterize
from robobasis.core.framework.behavior import Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, pose_errors, pose_from_se3
from robobasis.core.kinematics.path_ik import in_tolerances
from robobasis.core.kinematics.polyline import graded
from robobasis.core.kinematics.state import RobotState
from robobasis.core.learning.skills import Skill, SkillLibrary
from robobasis.core.learning.transfer import follow_path, retime
from robobasis.core.planning.collision import CollisionChecker, PathCollision
from robobasis.core.planning.errors import CollisionRefused
from robobasis.core.planning.goals import nearest_free_solution
from robobasis.core.planning.planner import plan_joint_path
from robobasis.schemas.motion import MotionInput
from robobasis.schemas.outcome import Reason, TrajectoryRecord
from robobasis.schemas.world import World

CARTESIAN_STEP = 0.005
"""Distance between Cartesian path samples (m)."""
ANGLE_STEP = 0.02
"""Rotation between Cartesian path samples (rad)."""
JOINT_STEP = 0.02
"""Largest joint change between samples of a joint-space path (rad)."""
MAX_JOINT_STEP = 0.25
"""Largest joint change between Cartesian samples before it counts as a branch switch (rad)."""
SKILL_CHORD_TOLERANCE = 0.15
"""A skill's rollout keeps the samples, in graded blocks (polyline.graded), whose chords stay
within this fraction of the path tolerance of every sample (position and rotation): a
rollout samples every few milliseconds (~1500 waypoints for the benchmark's 2 s skill, more
than half of them settling on the goal), far denser than following it needs. On that skill:
256 and 252 waypoints on the UR5 and Baxter, the executed path within 54 and 64 um of a ten
times denser rollout (one stride for the whole path at 0.25 kept 738 and 470, within 72 and
64 um; unthinned, 71 and 57 um). Graded at 0.25, the UR5's rose to 82 um."""


class Plan(NamedTuple):
    """A joint path, or why there is none."""

    path: FloatArray | None
    reason: Reason
    """Why there is no path (unreachable, path_unreachable, ...); "reached" when planned."""
    message: str


def solve_target(
    robot: Robot, target_world: pin.SE3, seed: FloatArray, free_orientation: bool
) -> Any:
    """IK of a world-frame target (position only when the orientation is free)."""
    target = robot.to_base(target_world)
    if free_orientation:
        return robot.ik.solve_position(target.translation, seed, posture=seed)
    return robot.ik.solve_pose(target, seed, posture=seed)


def _where(p: FloatArray) -> str:
    return f"({p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f}) m"


def plan_cartesian(
    robot: Robot, start: RobotState, target_world: pin.SE3, free_orientation: bool
) -> Plan:
    """Straight tool line from the current pose to target_world, solved sample by sample."""
    goal = solve_target(robot, target_world, start.joints, free_orientation)
    if not goal.success:
        return _unreachable(robot, target_world, goal.reason)
    p0, p1 = start.tool_in_world.translation, target_world.translation
    R0 = start.tool_in_world.rotation
    w = np.zeros(3) if free_orientation else pin.log3(R0.T @ target_world.rotation)
    n = max(
        1,
        math.ceil(np.linalg.norm(p1 - p0) / CARTESIAN_STEP),
        math.ceil(np.linalg.norm(w) / ANGLE_STEP),
    )
    s = np.linspace(0.0, 1.0, n + 1)[1:]
    positions = p0 + s[:, None] * (p1 - p0)
    rotations = None if free_orientation else np.array([R0 @ pin.exp3(si * w) for si in s])
    return _follow(robot, start, positions, rotations, "straight path")


def plan_skill(
    robot: Robot,
    start: RobotState,
    target_world: pin.SE3,
    free_orientation: bool,
    skill: Skill,
    tau: float,
) -> tuple[Plan, FloatArray | None]:
    """The skill rolled out from the current pose to the target, and the rollout's times."""
    goal = solve_target(robot, target_world, start.joints, free_orientation)
    if not goal.success:
        return _unreachable(robot, target_world, goal.reason), None
    rollout = skill.rollout(
        start.tool_in_world,
        target_world.translation,
        None if free_orientation else target_world.rotation,
        tau=tau,
    )
    positions, rotations = rollout.positions.copy(), rollout.rotations.copy()
    # The rollout ends within its goal threshold (1e-5 m); its last point is the goal itself.
    positions[-1] = target_world.translation
    if not free_orientation:
        rotations[-1] = target_world.rotation
    # dense where the tool moves, sparse where it settles on the goal; the path IK follows
    # the kept waypoints' own times
    kept = graded(
        rollout.times,
        in_tolerances(positions, None if free_orientation else rotations),
        SKILL_CHORD_TOLERANCE,
    )
    positions, rotations, times = positions[kept], rotations[kept], rollout.times[kept]
    plan = _follow(
        robot,
        start,
        positions[1:],
        None if free_orientation else rotations[1:],
        f"skill {skill.name}",
        times[1:],
    )
    return plan, times


def _unreachable(robot: Robot, target_world: pin.SE3, reason: str) -> Plan:
    """No plan: the target has no IK solution (reason: the IK's)."""
    return Plan(
        None,
        "unreachable",
        f"{robot.name} cannot reach {_where(target_world.translation)} "
        f"(world) within its joint limits: {reason}",
    )


def _follow(
    robot: Robot,
    start: RobotState,
    positions: FloatArray,
    rotations: FloatArray | None,
    what: str,
    times: FloatArray | None = None,
) -> Plan:
    transfer = follow_path(
        robot, positions, rotations, start.joints, max_joint_step=MAX_JOINT_STEP, times=times
    )
    if transfer.joints is None:
        return Plan(None, "path_unreachable", f"{what}: {transfer.message}")
    return Plan(np.vstack([start.joints, transfer.joints]), "reached", "")


def plan_joint(start: RobotState, goal: FloatArray) -> Plan:
    """Straight line in joint space from the current joints to goal."""
    span = float(np.max(np.abs(goal - start.joints)))
    n = max(1, math.ceil(span / JOINT_STEP))
    return Plan(np.linspace(start.joints, goal, n + 1), "reached", "")


def execute(
    robot: Robot,
    world: World,
    path: FloatArray,
    inputs: MotionInput,
    times: FloatArray | None = None,
    touching: frozenset[str] = frozenset(),
) -> tuple[RobotState, ExecutionReport, TrajectoryRecord | None]:
    """Check the path (`checked`), run it, and return the state reached, the duration and
    the record. CollisionRefused or TrajectoryRefused before anything moves."""
    return run(robot, checked(robot, world, path, inputs, times, touching), inputs)


def checked(
    robot: Robot,
    world: World,
    path: FloatArray,
    inputs: MotionInput,
    times: FloatArray | None = None,
    touching: frozenset[str] = frozenset(),
    moved: str = "nothing moved",
) -> JointTrajectory:
    """The path timed (or keeping its own times, slowed only where the limits need it) and
    checked for collision (planned around when the input allows it) and against the
    workspace and keep-out boxes: CollisionRefused or TrajectoryRefused when it may not
    run, saying what had moved (`moved`)."""
    checker = robot.collision_checker(world, touching)
    target_hit = checker.contact(path[-1])
    goal = path[-1]
    if target_hit is not None and inputs.avoid == "plan":
        # the tool pose may be free on another elbow or wrist branch: plan to that
        other = _free_branch(robot, checker, robot.fk_world(goal), False, path[0])
        if other is not None:
            goal, target_hit = other, None
            path, times = np.array([path[0], other]), None
    if target_hit is not None:
        raise CollisionRefused(
            f"the target configuration itself collides: {target_hit}; move the target ({moved})",
            (target_hit.first, target_hit.second),
            goal,
        )
    trajectory = _timed(robot, path, inputs, times)
    hit = checker.path_collision(trajectory.positions)
    if hit is not None and inputs.avoid == "plan":
        around = plan_joint_path(checker, path[0], goal)
        if around is None:
            raise CollisionRefused(
                f"the path collides ({_where_on(hit, trajectory)}) and no way around was "
                f"found within the planning time; {moved}",
                (hit.contact.first, hit.contact.second),
                hit.joints,
            )
        trajectory = _timed(robot, around, inputs, None)
        hit = checker.path_collision(trajectory.positions)
    if hit is not None:
        raise CollisionRefused(
            f"the path collides: {_where_on(hit, trajectory)}; {moved}"
            + (" (avoid: plan looks for a way around)" if inputs.avoid == "refuse" else ""),
            (hit.contact.first, hit.contact.second),
            hit.joints,
        )
    robot.check_envelope(trajectory.positions)  # workspace and keep-out boxes
    return trajectory


def _free_branch(
    robot: Robot, checker: CollisionChecker, target_world: pin.SE3, free: bool, near: FloatArray
) -> FloatArray | None:
    """Of the IK solutions of the target from TARGET_SEEDS random seeds (other elbow and
    wrist branches), the collision-free one nearest `near`; None when none is free."""
    rng = np.random.default_rng(0)
    seeds = [robot.model.random_configuration(rng) for _ in range(TARGET_SEEDS)]
    return nearest_free_solution(
        checker, lambda seed: solve_target(robot, target_world, seed, free), near, seeds
    )


def run(
    robot: Robot, trajectory: JointTrajectory, inputs: MotionInput
) -> tuple[RobotState, ExecutionReport, TrajectoryRecord | None]:
    """Run a checked trajectory: the state reached, the executor's report, the record."""
    report = robot.executor.execute(trajectory)
    record = None
    if inputs.record_trajectory:
        record = TrajectoryRecord(
            joint_names=robot.model.joint_names,
            times=trajectory.times.tolist(),
            positions=trajectory.positions.tolist(),
        )
    return robot.state(), report, record


def joined(
    first: tuple[ExecutionReport, TrajectoryRecord | None],
    then: tuple[ExecutionReport, TrajectoryRecord | None],
) -> tuple[ExecutionReport, TrajectoryRecord | None]:
    """Two motions run one after the other as one: durations added, the larger errors, the
    second record's times running on from the first's end (its first sample, where the
    first ended, dropped)."""
    (a, record_a), (b, record_b) = first, then
    report = b._replace(
        duration=a.duration + b.duration,
        max_tracking_error=max(a.max_tracking_error, b.max_tracking_error),
        max_tool_tracking_error=max(a.max_tool_tracking_error, b.max_tool_tracking_error),
    )
    if record_a is None or record_b is None:
        return report, None
    end = record_a.times[-1]
    record = record_a.model_copy(
        update={
            "times": record_a.times + [end + t for t in record_b.times[1:]],
            "positions": record_a.positions + record_b.positions[1:],
        }
    )
    return report, record


def _timed(
    robot: Robot, path: FloatArray, inputs: MotionInput, times: FloatArray | None
) -> JointTrajectory:
    if times is None:
        return time_parameterize(path, robot.model.limits, speed_scale=inputs.speed_scale)
    trajectory, _ = retime(times, path, robot.model.limits, speed_scale=inputs.speed_scale)
    return trajectory


def _where_on(hit: PathCollision, trajectory: JointTrajectory) -> str:
    """'wrist_3_link / cube at 42 % of the path (t = 0.81 s)'."""
    t = trajectory.times
    k = hit.segment
    time = t[0] if k == 0 else t[k - 1] + hit.within * (t[k] - t[k - 1])
    return f"{hit.contact} at {hit.fraction:.0%} of the path (t = {time:.2f} s)"


def _off_target(
    position_error: float, orientation_error: float, inputs: MotionInput, free_orientation: bool
) -> str:
    """Where the tool ended against the tolerances, to three significant digits: a tolerance
    of a micrometre must not read as 'ended 0.000 mm'."""
    where = f"{position_error * 1e3:.3g} mm (tolerance {inputs.position_tolerance * 1e3:.3g} mm)"
    if not free_orientation:
        where += (
            f" and {orientation_error:.3g} rad (tolerance {inputs.orientation_tolerance:.3g} rad)"
        )
    return f"ended {where} from the target"


def measured(
    state: RobotState, target_world: pin.SE3, inputs: MotionInput, free_orientation: bool
) -> dict[str, Any]:
    """Outcome fields for the state reached against the target: status, reason, errors."""
    position_error, orientation_error = pose_errors(state.tool_in_world, target_world)
    ok = position_error <= inputs.position_tolerance and (
        free_orientation or orientation_error <= inputs.orientation_tolerance
    )
    fields: dict[str, Any] = {
        "status": "succeeded" if ok else "failed",
        "reason": "reached" if ok else "tolerance",
        "message": ""
        if ok
        else _off_target(position_error, orientation_error, inputs, free_orientation),
        "position_error": position_error,
        "orientation_error": None if free_orientation else orientation_error,
    }
    return fields


def plan_motion(
    robot: Robot,
    world: World,
    start: RobotState,
    target_world: pin.SE3,
    free_orientation: bool,
    inputs: MotionInput,
    path: str = "cartesian",
) -> tuple[Plan, FloatArray | None]:
    """The joint path to the target: along the input's skill, in joint space, or straight;
    with the path's own times for a skill."""
    if inputs.skill is not None:
        try:
            skill = SkillLibrary(world.skill_library).load(inputs.skill)
        except UnknownNameError as exc:
            return Plan(None, "unknown_skill", str(exc)), None
        except ConfigError as exc:
            return Plan(None, "invalid_skill", str(exc)), None
        return plan_skill(robot, start, target_world, free_orientation, skill, inputs.skill_tau)
    if path == "joint":
        goal = solve_target(robot, target_world, start.joints, free_orientation)
        if not goal.success:
            return _unreachable(robot, target_world, goal.reason), None
        free = free_solution(robot, world, target_world, free_orientation, goal, start.joints)
        return plan_joint(start, goal.joints if free is None else free), None
    return plan_cartesian(robot, start, target_world, free_orientation), None


def skill_problems(world: World, inputs: MotionInput) -> list[Problem]:
    """The input's skill is in the world's library and its file loads."""
    if inputs.skill is None:
        return []
    try:
        SkillLibrary(world.skill_library).load(inputs.skill)
    except (UnknownNameError, ConfigError) as exc:
        return [Problem(("skill",), str(exc))]
    return []


TARGET_SEEDS = 10
"""IK restarts that look for a collision-free solution before a target counts as colliding."""


def free_solution(
    robot: Robot, world: World, target_world: pin.SE3, free: bool, goal: Any, near: FloatArray
) -> FloatArray | None:
    """goal's joints when they are collision-free, else the free IK solution nearest `near`
    (`_free_branch`), else None."""
    checker = robot.collision_checker(world)
    if checker.contact(goal.joints) is None:
        return np.asarray(goal.joints)
    return _free_branch(robot, checker, target_world, free, near)


def _collision_problems(
    robot: Robot, world: World, target_world: pin.SE3, free: bool, goal: Any, field: str
) -> list[Problem]:
    """None when some IK solution of the target is collision-free (the home one, or one of
    TARGET_SEEDS from random seeds); else the contact of the home one."""
    if free_solution(robot, world, target_world, free, goal, robot.home) is not None:
        return []
    contact = robot.collision_checker(world).contact(goal.joints)
    return [
        Problem(
            (field,),
            f"target {_where(target_world.translation)} (world): every joint solution found "
            f"collides ({contact}); move the target or the obstacle",
        )
    ]


def reach_problems(
    robot: Robot, world: World, target_world: pin.SE3, free_orientation: bool, field: str
) -> list[Problem]:
    """The target has an IK solution within the limits (from home, before any motion)."""
    goal = solve_target(robot, target_world, robot.home, free_orientation)
    if goal.success:
        return _collision_problems(robot, world, target_world, free_orientation, goal, field)
    return [
        Problem(
            (field,),
            f"target {_where(target_world.translation)} (world) is out of {robot.name}'s reach "
            "within its joint limits; move it or choose another robot",
        )
    ]


REFUSALS = ("unknown_skill", "invalid_skill")
"""Plan reasons that mean the input is at fault (refused) rather than the robot (failed)."""


def stayed(state: RobotState) -> dict[str, Any]:
    """Outcome fields for a robot that did not move."""
    return {"final_pose": pose_from_se3(state.tool_in_world), "final_joints": state.joints.tolist()}


def moved(
    state: RobotState, report: ExecutionReport, record: TrajectoryRecord | None
) -> dict[str, Any]:
    """Outcome fields for where a motion ended and how it went."""
    return {
        **stayed(state),
        "duration": report.duration,
        "trajectory": record,
        "max_tracking_error": report.max_tracking_error,
        "max_tool_tracking_error": report.max_tool_tracking_error,
    }
