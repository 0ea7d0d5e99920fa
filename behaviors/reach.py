"""reach: bring the tool to a target position, keeping or setting its orientation."""

from __future__ import annotations

import pinocchio as pin
from robobasis.core.behavior import Behavior
from robobasis.core.frames import quaternion_xyzw_to_matrix
from robobasis.core.robot import Robot
from robobasis.schemas.reach import ReachInput, ReachOutcome
from robobasis.schemas.world import World

from . import _motion


class Reach(Behavior[ReachInput, ReachOutcome]):
    """Straight Cartesian line to the target by default; joint-space on request."""

    name = "reach"
    input_model = ReachInput
    outcome_model = ReachOutcome

    def _run(self, robot: Robot, world: World, inputs: ReachInput) -> ReachOutcome:
        start = robot.state()
        free = inputs.orientation == "free"
        if isinstance(inputs.orientation, str):
            rotation = start.tool_in_world.rotation
        else:
            rotation = quaternion_xyzw_to_matrix(inputs.orientation)
        target = pin.SE3(rotation, pin.utils.np.asarray(inputs.target_position, dtype=float))
        if inputs.path == "joint":
            goal = _motion.solve_target(robot, target, start.joints, free)
            plan = (
                _motion.plan_joint(robot, start, goal.joints)
                if goal.success
                else _motion.Plan(
                    None,
                    "unreachable",
                    f"{robot.name} cannot reach the target within its joint limits: {goal.reason}",
                )
            )
        else:
            plan = _motion.plan_cartesian(robot, start, target, free)
        if plan.path is None:
            return self.outcome(robot, "failed", plan.reason, plan.message, **_motion.stayed(start))
        state, duration, record = _motion.execute(robot, plan.path, inputs)
        return self.outcome(
            robot,
            **_motion.measured(state, target, inputs, free),
            **_motion.moved(state, duration, record),
        )
