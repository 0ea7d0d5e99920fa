"""The replay's animation: keys that reproduce the measured joints, nodes that compose to FK."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.replay.animation import (
    JUMP,
    KEY_TOLERANCE,
    animation_command,
    robot_keys,
)
from robobasis.core.replay.recording import Recording, world_T_root
from robobasis.core.replay.scene import robot_path

from ._replays import record_run


@pytest.fixture(scope="module")
def recording(registry: RobotRegistry) -> Recording:
    return record_run(registry, "ur5")[0]


def _interpolated(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(at, times, values[:, j]) for j in range(values.shape[1])])


def test_robot_keys_reproduce_every_measured_sample(recording: Recording) -> None:
    """The robot's keys, interpolated at every sample time of every motion, give the
    executor's joints within KEY_TOLERANCE (after the first JUMP of a motion, when the robot
    comes to its first step from where it rested: it connects at home)."""
    times, joints = robot_keys(recording, "ur5")
    assert np.all(np.diff(times) > 0)
    for recorded in recording.motions:
        later = recorded.motion.times > JUMP
        if not later.any():  # a motion of no length (home from home)
            continue
        at = recorded.start + recorded.motion.times[later]
        measured = recorded.motion.positions[later]
        assert np.max(np.abs(_interpolated(times, joints, at) - measured)) <= KEY_TOLERANCE + 1e-9


def test_the_animated_nodes_compose_to_the_tool_pose(recording: Recording) -> None:
    """At each key, the robot's node (its base in the world) times the last joint's node
    times the tool frame's placement is the robot's FK of the keyed joints (0.1 mm)."""
    robot = recording.robots["ur5"].robot
    command = animation_command(recording)
    pm = robot.model.pin_model
    tool = pm.frames[robot.model.tool_frame_id]
    path = robot_path("ur5", int(tool.parentJoint))
    (clip,) = [a["clip"] for a in command["animations"] if a["path"] == path]
    positions, quaternions = clip["tracks"]
    _, joints = robot_keys(recording, "ur5")
    assert len(positions["keys"]) == len(quaternions["keys"]) == len(joints) + 1  # + the end
    for k in range(0, len(joints), max(1, len(joints) // 40)):
        x, y, z, w = quaternions["keys"][k]["value"]
        node = pin.SE3(pin.Quaternion(w, x, y, z).matrix(), np.array(positions["keys"][k]["value"]))
        tool_in_world = world_T_root(robot) * node * tool.placement
        expected = robot.fk_world(joints[k])
        assert np.linalg.norm(tool_in_world.translation - expected.translation) < 1e-4
        assert np.linalg.norm(pin.log3(tool_in_world.rotation.T @ expected.rotation)) < 1e-4


def test_every_track_runs_to_the_end(recording: Recording) -> None:
    """Each clip's last key is at the recording's end, so seeking moves every node alike;
    the animation starts paused."""
    command = animation_command(recording)
    assert command["options"]["play"] is False
    for animation in command["animations"]:
        for track in animation["clip"]["tracks"]:
            assert track["keys"][-1]["time"] == pytest.approx(recording.duration, abs=1e-3)
