"""align: tool at an object's grasp point with its approach axis along the object's (thesis
section 5.1: object id, grasp point, 3-D position in the workspace, object pose)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, se3_from_pose
from robobasis.schemas.align import AlignInput, AlignOutcome
from robobasis.schemas.outcome import Status
from robobasis.schemas.world import World

from . import _motion


def aligned_rotation(approach: FloatArray, current: FloatArray) -> FloatArray:
    """Rotation whose z axis is `approach`, turned about it as little as possible from `current`."""
    z = approach / np.linalg.norm(approach)
    x = current[:, 0] - (current[:, 0] @ z) * z
    if np.linalg.norm(x) < 1e-6:  # the current x axis is along the approach: use y instead
        x = np.cross(current[:, 1], z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _unknown_object(object_id: str, world: World) -> str:
    known = ", ".join(sorted(world.objects)) or "(none)"
    return (
        f"object '{object_id}' has no object_pose and is not in the world; known objects: {known}"
    )


class Align(Behavior[AlignInput, AlignOutcome]):
    """Reach the grasp point (or a standoff before it) along a straight line, aligned."""

    name = "align"
    input_model = AlignInput
    outcome_model = AlignOutcome

    def check(self, robot: Robot | None, world: World, inputs: AlignInput) -> list[Problem]:
        """The object has a pose (given, or in the world); the skill exists."""
        problems = _motion.skill_problems(world, inputs)
        if inputs.object_pose is None and inputs.object_id not in world.objects:
            problems.append(Problem(("object_id",), _unknown_object(inputs.object_id, world)))
        return problems

    def _run(self, robot: Robot, world: World, inputs: AlignInput) -> AlignOutcome:
        start = robot.state()
        pose = inputs.object_pose
        if pose is None:
            if inputs.object_id not in world.objects:
                return self.outcome(
                    robot,
                    "refused",
                    "unknown_object",
                    _unknown_object(inputs.object_id, world),
                    object_id=inputs.object_id,
                    **_motion.stayed(start),
                )
            pose = world.objects[inputs.object_id].pose
        object_T = se3_from_pose(pose)
        approach = object_T.rotation @ np.asarray(inputs.approach_direction)
        grasp = object_T.act(np.asarray(inputs.grasp_point, dtype=float))
        target = pin.SE3(
            aligned_rotation(approach, start.tool_in_world.rotation),
            grasp - inputs.standoff * approach,
        )
        plan, times = _motion.plan_motion(robot, world, start, target, False, inputs)
        if plan.path is None:
            status: Status = "refused" if plan.reason in _motion.REFUSALS else "failed"
            return self.outcome(
                robot,
                status,
                plan.reason,
                plan.message,
                object_id=inputs.object_id,
                **_motion.stayed(start),
            )
        state, report, record = _motion.execute(
            robot, world, plan.path, inputs, times, touching=frozenset({inputs.object_id})
        )
        return self.outcome(
            robot,
            **_motion.measured(state, target, inputs, False),
            object_id=inputs.object_id,
            **_motion.moved(state, report, record),
        )
