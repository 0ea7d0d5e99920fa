"""The simulated cell of the main job: a robot in pybullet with a table, colored objects and
a Kinect-like camera, and what the thesis did with them (chapter 3): calibrate the camera
from a marker on the tool, and find a colored object in the camera's images.
"""

from __future__ import annotations

import itertools
import math
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
import pybullet as p

from robobasis import (
    KINECT,
    Behaviors,
    DepthNoise,
    FloatArray,
    Intrinsics,
    InvalidValue,
    PybulletExecutor,
    RGBDFrame,
    Robot,
    WorldObject,
    add_object,
    detect_in_frame,
    hue_range,
    look_at,
    move_object,
    render,
    rgba,
    rotation_angle,
    se3_from_pose,
)
from robobasis.schemas.calibrate import CalibrateOutcome
from robobasis.thesis._operator import end_if_stopped

KINECT_NOISE = DepthNoise()
TOOL_DOWN = (1.0, 0.0, 0.0, 0.0)
"""Tool z axis along world -z (xyzw)."""
# the camera of the cell: 1.3 m out and 1.1 m up, looking at the shared workspace
CAMERA_EYE = np.array([0.35, -1.15, 1.05])
CAMERA_TARGET = np.array([0.33, 0.0, 0.12])
MARKER_RADIUS = 0.02
MARKER_OFFSET = (0.0, 0.0, 0.04)
"""Marker centre in the tool frame (m): on the tool's axis, past the flange."""
MARKER_COLOR = "green"


def camera_truth() -> pin.SE3:
    """The camera's true pose in the world (what calibration must recover)."""
    return look_at(CAMERA_EYE, CAMERA_TARGET)


class Cell:
    """Scene objects, a camera and a tool marker in one robot's pybullet simulation."""

    def __init__(
        self,
        robot: Robot,
        objects: dict[str, WorldObject],
        *,
        camera_pose: pin.SE3 | None = None,
        intrinsics: Intrinsics = KINECT,
        noise: DepthNoise | None = KINECT_NOISE,
    ) -> None:
        executor = robot.executor
        if not isinstance(executor, PybulletExecutor) or executor.simulation is None:
            raise InvalidValue(f"{robot.name}: a cell needs a connected pybullet executor")
        self.robot = robot
        self.simulation = executor.simulation
        self.camera_pose = camera_pose or camera_truth()
        self.intrinsics = intrinsics
        self.noise = noise
        self.objects = dict(objects)
        self.bodies = {name: self.simulation.run(add_object, obj) for name, obj in objects.items()}
        visual = self.simulation.pybullet(
            "createVisualShape", p.GEOM_SPHERE, radius=MARKER_RADIUS, rgbaColor=rgba(MARKER_COLOR)
        )
        self.marker = self.simulation.pybullet(
            "createMultiBody", baseMass=0.0, baseVisualShapeIndex=visual
        )
        self.marker_visible(False)
        self._frames = 0

    def marker_visible(self, visible: bool) -> None:
        """Show the marker at the tool, or park it out of view."""
        if visible:
            tool = self.robot.state().tool_in_world
            position = tool.act(np.array(MARKER_OFFSET))
        else:
            position = np.array([0.0, 0.0, -10.0])
        self.simulation.pybullet(
            "resetBasePositionAndOrientation", self.marker, position.tolist(), [0, 0, 0, 1]
        )

    def place(self, name: str, obj: WorldObject) -> None:
        """Move a scene object."""
        self.objects[name] = obj
        self.simulation.run(move_object, self.bodies[name], obj)

    def capture(self) -> RGBDFrame:
        """An RGB-D frame from the camera (with the depth noise model)."""
        self._frames += 1
        noise = (
            None
            if self.noise is None
            else DepthNoise(
                self.noise.sigma0, self.noise.sigma2, self.noise.z0, self.noise.seed + self._frames
            )
        )
        frame: RGBDFrame = self.simulation.run(
            render, self.camera_pose, self.intrinsics, noise=noise
        )
        return frame


def calibration_targets() -> list[FloatArray]:
    """Marker positions for calibration (world), like the thesis's Table 3.2 sweep: two
    heights, a 3 x 5 grid of stations across the workspace, reached with the tool down."""
    targets = []
    for z, x in itertools.product((0.12, 0.28), (0.25, 0.32, 0.40)):
        for y in (-0.16, -0.08, 0.0, 0.08, 0.16):
            targets.append(np.array([x, y, z]))
    return targets


class CameraCalibration(NamedTuple):
    outcome: CalibrateOutcome
    position_error_mm: float
    """Recovered camera position against the truth."""
    rotation_error_deg: float
    observations: int


def calibrate_camera(
    cell: Cell, behaviors: Behaviors, *, speed_scale: float = 1.0
) -> CameraCalibration:
    """Move the marker through the calibration targets, detect it in each frame, and fit."""
    robot = cell.robot
    reach = behaviors.for_robot("reach", robot)
    observations: list[dict[str, Any]] = []
    marker = np.array(MARKER_OFFSET)
    for target in calibration_targets():
        tool_target = target + np.array([0.0, 0.0, marker[2]])  # tool down: the marker hangs below
        out = reach.run(
            robot,
            None,
            {
                "target_position": tool_target.tolist(),
                "orientation": list(TOOL_DOWN),
                "path": "joint",
                "speed_scale": speed_scale,
            },
        )
        if end_if_stopped(out).status != "succeeded":
            continue
        cell.marker_visible(True)
        frame = cell.capture()
        cell.marker_visible(False)
        found = detect_in_frame(frame, hue_range(MARKER_COLOR), shape="sphere", size=MARKER_RADIUS)
        if found.centre is None or len(found.blobs) != 1:
            continue
        observations.append(
            {"camera_position": found.centre.tolist(), "joints": robot.state().joints.tolist()}
        )
    outcome = behaviors.for_robot("calibrate", robot).run(
        robot, None, {"observations": observations, "marker_offset": list(MARKER_OFFSET)}
    )
    truth = cell.camera_pose
    if outcome.camera_pose is None:
        return CameraCalibration(outcome, math.inf, math.inf, len(observations))
    estimate = se3_from_pose(outcome.camera_pose)
    return CameraCalibration(
        outcome,
        float(np.linalg.norm(estimate.translation - truth.translation) * 1e3),
        math.degrees(rotation_angle(estimate.rotation, truth.rotation)),
        len(observations),
    )
