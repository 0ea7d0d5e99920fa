"""place_object: an object of the simulated scene moved, as an operator moves it."""

from __future__ import annotations

from typing import Any

import numpy as np
from robobasis.behaviors.place_object import PlaceObject
from robobasis.core.perception.detection import detect_in_frame
from robobasis.schemas.colors import hue_range
from robobasis.schemas.place_object import PlaceObjectInput
from robobasis.schemas.world import World

from ._scene import CUBE_CENTRE


def test_the_cube_is_where_it_was_placed(ur5_in_scene: Any) -> None:
    """The outcome gives the new pose; the camera sees the cube there (within 6 mm by the
    camera's true pose: the detector's error with Kinect depth noise at this far corner),
    100 mm from where it was; the robot does not move."""
    robot = ur5_in_scene
    before = robot.state().joints.copy()
    out = PlaceObject().run(robot, None, {"object_id": "cube", "position": [0.30, -0.08, 0.025]})
    try:
        assert out.status == "succeeded" and out.reason == "placed"
        assert out.pose is not None and out.pose.position == (0.30, -0.08, 0.025)
        cell = robot.cell
        frame = cell.capture()
        found = detect_in_frame(frame, hue_range("yellow"), shape="cube", size=0.05)
        seen = cell.camera_pose.act(found.centre)
        assert np.linalg.norm(seen - [0.30, -0.08, 0.025]) < 6e-3
        assert np.array_equal(robot.state().joints, before)
    finally:
        PlaceObject().run(robot, None, {"object_id": "cube", "position": list(CUBE_CENTRE)})


def test_an_unknown_object_is_named_with_the_scenes(ur5_in_scene: Any) -> None:
    """The check lists the scene's objects."""
    problems = PlaceObject().check(
        ur5_in_scene, World(), PlaceObjectInput(object_id="ball", position=(0.3, 0.0, 0.1))
    )
    assert [(p.field, p.message) for p in problems] == [
        (("object_id",), "unknown object 'ball' in the simulation; available: table, cube")
    ]


def test_a_robot_without_a_scene_is_told_how_to_get_one(connected: Any) -> None:
    """On the kinematic executor: the check and the run say what it needs."""
    inputs = PlaceObjectInput(object_id="cube", position=(0.3, 0.0, 0.1))
    problems = PlaceObject().check(connected("ur5"), World(), inputs)
    assert problems[0].message.startswith("ur5 has no simulated scene: place_object needs")
    out = PlaceObject().run(connected("ur5"), None, inputs)
    assert out.status == "refused" and out.reason == "not_connected"
