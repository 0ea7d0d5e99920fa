"""A recording's motion as one MeshCat animation: keyframes of every moving node.

Each robot's joints are keyed where the executor measured them, thinned so that linear
interpolation between keys stays within KEY_TOLERANCE of every measured sample (Ramer-Douglas-
Peucker in joint space); between motions a robot holds still with no keys. The viewer
interpolates the joints' node poses (three.js: positions linearly, rotations by slerp). Every
track runs to the recording's end, so that seeking to a time seeks every node alike.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.polyline import simplified
from robobasis.core.replay.meshes import joint_placements
from robobasis.core.replay.recording import STEP_PAUSE, Recording
from robobasis.core.replay.scene import (
    ROOT,
    Command,
    collision_path,
    moving_joints,
    object_pose,
    robot_path,
)

KEY_TOLERANCE = 1e-3
"""Largest joint error (rad or m) of the interpolated keys against the measured samples."""
JUMP = 1e-3
"""Seconds between the two keys of a jump (an object placed, a robot connected at home)."""


def animation_command(recording: Recording) -> Command:
    """MeshCat's set_animation for the whole recording, paused at its start."""
    end = max(recording.duration, 1e-3)
    animations: list[dict[str, Any]] = []
    for name, recorded in recording.robots.items():
        robot = recorded.robot
        times, joints = robot_keys(recording, name)
        times, joints = np.append(times, end), np.vstack([joints, joints[-1]])
        placements = [joint_placements(robot.model, q) for q in joints]
        for j in moving_joints(robot):
            poses = [p[j] for p in placements]
            animations.append(_clip(robot_path(name, j), times, poses))
    for name, poses in recording.objects.items():
        if len(poses) < 2:
            continue
        times_list, se3s = [0.0], [object_pose(poses[0][1])]
        for t, obj in poses[1:]:
            times_list += [max(t - JUMP, times_list[-1] + JUMP / 2), t]
            se3s += [se3s[-1], object_pose(obj)]
        times_list.append(max(end, times_list[-1] + JUMP))
        se3s.append(se3s[-1])
        animations.append(_clip(f"{ROOT}/objects/{name}", np.array(times_list), se3s))
    for k, step in enumerate(recording.steps):
        if step.collision is not None:  # shown while the step and its pause last
            shown = [(0.0, False), (step.start, True), (step.end + STEP_PAUSE, False), (end, False)]
            animations.append(_visibility(collision_path(k, step), shown))
    return {
        "type": "set_animation",
        "path": "",
        "animations": animations,
        "options": {"play": False, "repetitions": 1},
    }


def robot_keys(recording: Recording, name: str) -> tuple[FloatArray, FloatArray]:
    """A robot's keyed joints over the recording: times (s) and joints (rows)."""
    q = recording.robots[name].initial
    times, joints = [0.0], [q]
    for recorded in recording.motions:
        if recorded.robot != name:
            continue
        motion = recorded.motion
        start = recorded.start
        if start - JUMP > times[-1]:  # hold until the motion begins
            times.append(start - JUMP)
            joints.append(joints[-1])
        keep = simplified(motion.times, motion.positions, KEY_TOLERANCE)
        for t, qk in zip(motion.times[keep], motion.positions[keep], strict=True):
            at = start + float(t)
            if at <= times[-1]:
                at = times[-1] + JUMP / 2
            times.append(at)
            joints.append(qk)
    return np.array(times), np.array(joints)


def _clip(path: str, times: FloatArray, poses: list[pin.SE3]) -> dict[str, Any]:
    rounded = np.round(times, 4)
    positions = [[round(float(v), 5) for v in p.translation] for p in poses]
    quaternions = [[round(float(v), 5) for v in pin.Quaternion(p.rotation).coeffs()] for p in poses]
    return {
        "path": path,
        "clip": {
            "fps": 1,
            "name": "default",
            "tracks": [
                _track(".position", "vector3", rounded, positions),
                _track(".quaternion", "quaternion", rounded, quaternions),
            ],
        },
    }


def _visibility(path: str, shown: list[tuple[float, bool]]) -> dict[str, Any]:
    times = np.array([t for t, _ in shown])
    track = _track(".visible", "bool", np.round(times, 4), [v for _, v in shown])
    return {"path": path, "clip": {"fps": 1, "name": "default", "tracks": [track]}}


def _track(name: str, kind: str, times: FloatArray, values: list[Any]) -> dict[str, Any]:
    keys: list[dict[str, Any]] = []
    last = -1.0
    for t, value in zip(times.tolist(), values, strict=True):
        if t <= last:  # rounding made two keys one: the later wins
            keys[-1] = {"time": keys[-1]["time"], "value": value}
            continue
        keys.append({"time": t, "value": value})
        last = t
    return {"name": name, "type": kind, "keys": keys}


__all__ = ["JUMP", "KEY_TOLERANCE", "animation_command", "robot_keys"]
