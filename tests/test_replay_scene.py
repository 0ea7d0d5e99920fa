"""The replay's scene: objects in the scene's colors, the camera's true field of view, the
floor under the robots, robots at their bases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.perception.camera import KINECT
from robobasis.core.planning.obstacles import support_height
from robobasis.core.replay.recording import RecordedRobot, Recording, world_T_root
from robobasis.core.replay.scene import ROOT, scene_commands
from robobasis.schemas.colors import COLORS
from robobasis.schemas.scene import SimulatedCamera
from robobasis.schemas.world import WorldObject


@pytest.fixture(scope="module")
def cell(registry: RobotRegistry) -> Recording:
    """A recording of nothing yet: the UR5 and Baxter, a cube and the cell's camera."""
    recording = Recording()
    for name in ("ur5", "baxter"):
        robot = registry.robot(name)
        recording.robots[name] = RecordedRobot(robot, robot.resting())
    cube = WorldObject.model_validate(
        {"pose": {"position": [0.36, 0.0, 0.025]}, "size": [0.05, 0.05, 0.05], "color": "yellow"}
    )
    recording.objects["cube"] = [(0.0, cube)]
    recording.camera = SimulatedCamera(eye=(0.35, -1.15, 1.05), target=(0.33, 0.0, 0.12))
    return recording


def _by_path(recording: Recording, kind: str = "set_object") -> dict[str, dict]:  # type: ignore[type-arg]
    """The scene's last command of a kind for each path."""
    return {c["path"]: c for c in scene_commands(recording) if c["type"] == kind}


def test_objects_wear_the_scenes_colors(cell: Recording) -> None:
    """The cube is painted as the simulated scene paints yellow, at its pose."""
    commands = _by_path(cell)
    r, g, b = COLORS["yellow"].rgb
    material = commands[f"{ROOT}/objects/cube"]["object"]["materials"][0]
    assert material["color"] == (round(r * 255) << 16) | (round(g * 255) << 8) | round(b * 255)
    placed = [
        c
        for c in scene_commands(cell)
        if c["type"] == "set_transform" and c["path"] == f"{ROOT}/objects/cube"
    ]
    assert placed[-1]["matrix"][12:15] == pytest.approx([0.36, 0.0, 0.025])


def test_the_camera_is_drawn_with_the_kinects_field_of_view(cell: Recording) -> None:
    """Four edges leave the camera's eye; the angle between the top and bottom edges is the
    Kinect's 43 degree vertical field of view, and they straddle the camera's target."""
    lines = _by_path(cell)[f"{ROOT}/camera"]["object"]
    (array,) = [g["data"]["attributes"]["position"]["array"] for g in lines["geometries"]]
    points = np.asarray(array, dtype=float).reshape(-1, 3)
    eye = np.array([0.35, -1.15, 1.05])
    rays = [points[k + 1] - eye for k in range(0, len(points), 4)]
    assert all(np.allclose(points[k], eye, atol=1e-6) for k in range(0, len(points), 4))
    unit = [r / np.linalg.norm(r) for r in rays]
    top, bottom = (unit[0] + unit[1]) / 2, (unit[2] + unit[3]) / 2
    angle = math.degrees(
        math.acos(np.dot(top, bottom) / np.linalg.norm(top) / np.linalg.norm(bottom))
    )
    assert angle == pytest.approx(
        2 * math.degrees(math.atan(KINECT.height / 2 / KINECT.fy)), abs=0.01
    )
    assert angle == pytest.approx(43.0, abs=0.01)
    axis = np.mean(unit, axis=0)
    target = np.array([0.33, 0.0, 0.12]) - eye
    assert np.dot(axis, target) / np.linalg.norm(axis) / np.linalg.norm(target) > 0.9999


def test_robots_stand_at_their_bases_on_the_floor(cell: Recording) -> None:
    """Each robot's node is its model root in the world; the floor plate's top is at the
    lowest robot's feet."""
    commands, transforms = _by_path(cell), _by_path(cell, "set_transform")
    for name, recorded in cell.robots.items():
        matrix = np.array(transforms[f"{ROOT}/robots/{name}"]["matrix"]).reshape(4, 4).T
        assert np.allclose(matrix, world_T_root(recorded.robot).homogeneous, atol=1e-6)
    floor = commands[f"{ROOT}/floor"]["object"]
    top = (
        np.array(floor["object"]["matrix"]).reshape(4, 4).T[2, 3]
        + floor["geometries"][0]["depth"] / 2
    )
    lowest = min(
        support_height(r.robot.collision_geometry, r.robot.world_T_base)
        for r in cell.robots.values()
    )
    assert top == pytest.approx(lowest, abs=2e-3)
