"""Planning and executing tool motions: the part reach, align and home share.

A Cartesian path is sampled every 5 mm and 0.02 rad along the straight line (orientation
interpolated on SO(3)); each sample is solved by IK warm-started from the previous one, with
the null space of a redundant arm pulled toward it, so that the joint path is continuous. A
joint step larger than MAX_JOINT_STEP means the IK switched branch (the line crosses a
singularity or a limit): the path is refused before anything moves.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.frames import FloatArray, pose_errors, pose_model
from robobasis.core.robot import Robot
from robobasis.core.state import RobotState
from robobasis.core.trajectory import time_parameterize
from robobasis.schemas.motion import MotionInput
from robobasis.schemas.outcome import TrajectoryRecord

CARTESIAN_STEP = 0.005
"""Distance between Cartesian path samples (m)."""
ANGLE_STEP = 0.02
"""Rotation between Cartesian path samples (rad)."""
JOINT_STEP = 0.02
"""Largest joint change between samples of a joint-space path (rad)."""
MAX_JOINT_STEP = 0.25
"""Largest joint change between Cartesian samples before it counts as a branch switch (rad)."""


class Plan(NamedTuple):
    """A joint path, or why there is none."""

    path: FloatArray | None
    reason: str
    """'' when planned; otherwise a short code (unreachable, path_unreachable)."""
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
        return Plan(
            None,
            "unreachable",
            f"{robot.name} cannot reach {_where(target_world.translation)} "
            f"(world) within its joint limits: {goal.reason}",
        )
    p0, p1 = start.tool_in_world.translation, target_world.translation
    R0 = start.tool_in_world.rotation
    R1 = R0 if free_orientation else target_world.rotation
    w = pin.log3(R0.T @ R1)
    n = max(
        1,
        math.ceil(np.linalg.norm(p1 - p0) / CARTESIAN_STEP),
        math.ceil(np.linalg.norm(w) / ANGLE_STEP),
    )
    q = start.joints
    path = [q]
    for k in range(1, n + 1):
        s = k / n
        sample = pin.SE3(R0 @ pin.exp3(s * w), p0 + s * (p1 - p0))
        result = solve_target(robot, sample, q, free_orientation)
        if not result.success:
            return Plan(
                None,
                "path_unreachable",
                f"waypoint {k}/{n} at {_where(sample.translation)} "
                f"(world) of the straight path: {result.reason}; try path: joint",
            )
        jump = float(np.max(np.abs(result.joints - q)))
        if jump > MAX_JOINT_STEP:
            return Plan(
                None,
                "path_unreachable",
                f"waypoint {k}/{n} at {_where(sample.translation)} "
                f"(world) needs a joint jump of {jump:.3f} rad (the line crosses a singularity "
                "or a joint limit); try path: joint",
            )
        q = result.joints
        path.append(q)
    return Plan(np.array(path), "", "")


def plan_joint(robot: Robot, start: RobotState, goal: FloatArray) -> Plan:
    """Straight line in joint space from the current joints to goal."""
    span = float(np.max(np.abs(goal - start.joints)))
    n = max(1, math.ceil(span / JOINT_STEP))
    return Plan(np.linspace(start.joints, goal, n + 1), "", "")


def execute(
    robot: Robot, path: FloatArray, inputs: MotionInput
) -> tuple[RobotState, float, TrajectoryRecord | None]:
    """Time the path, run it, and return the state reached, the duration and the record."""
    trajectory = time_parameterize(path, robot.model.limits, speed_scale=inputs.speed_scale)
    report = robot.executor.execute(trajectory)
    record = None
    if inputs.record_trajectory:
        record = TrajectoryRecord(
            joint_names=robot.model.joint_names,
            times=trajectory.times.tolist(),
            positions=trajectory.positions.tolist(),
        )
    return robot.state(), report.duration, record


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
        else (
            f"ended {position_error * 1e3:.3f} mm and {orientation_error:.2e} rad from the target, "
            f"outside the tolerances"
        ),
        "position_error": position_error,
        "orientation_error": None if free_orientation else orientation_error,
    }
    return fields


def stayed(state: RobotState) -> dict[str, Any]:
    """Outcome fields for a robot that did not move."""
    return {"final_pose": pose_model(state.tool_in_world), "final_joints": state.joints.tolist()}


def moved(state: RobotState, duration: float, record: TrajectoryRecord | None) -> dict[str, Any]:
    """Outcome fields for where a motion ended."""
    return {**stayed(state), "duration": duration, "trajectory": record}
