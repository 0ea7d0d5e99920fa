"""Rigid transforms at the edges: 4x4 matrices, Pinocchio SE3 and position + xyzw quaternion.

Quaternions are xyzw (the order pybullet, ROS and scipy use). Rotation errors are the angle
of the relative rotation, in radians.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from robobasis.core.errors import InvalidValue
from robobasis.schemas.pose import Pose

FloatArray = NDArray[np.float64]


def quaternion_xyzw_to_matrix(quaternion_xyzw: ArrayLike) -> FloatArray:
    """Rotation matrix of a unit quaternion given as (x, y, z, w); normalises it first."""
    x, y, z, w = np.asarray(quaternion_xyzw, dtype=float)
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm < 1e-12:
        raise InvalidValue(f"quaternion {list(map(float, (x, y, z, w)))} has no direction")
    return np.asarray(pin.Quaternion(w / norm, x / norm, y / norm, z / norm).matrix())


def matrix_to_quaternion_xyzw(rotation: ArrayLike) -> FloatArray:
    """Unit quaternion (x, y, z, w) of a rotation matrix, with w >= 0."""
    q = pin.Quaternion(np.asarray(rotation, dtype=float))
    xyzw = np.array([q.x, q.y, q.z, q.w])
    return -xyzw if xyzw[3] < 0 else xyzw


def se3(position: ArrayLike, quaternion_xyzw: ArrayLike | None = None) -> pin.SE3:
    """SE3 from a position and an optional xyzw quaternion (identity rotation if omitted)."""
    rotation = np.eye(3) if quaternion_xyzw is None else quaternion_xyzw_to_matrix(quaternion_xyzw)
    return pin.SE3(rotation, np.asarray(position, dtype=float).reshape(3))


def rotation_angle(r_a: ArrayLike, r_b: ArrayLike) -> float:
    """Angle in radians of the rotation taking r_a to r_b (accurate near zero too)."""
    relative = np.asarray(r_a, dtype=float).T @ np.asarray(r_b, dtype=float)
    return float(np.linalg.norm(pin.log3(relative)))


def _sine_and_cosine(rotations: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per N x 3 x 3 rotation: its skew part's vector (2 sin(angle) times the axis), and the
    angle's sine and cosine (from the trace)."""
    skew = np.stack(
        [
            rotations[:, 2, 1] - rotations[:, 1, 2],
            rotations[:, 0, 2] - rotations[:, 2, 0],
            rotations[:, 1, 0] - rotations[:, 0, 1],
        ],
        axis=1,
    )
    sine = 0.5 * np.sqrt(np.einsum("ij,ij->i", skew, skew))
    cosine = 0.5 * (np.trace(rotations, axis1=1, axis2=2) - 1.0)
    return skew, sine, cosine


def rotation_angles(r_a: FloatArray, r_b: FloatArray) -> FloatArray:
    """Per row, the angle (rad) of the rotation taking r_a[k] to r_b[k] (N x 3 x 3 each):
    atan2 of the relative rotation's sine (its skew part) and cosine (its trace), accurate
    near zero, where the arccos of the trace alone resolves no angle below ~1e-8."""
    _, sine, cosine = _sine_and_cosine(r_a.transpose(0, 2, 1) @ r_b)
    return np.asarray(np.arctan2(sine, cosine))


NEAR_HALF_TURN = 3.0
"""Angle (rad) above which `rotation_logs` hands a rotation to pin.log3: the skew part
vanishes at a half turn, and the axis is read from the symmetric part instead."""


def rotation_logs(rotations: FloatArray) -> FloatArray:
    """pin.log3 of each N x 3 x 3 rotation (the rotation vector, angle times axis) at once."""
    skew, sine, cosine = _sine_and_cosine(rotations)
    angle = np.arctan2(sine, cosine)
    # angle / (2 sin(angle)), its series below 1e-4 rad (error < 1e-17)
    small = sine < 1e-4
    factor = np.where(small, 0.5 + angle * angle / 12.0, angle / np.where(small, 1.0, 2 * sine))
    logs = factor[:, None] * skew
    for k in np.flatnonzero(angle > NEAR_HALF_TURN).tolist():
        logs[k] = pin.log3(rotations[k])
    return np.asarray(logs)


def pose_errors(achieved: pin.SE3, target: pin.SE3) -> tuple[float, float]:
    """Position error (m) and rotation error (rad) of achieved against target."""
    # from the relative pose, one C++ product: its translation is the offset turned into
    # the achieved frame, of the same length (2.6 us against 6 for numpy on both poses)
    relative = achieved.actInv(target)
    return (
        math.hypot(*relative.translation.tolist()),
        math.hypot(*pin.log3(relative.rotation).tolist()),
    )


def pose_errors_many(
    achieved: FloatArray, positions: FloatArray, rotations: FloatArray | None
) -> tuple[FloatArray, FloatArray | None]:
    """`pose_errors` of N poses at once: per row of achieved (N x 4 x 4), the position error
    (m) against positions (N x 3) and the rotation error (rad) against rotations (N x 3 x 3),
    or None for the rotation when rotations is None (a position-only target)."""
    gap = achieved[:, :3, 3] - positions
    position_error = np.sqrt(np.einsum("ij,ij->i", gap, gap))
    if rotations is None:
        return position_error, None
    return position_error, rotation_angles(achieved[:, :3, :3], rotations)


def pose_from_se3(pose: pin.SE3) -> Pose:
    """A pinocchio SE3 as the schemas' Pose (position, xyzw quaternion)."""
    q = matrix_to_quaternion_xyzw(pose.rotation)
    return Pose(
        position=tuple(float(v) for v in pose.translation),
        quaternion_xyzw=tuple(float(v) for v in q),
    )


def se3_from_pose(pose: Pose) -> pin.SE3:
    """The schemas' Pose as a pinocchio SE3."""
    return se3(pose.position, pose.quaternion_xyzw)
