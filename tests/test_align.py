"""align: tool at the grasp point, approach axis along the object's approach direction."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.behaviors.align import Align, aligned_rotation
from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World, WorldObject


def _tilted_cube() -> Pose:
    R = pin.exp3(np.array([0.0, 0.4, 0.3]))
    return Pose(position=(0.34, 0.02, 0.1), quaternion_xyzw=tuple(matrix_to_quaternion_xyzw(R)))


@pytest.mark.parametrize("name", ["hp3jc", "ur5", "baxter"])
def test_tool_axis_aligns_with_the_approach_direction(connected: Any, name: str) -> None:
    """The tool z axis ends along the object's approach direction (1e-3 rad) at the grasp point."""
    robot = connected(name)
    pose = _tilted_cube()
    out = Align().run(
        robot,
        None,
        {
            "object_id": "cube",
            "object_pose": pose.model_dump(),
            "grasp_point": [0.0, 0.0, 0.025],
            "standoff": 0.02,
        },
    )
    assert out.status == "succeeded", out.message
    object_T = pin.SE3(
        pin.Quaternion(pose.quaternion_xyzw[3], *pose.quaternion_xyzw[:3]).matrix(),
        np.array(pose.position),
    )
    approach = object_T.rotation @ [0, 0, -1.0]
    expected = object_T.act(np.array([0, 0, 0.025])) - 0.02 * approach
    tool = robot.state().tool_in_world
    assert np.linalg.norm(tool.translation - expected) < 1e-4
    assert np.arccos(np.clip(tool.rotation[:, 2] @ approach, -1, 1)) < 1e-3
    assert out.object_id == "cube"


def test_object_pose_comes_from_the_world(connected: Any) -> None:
    """Without object_pose, the object's pose is the world's."""
    world = World(objects={"cube": WorldObject(pose=_tilted_cube())})
    out = Align().run(connected("ur5"), world, {"object_id": "cube"})
    assert out.status == "succeeded", out.message


def test_unknown_object_is_refused_with_the_known_ones(connected: Any) -> None:
    """An object neither given nor in the world is refused, listing the known objects."""
    world = World(objects={"cube": WorldObject(pose=_tilted_cube())})
    out = Align().run(connected("ur5"), world, {"object_id": "sphere"})
    assert out.status == "refused" and out.reason == "unknown_object"
    assert "known objects: cube" in out.message


def test_aligned_rotation_turns_as_little_as_possible() -> None:
    """The rotation keeps the current x axis when it is already perpendicular to the approach."""
    current = np.eye(3)
    R = aligned_rotation(np.array([0.0, 0.0, 1.0]), current)
    assert np.allclose(R, np.eye(3))
    R = aligned_rotation(np.array([1.0, 0.0, 0.0]), current)  # approach along current x
    assert np.isclose(np.linalg.det(R), 1) and np.allclose(R[:, 2], [1, 0, 0])


def test_non_unit_approach_is_refused(connected: Any) -> None:
    """An approach direction that is not a unit vector is refused."""
    out = Align().run(
        connected("ur5"),
        None,
        {
            "object_id": "cube",
            "object_pose": _tilted_cube().model_dump(),
            "approach_direction": [0, 0, 2],
        },
    )
    assert out.status == "refused" and "approach_direction" in out.message
