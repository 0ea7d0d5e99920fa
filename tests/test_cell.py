"""A robot's simulated cell: the scene's objects and camera in its own pybullet simulation."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.framework.cell import SimulatedCell
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.perception.detection import detect_in_frame
from robobasis.schemas.colors import hue_range
from robobasis.schemas.world import WorldObject

from ._scene import CUBE_CENTRE, SCENE


@pytest.fixture
def ur5(ur5_in_scene: Robot, registry: RobotRegistry) -> Robot:
    """The shared UR5 in the scene, sent home first (an earlier test may have left its arm
    between the camera and the scene)."""
    home = registry.behaviors.for_robot("home", ur5_in_scene).run(ur5_in_scene, None, {})
    assert home.status == "succeeded", home.message
    return ur5_in_scene


FRAMES = 10
"""Frames a position is seen in: one frame's depth noise moves a cube's fitted centre by
1-5 mm here (a 2.2 mm bias and the noise; 40 frames measured at each of three places), so
a single frame decided a 3 mm check by which noise draw it got, that is by how many frames
the tests before it had taken (alone, the placing test failed); the mean of 10 is within
1.9-2.9 mm."""


def _seen(
    cell: SimulatedCell, color: str, shape: str, size: float, frames: int = FRAMES
) -> np.ndarray | None:
    """Where the camera sees the object of that color (world, by its true pose): the mean
    over `frames` frames; None if a frame does not show it."""
    assert cell.camera_pose is not None
    seen = []
    for _ in range(frames):
        found = detect_in_frame(cell.capture(), hue_range(color), shape=shape, size=size)  # type: ignore[arg-type]
        if found.centre is None:
            return None
        seen.append(cell.camera_pose.act(found.centre))
    return np.asarray(np.mean(seen, axis=0))


def test_the_camera_sees_the_cube_where_the_scene_put_it(ur5: Robot) -> None:
    """The camera's frames, mapped by the camera's true pose, put the cube within 3 mm of the
    scene's cube centre (rendered by pybullet, fitted by the detector; FRAMES frames)."""
    assert ur5.cell is not None
    seen = _seen(ur5.cell, "yellow", "cube", 0.05)
    assert seen is not None
    assert np.linalg.norm(seen - np.array(CUBE_CENTRE)) < 3e-3


def test_placing_an_object_moves_it_in_the_simulation(ur5: Robot) -> None:
    """After place, the camera sees the cube at its new place; the cell records it."""
    cell = ur5.cell
    assert cell is not None
    moved = cell.objects["cube"].model_copy(
        update={
            "pose": cell.objects["cube"].pose.model_copy(update={"position": (0.42, 0.08, 0.025)})
        }
    )
    cell.place("cube", moved)
    try:
        seen = _seen(cell, "yellow", "cube", 0.05)
        assert seen is not None
        assert np.linalg.norm(seen - np.array([0.42, 0.08, 0.025])) < 3e-3
        assert cell.objects["cube"] == moved
    finally:
        cell.place("cube", SCENE.objects["cube"])


def test_the_marker_shows_where_it_is_put_and_hides(ur5: Robot) -> None:
    """A shown marker is seen at its position (within 3 mm); a hidden one is not seen."""
    cell = ur5.cell
    assert cell is not None
    cell.show_marker(np.array([0.30, 0.10, 0.20]), 0.02, "green")
    seen = _seen(cell, "green", "sphere", 0.02)
    assert seen is not None and np.linalg.norm(seen - [0.30, 0.10, 0.20]) < 3e-3
    cell.hide_marker()
    assert _seen(cell, "green", "sphere", 0.02, frames=1) is None


def test_a_new_simulation_gets_the_scene_as_it_started(registry: RobotRegistry) -> None:
    """No cell before connect; after a reconnect the cell is rebuilt in the new simulation,
    with the scene's objects where the scene starts them."""
    robot = registry.robot("ur5").reconfigured(executor="pybullet").in_scene(SCENE)
    assert robot.cell is None
    robot.connect()
    try:
        first = robot.cell
        assert first is not None
        first.place("cube", WorldObject.model_validate({"pose": {"position": (0.3, 0.1, 0.025)}}))
        robot.executor.disconnect()
        assert robot.cell is None
        robot.connect()
        second = robot.cell
        assert second is not None and second is not first
        assert second.objects["cube"] == SCENE.objects["cube"]
    finally:
        robot.executor.disconnect()


def test_a_scene_needs_the_pybullet_executor(registry: RobotRegistry) -> None:
    """in_scene on the kinematic executor is refused, naming the robot, its executor and the
    fix."""
    with pytest.raises(
        ValueError,
        match="robot 'ur5': a simulated scene needs the pybullet "
        "executor, and this robot runs on 'kinematic'; give it executor: pybullet",
    ):
        registry.robot("ur5").in_scene(SCENE)
