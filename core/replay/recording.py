"""A run as it happened, for a replay: robots, motions, steps, targets and objects in time.

A `Recording` is the runner's observer (`run_sequence(observer=...)`) and a motion listener of
every robot's executor. Its clock is the replay's time: the executed motions one after the
other on the executors' clocks, with STEP_PAUSE after each step so that a step that moves
nothing (a camera frame, a calibration fit, a refusal) still has a moment of its own.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.execution.executor import ExecutedMotion, MotionListener
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.tasks.runner import RunObserver, StepRecord
from robobasis.core.tasks.sequence import LoadedSequence
from robobasis.schemas.outcome import BehaviorOutcome, CollisionRecord
from robobasis.schemas.scene import SimulatedCamera
from robobasis.schemas.world import WorldObject

STEP_PAUSE = 0.3
"""Replay seconds after each step."""


class RecordedRobot(NamedTuple):
    """A robot of the run, as it stands in the world."""

    robot: Robot
    initial: FloatArray
    """Its joints when the run began (where it rests)."""


class RecordedMotion(NamedTuple):
    """One executed motion on the replay's clock."""

    robot: str
    start: float
    """Replay time (s) at which it began."""
    motion: ExecutedMotion


class RecordedStep(NamedTuple):
    """One run of one step (an item, an attempt)."""

    number: int
    """The step's position in the file (1-based)."""
    label: str
    robot: str
    behavior: str
    status: str
    reason: str
    message: str
    start: float
    end: float
    target: FloatArray | None
    """Where the step was asked to take the tool (world, m), when its input says."""
    collision: CollisionRecord | None


class Recording(RunObserver):
    """What a run did, gathered while it runs."""

    def __init__(self) -> None:
        self.file = ""
        self.robots: dict[str, RecordedRobot] = {}
        self.motions: list[RecordedMotion] = []
        self.steps: list[RecordedStep] = []
        self.objects: dict[str, list[tuple[float, WorldObject]]] = {}
        """Each object's pose from a time on (a place_object step moves one)."""
        self.camera: SimulatedCamera | None = None
        self.clock = 0.0
        """Replay seconds so far."""
        self._step_start = 0.0
        self._label = ""
        self._target: FloatArray | None = None
        self._listening: list[tuple[Robot, MotionListener]] = []

    # RunObserver ---------------------------------------------------------------------------

    def run_started(self, loaded: LoadedSequence, robots: dict[str, Robot]) -> None:
        self.file = str(loaded.path)
        world, scene = loaded.world(), loaded.sequence.simulation
        for name, obj in {**world.objects, **(scene.objects if scene else {})}.items():
            self.objects[name] = [(0.0, obj)]
        self.camera = scene.camera if scene else None
        for robot in robots.values():
            self.watch(robot)

    def step_started(self, label: str, robot: Robot, inputs: dict[str, Any]) -> None:
        self._step_start, self._label = self.clock, label
        self._target = _target_of(inputs, self.objects)

    def step_finished(self, record: StepRecord, outcome: BehaviorOutcome, robot: Robot) -> None:
        cell = robot.built_cell
        if cell is not None:  # a place_object step moved one of the cell's objects
            for name, obj in cell.objects.items():
                if name in self.objects and self.objects[name][-1][1] != obj:
                    self.objects[name].append((self.clock, obj))
        self.steps.append(
            RecordedStep(
                record.index,
                self._label,
                record.robot,
                record.behavior,
                record.status,
                record.reason,
                record.message,
                self._step_start,
                self.clock,
                self._target,
                outcome.collision,
            )
        )
        self.clock += STEP_PAUSE

    def run_finished(self) -> None:
        for robot, listener in self._listening:
            robot.executor.motion_listeners.remove(listener)
        self._listening.clear()

    # motions -------------------------------------------------------------------------------

    def watch(self, robot: Robot) -> None:
        """Record this robot's motions from now on (once however often it is called)."""
        if robot.name in self.robots:
            return
        self.robots[robot.name] = RecordedRobot(robot, np.array(robot.standing()))

        def listener(motion: ExecutedMotion) -> None:
            self.motions.append(RecordedMotion(robot.name, self.clock, motion))
            self.clock += float(motion.times[-1])

        self.listen(robot, listener)

    def listen(self, robot: Robot, listener: MotionListener) -> None:
        """Add a listener to the robot's executor until the run finishes."""
        robot.executor.motion_listeners.append(listener)
        self._listening.append((robot, listener))

    @property
    def duration(self) -> float:
        """Replay seconds from the start to the end of the last step."""
        return self.clock

    def step_at(self, label: str) -> RecordedStep | None:
        """The last run of the step with this label (its id, or '#N (behavior)')."""
        return next((s for s in reversed(self.steps) if s.label == label), None)


def _target_of(
    inputs: dict[str, Any], objects: dict[str, list[tuple[float, WorldObject]]]
) -> FloatArray | None:
    """The tool's goal a step's input names (reach: target_position + target_offset; align:
    its object's place), or None."""
    position = inputs.get("target_position")
    if position is None and inputs.get("object_id") in objects:
        position = objects[inputs["object_id"]][-1][1].pose.position
    if position is None:
        return None
    try:
        target = np.array(position, dtype=float).reshape(3)
        offset = inputs.get("target_offset")
        if offset is not None:
            target = target + np.array(offset, dtype=float).reshape(3)
    except (TypeError, ValueError):  # the behavior refuses such an input; nothing to draw
        return None
    return target if np.isfinite(target).all() else None


def world_T_root(robot: Robot) -> pin.SE3:
    """Where the root of the robot's model (its URDF's root link) stands in the world."""
    return robot.world_T_base * robot.model.root_T_base.inverse()


__all__ = [
    "STEP_PAUSE",
    "RecordedMotion",
    "RecordedRobot",
    "RecordedStep",
    "Recording",
    "world_T_root",
]
