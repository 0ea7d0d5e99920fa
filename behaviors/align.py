"""align: tool at an object's grasp point with its approach axis along the object's (thesis
section 5.1: object id, grasp point, 3-D position in the workspace, object pose)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.execution.executor import ExecutionReport
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, se3_from_pose
from robobasis.core.kinematics.state import RobotState
from robobasis.schemas.align import AlignInput, AlignOutcome
from robobasis.schemas.outcome import Status, TrajectoryRecord
from robobasis.schemas.world import World

from . import _motion

Motion = tuple[RobotState, ExecutionReport, TrajectoryRecord | None]
"""Where a motion ended, its report and its record (as `_motion.run` returns them)."""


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
        pre = pin.SE3(target.rotation, target.translation - inputs.approach_distance * approach)
        plan, times = _motion.plan_motion(robot, world, start, pre, False, inputs)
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
        if inputs.approach_distance == 0:  # one motion, which may touch the object anywhere
            touching = frozenset({inputs.object_id})
            trajectory = _motion.checked(robot, world, plan.path, inputs, times, touching)
            done = _motion.run(robot, trajectory, inputs)
            return self._finish(robot, world, done, target, approach, inputs)
        trajectory = _motion.checked(robot, world, plan.path, inputs, times)
        # the approach line too is checked before anything moves; it is solved again from
        # where the robot ends (within the executor's tracking error of the plan)
        at_pre = RobotState(robot.model, robot.world_T_base, trajectory.positions[-1])
        line = self._straight(robot, world, at_pre, target, inputs, "nothing moved")
        if isinstance(line, _motion.Plan):
            return self._no_line(robot, line, "nothing moved", inputs, _motion.stayed(start))
        done = _motion.run(robot, trajectory, inputs)
        approached = self._then_straight(
            robot, world, done, target, inputs, "the robot stopped at the approach's start"
        )
        if isinstance(approached, AlignOutcome):
            return approached
        return self._finish(robot, world, approached, target, approach, inputs)

    def _finish(
        self,
        robot: Robot,
        world: World,
        done: Motion,
        target: pin.SE3,
        approach: FloatArray,
        inputs: AlignInput,
    ) -> AlignOutcome:
        """The outcome of the aligned pose reached by done, after the retreat if asked for
        (and aligned)."""
        result = _motion.measured(done[0], target, inputs, False)
        if inputs.retreat > 0 and result["status"] == "succeeded":
            back = pin.SE3(target.rotation, target.translation - inputs.retreat * approach)
            retreated = self._then_straight(
                robot, world, done, back, inputs, "the robot stopped aligned, before the retreat"
            )
            if isinstance(retreated, AlignOutcome):
                return retreated
            done = retreated
        return self.outcome(robot, **result, object_id=inputs.object_id, **_motion.moved(*done))

    def _then_straight(
        self,
        robot: Robot,
        world: World,
        done: Motion,
        target: pin.SE3,
        inputs: AlignInput,
        moved: str,
    ) -> Motion | AlignOutcome:
        """After the motion done, the straight line to target from where it ended, run; both
        as one motion. The failed outcome where the robot stopped when the line has no IK
        path; CollisionRefused (saying what moved) when it collides."""
        state, report, record = done
        straight = self._straight(robot, world, state, target, inputs, moved)
        if isinstance(straight, _motion.Plan):
            where = _motion.moved(state, report, record)
            return self._no_line(robot, straight, moved, inputs, where)
        state, more, more_record = _motion.run(robot, straight, inputs)
        report, record = _motion.joined((report, record), (more, more_record))
        return state, report, record

    def _straight(
        self,
        robot: Robot,
        world: World,
        state: RobotState,
        target: pin.SE3,
        inputs: AlignInput,
        moved: str,
    ) -> JointTrajectory | _motion.Plan:
        """The straight line along the approach axis from state to target, checked (the object
        touchable; never planned around: the line is the point), or the Plan saying why
        there is none."""
        plan = _motion.plan_cartesian(robot, state, target, False)
        if plan.path is None:
            return plan
        straight = inputs.model_copy(update={"avoid": "refuse"})
        touching = frozenset({inputs.object_id})
        return _motion.checked(robot, world, plan.path, straight, None, touching, moved)

    def _no_line(
        self,
        robot: Robot,
        line: _motion.Plan,
        moved: str,
        inputs: AlignInput,
        where: dict[str, Any],
    ) -> AlignOutcome:
        """A line along the approach axis with no IK path: failed, saying what had moved."""
        return self.outcome(
            robot,
            "failed",
            line.reason,
            f"the line along the approach axis: {line.message}; {moved}",
            object_id=inputs.object_id,
            **where,
        )
