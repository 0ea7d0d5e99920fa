"""What every behavior returns: a status with its reason, and for motions the result."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ._model import StrictModel
from ._types import FiniteFloat, NonNegativeFloat
from .pose import Pose

Status = Literal["succeeded", "failed", "refused"]
"""succeeded: done within tolerance. failed: could not be done (the robot is stopped).
refused: not started, because the input or the motion it needs breaks a rule (nothing moved)."""


Reason = Literal[
    # succeeded
    "reached",
    "found",
    "calibrated",
    "learned",
    "placed",
    # refused: nothing moved
    "invalid_input",
    "not_connected",
    "limits",
    "collision",
    "unknown_skill",
    "invalid_skill",
    "unknown_configuration",
    "unknown_object",
    # failed: the robot is stopped
    "tolerance",
    "unreachable",
    "path_unreachable",
    "no_match",
    "multiple_blobs",
    "degenerate",
    "poor_fit",
    "stopped",
    "executor_fault",
    "executor_error",
    "error",
    "internal_error",
]
"""Why an outcome has its status, as a short code:

- reached / found / calibrated / learned / placed: the behavior did its job.
- invalid_input: the input does not validate (the message names the field); not_connected: the
  executor was not connected; limits: the motion would leave the joint limits or the envelope;
  collision: the motion or its target would touch the robot itself, an object, the floor or
  another robot (closer than the padding; the message names the pair and where);
  unknown_skill / invalid_skill / unknown_configuration / unknown_object: a name in the input
  does not exist or its file is unusable.
- tolerance: the motion ran but ended outside the tolerance; unreachable: no joints reach the
  target within the limits; path_unreachable: the target is reachable but the path to it is
  not; no_match / multiple_blobs: perception found no object or several; degenerate / poor_fit:
  a calibration that cannot be used.
- stopped: stop() or Ctrl-C ended the motion; the robot is held at rest where it stopped
  (final_joints) and the executor stays connected.
- executor_fault: the executor failed during the motion (the robot was stopped where it was);
  executor_error: the executor was used out of order; error: another deliberate robobasis
  error (the message says which); internal_error: a bug in robobasis or a plugin.
"""


class TrajectoryRecord(StrictModel):
    """The executed joint trajectory, for reports."""

    joint_names: list[str]
    times: list[FiniteFloat]
    """Seconds from the start of the motion."""
    positions: list[list[FiniteFloat]]
    """Joint positions (rad), one row per time."""


class CollisionRecord(StrictModel):
    """Where a motion refused for a collision would touch."""

    link: str
    """The robot's link."""
    other: str
    """What it would touch: another of its links, an object ('cube'), 'floor', or another
    robot's link ('hp3jc.joint_u_link')."""
    joints: list[FiniteFloat]
    """The robot's joints where they touch (rad)."""


class BehaviorOutcome(StrictModel):
    """The part of an outcome every behavior shares."""

    behavior: str
    robot: str
    status: Status
    reason: Reason
    """A short code (see `Reason`): reached, unreachable, limits, invalid_input, ..."""
    message: str = ""
    """What happened, for a person."""
    duration: FiniteFloat = Field(0.0, ge=0)
    """Seconds of motion on the executor's clock."""
    collision: CollisionRecord | None = None
    """For reason collision: the pair that would touch and where, when the check knows."""


class MotionOutcome(BehaviorOutcome):
    """Outcome of a behavior that moves the tool (reach, align, home)."""

    final_pose: Pose | None = None
    """Tool pose in the world frame after the motion (or where the robot stayed)."""
    position_error: NonNegativeFloat | None = None
    """Distance from the final tool position to the target (m)."""
    orientation_error: NonNegativeFloat | None = None
    """Angle from the final tool orientation to the target (rad); None when it was free."""
    final_joints: list[FiniteFloat] | None = None
    """Joints after the motion (rad)."""
    trajectory: TrajectoryRecord | None = None
    """The executed trajectory, when the input asked for it."""
    max_tracking_error: NonNegativeFloat | None = None
    """Largest joint deviation from the commanded trajectory during the motion (rad)."""
    max_tool_tracking_error: NonNegativeFloat | None = None
    """Largest tool deviation from its commanded position during the motion (m)."""
