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


SIDE_ON = np.column_stack([[0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0]])
"""The tool's z axis along world -x: pointing away from the UR5 (at x = 0.8), toward the HP3JC."""
CUBE_WORLD = World(
    objects={"cube": WorldObject(pose=Pose(position=(0.4, 0.0, 0.1)), size=(0.05,) * 3)}
)
FROM_THE_UR5_SIDE = {
    "object_id": "cube",
    "grasp_point": [0.025, 0, 0],
    "approach_direction": [-1, 0, 0],
}
"""The cube's face toward the UR5, approached moving along -x: the approach starts between the
UR5 and the cube."""


def _side_on_at(connected: Any, position: list[float]) -> Any:
    """The UR5 with its tool at position, side-on (reached in joint space)."""
    from robobasis.behaviors.reach import Reach

    robot = connected("ur5")
    out = Reach().run(
        robot,
        CUBE_WORLD,
        {
            "target_position": position,
            "orientation": list(matrix_to_quaternion_xyzw(SIDE_ON)),
            "path": "joint",
        },
    )
    assert out.status == "succeeded", out.message
    return robot


def _beyond_the_cube(connected: Any) -> Any:
    """The UR5 with its tool on the cube's far side (x = 0.25, 10 cm above its top), side-on."""
    return _side_on_at(connected, [0.25, 0.0, 0.2])


def _before_the_cube(connected: Any) -> Any:
    """The UR5 with its tool 12.5 cm before the cube's face, 10 cm to the side and above."""
    return _side_on_at(connected, [0.55, 0.1, 0.2])


def _tool_path(robot: Any, positions: list[list[float]]) -> np.ndarray:
    return np.array([robot.fk_world(q).translation for q in positions])


def test_the_way_to_the_approach_keeps_clear_of_the_object(connected: Any) -> None:
    """From the cube's far side, the straight way to the approach's start passes through the
    cube: refused with the cube named and nothing moved (with approach_distance 0, the whole
    motion may touch the object and it goes through); with avoid: plan it goes around and the
    tool ends on the cube's face."""
    robot = _beyond_the_cube(connected)
    before = robot.state().joints.copy()
    out = Align().run(robot, CUBE_WORLD, FROM_THE_UR5_SIDE)
    assert (out.status, out.reason) == ("refused", "collision")
    assert "/ cube at" in out.message and "nothing moved" in out.message
    assert np.array_equal(robot.state().joints, before)
    through = Align().run(robot, CUBE_WORLD, {**FROM_THE_UR5_SIDE, "approach_distance": 0})
    assert through.status == "succeeded"  # the object touchable all along: the old meaning
    robot = _beyond_the_cube(connected)
    around = Align().run(robot, CUBE_WORLD, {**FROM_THE_UR5_SIDE, "avoid": "plan"})
    assert around.status == "succeeded", around.message
    assert np.linalg.norm(robot.state().tool_in_world.translation - [0.425, 0, 0.1]) < 1e-4


def test_the_approach_is_a_straight_line_along_the_axis(connected: Any) -> None:
    """The tool ends the motion with a straight 8 cm line along the approach direction: every
    recorded tool position of its last 8 cm lies within 0.5 mm of the approach axis, and the
    tool passes the approach's start."""
    robot = _before_the_cube(connected)
    out = Align().run(
        robot,
        CUBE_WORLD,
        {**FROM_THE_UR5_SIDE, "approach_distance": 0.08, "record_trajectory": True},
    )
    assert out.status == "succeeded", out.message
    assert out.trajectory is not None
    tool = _tool_path(robot, out.trajectory.positions)
    grasp, axis = np.array([0.425, 0.0, 0.1]), np.array([-1.0, 0.0, 0.0])
    along = (tool - grasp) @ -axis  # how far before the grasp point, along the axis
    last = tool[(along >= 0) & (along <= 0.08)]
    off_axis = np.linalg.norm((last - grasp) - np.outer((last - grasp) @ axis, axis), axis=1)
    assert len(last) >= 5 and off_axis.max() < 5e-4
    assert np.min(np.linalg.norm(tool - (grasp - 0.08 * axis), axis=1)) < 1e-4


def test_a_retreat_backs_off_along_the_axis(connected: Any) -> None:
    """retreat: 0.06 ends the tool 6 cm back from the grasp point along the axis; the errors
    reported are those of the aligned pose (under the tolerance)."""
    robot = _before_the_cube(connected)
    out = Align().run(robot, CUBE_WORLD, {**FROM_THE_UR5_SIDE, "retreat": 0.06})
    assert out.status == "succeeded", out.message
    assert out.position_error is not None and out.position_error < 1e-4
    end = robot.state().tool_in_world
    assert np.linalg.norm(end.translation - [0.485, 0.0, 0.1]) < 1e-4
    assert np.allclose(end.rotation[:, 2], [-1, 0, 0], atol=1e-3)


def test_a_blocked_approach_line_is_refused_before_anything_moves(connected: Any) -> None:
    """A 1 cm plate across the approach line, 3 cm before the cube's face: refused for the
    plate (only the object may be touched on the line; the arm behind the tool ends in it)
    and the robot has not moved."""
    robot = _before_the_cube(connected)
    before = robot.state().joints.copy()
    plate = WorldObject(pose=Pose(position=(0.455, 0.0, 0.1)), size=(0.01, 0.1, 0.1))
    world = World(objects={**CUBE_WORLD.objects, "plate": plate})
    out = Align().run(robot, world, {**FROM_THE_UR5_SIDE, "approach_distance": 0.06})
    assert (out.status, out.reason) == ("refused", "collision")
    assert "/ plate" in out.message and "nothing moved" in out.message
    assert np.array_equal(robot.state().joints, before)
