"""reach: bring the tool to a target position, keeping or setting its orientation."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, quaternion_xyzw_to_matrix
from robobasis.schemas.outcome import Status
from robobasis.schemas.reach import ReachInput, ReachOutcome
from robobasis.schemas.world import World

from . import _motion


def _target(inputs: ReachInput, current_rotation: FloatArray) -> pin.SE3:
    """The tool's target pose in the world (keep and free take the current rotation)."""
    if isinstance(inputs.orientation, str):
        rotation = current_rotation
    else:
        rotation = quaternion_xyzw_to_matrix(inputs.orientation)
    position = np.asarray(inputs.target_position, dtype=float) + np.asarray(inputs.target_offset)
    return pin.SE3(rotation, position)


class Reach(Behavior[ReachInput, ReachOutcome]):
    """Straight Cartesian line to the target by default; joint space, or a learned skill,
    on request."""

    name = "reach"
    input_model = ReachInput
    outcome_model = ReachOutcome

    def check(self, robot: Robot | None, world: World, inputs: ReachInput) -> list[Problem]:
        """The skill exists; the target is within reach (its position only, when the input
        keeps the orientation the robot will have then)."""
        problems = _motion.skill_problems(world, inputs)
        if robot is not None:
            target = _target(inputs, robot.fk_world(robot.home).rotation)
            free = isinstance(inputs.orientation, str)
            problems += _motion.reach_problems(robot, world, target, free, "target_position")
        return problems

    def _run(self, robot: Robot, world: World, inputs: ReachInput) -> ReachOutcome:
        start = robot.state()
        free = inputs.orientation == "free"
        target = _target(inputs, start.tool_in_world.rotation)
        plan, times = _motion.plan_motion(robot, world, start, target, free, inputs, inputs.path)
        if plan.path is None:
            status: Status = "refused" if plan.reason in _motion.REFUSALS else "failed"
            return self.outcome(robot, status, plan.reason, plan.message, **_motion.stayed(start))
        state, report, record = _motion.execute(robot, world, plan.path, inputs, times)
        return self.outcome(
            robot,
            **_motion.measured(state, target, inputs, free),
            **_motion.moved(state, report, record),
        )
