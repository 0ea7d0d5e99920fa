"""A robot's simulated cell: the scene's objects and camera in its pybullet simulation.

Built from a task file's `simulation:` (`schemas.scene.Scene`) in the simulation of one
robot's pybullet executor (each robot has its own, as in the thesis's Gazebo). It renders the
camera, shows a calibration marker where it is told (a sphere without collision shape, so
that it never touches the robot), and moves objects when a task says an object was placed.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p
from robobasis.core.errors import ConfigError
from robobasis.core.execution.errors import ExecutorError
from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.execution.simulation_process import SimulationProcess
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.perception.camera import KINECT, DepthNoise, RGBDFrame, look_at, render
from robobasis.core.perception.scene import add_object, move_object, rgba
from robobasis.schemas.colors import SceneColor
from robobasis.schemas.scene import Scene
from robobasis.schemas.world import WorldObject

PARKED = (0.0, 0.0, -10.0)
"""Where a hidden marker waits (m): out of every camera's view."""


class SimulatedCell:
    """The scene in one connected pybullet simulation."""

    def __init__(self, executor: PybulletExecutor, scene: Scene) -> None:
        if executor.simulation is None:
            raise ExecutorError(
                f"the pybullet executor of {executor.model.name} is not connected; connect "
                "the robot before building its cell"
            )
        self.simulation: SimulationProcess = executor.simulation
        self.scene = scene
        self.objects = dict(scene.objects)
        """The objects where they are now (place moves them)."""
        self.bodies = {
            name: self.simulation.run(add_object, obj) for name, obj in scene.objects.items()
        }
        self.camera_pose: pin.SE3 | None = (
            None
            if scene.camera is None
            else look_at(np.array(scene.camera.eye), np.array(scene.camera.target))
        )
        """The camera's true pose in the world (what calibration has to find)."""
        self._marker: tuple[int, float, SceneColor] | None = None
        self._frames = 0

    def capture(self) -> RGBDFrame:
        """An RGB-D frame from the camera, with the scene's depth noise (a new draw each)."""
        camera = self.scene.camera
        if camera is None or self.camera_pose is None:
            raise ConfigError("the task file's simulation: has no camera; give it one")
        self._frames += 1  # frame k (from 1) draws its noise with seed + k
        model = camera.depth_noise
        noise = (
            None
            if model is None
            else DepthNoise(model.sigma0, model.sigma2, model.z0, model.seed + self._frames)
        )
        frame: RGBDFrame = self.simulation.run(render, self.camera_pose, KINECT, noise=noise)
        return frame

    def show_marker(self, position: FloatArray, radius: float, color: SceneColor) -> None:
        """A marker sphere at position (world): a new body when its look changes."""
        if self._marker is None or self._marker[1:] != (radius, color):
            self.hide_marker()
            visual = self.simulation.pybullet(
                "createVisualShape", p.GEOM_SPHERE, radius=radius, rgbaColor=rgba(color)
            )
            body = self.simulation.pybullet(
                "createMultiBody", baseMass=0.0, baseVisualShapeIndex=visual
            )
            self._marker = (int(body), radius, color)
        self._put(self._marker[0], np.asarray(position, dtype=float))

    def hide_marker(self) -> None:
        """Park the marker out of view."""
        if self._marker is not None:
            self._put(self._marker[0], np.array(PARKED))

    def place(self, name: str, obj: WorldObject) -> None:
        """Move a scene object (the caller has checked that the scene has it)."""
        self.objects[name] = obj
        self.simulation.run(move_object, self.bodies[name], obj)

    def _put(self, body: int, position: FloatArray) -> None:
        self.simulation.pybullet(
            "resetBasePositionAndOrientation", body, position.tolist(), [0.0, 0.0, 0.0, 1.0]
        )


__all__ = ["SimulatedCell"]
