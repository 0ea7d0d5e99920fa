"""Frames: quaternion conversions and pose errors."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.kinematics.frames import (
    matrix_to_quaternion_xyzw,
    pose_errors,
    pose_errors_many,
    quaternion_xyzw_to_matrix,
    rotation_angle,
    rotation_angles,
    rotation_logs,
    se3,
)


def test_quaternion_round_trip(rng: np.random.Generator) -> None:
    """matrix -> xyzw -> matrix is exact, and w >= 0."""
    for _ in range(20):
        R = pin.exp3(rng.normal(size=3))
        q = matrix_to_quaternion_xyzw(R)
        assert q[3] >= 0
        assert np.allclose(quaternion_xyzw_to_matrix(q), R, atol=1e-12)


def test_xyzw_order() -> None:
    """(0, 0, 1, 0) is a half turn about z: the order is x, y, z, w."""
    assert np.allclose(quaternion_xyzw_to_matrix([0, 0, 1, 0]), np.diag([-1, -1, 1]))


def test_zero_quaternion_is_rejected() -> None:
    """A quaternion with no direction raises ValueError."""
    with pytest.raises(ValueError, match="no direction"):
        se3([0, 0, 0], [0, 0, 0, 0])


def test_rotation_angle_is_accurate_near_zero() -> None:
    """Small angles keep their precision (no acos round-off at 1e-8 rad)."""
    assert math.isclose(
        rotation_angle(np.eye(3), pin.exp3(np.array([0, 0, 1e-8]))), 1e-8, rel_tol=1e-6
    )


def test_rotation_angles_of_many_pairs_agree_with_scipy(rng: np.random.Generator) -> None:
    """Row by row, the angles between two stacks of rotations are scipy's magnitudes of the
    relative rotation, from 1e-9 rad up to a half turn."""
    from scipy.spatial.transform import Rotation

    angles = np.concatenate([[1e-9, 1e-6, 1e-3, np.pi - 1e-6, np.pi], rng.uniform(0, np.pi, 40)])
    axes = rng.normal(size=(len(angles), 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    r_a = Rotation.random(len(angles), random_state=1).as_matrix()
    r_b = r_a @ Rotation.from_rotvec(axes * angles[:, None]).as_matrix()
    got = rotation_angles(r_a, r_b)
    expected = Rotation.from_matrix(r_a.transpose(0, 2, 1) @ r_b).magnitude()
    assert np.allclose(got, expected, rtol=1e-6, atol=1e-12)
    assert np.allclose(got, angles, rtol=1e-6, atol=1e-12)


def test_rotation_logs_are_pinocchios_log3(rng: np.random.Generator) -> None:
    """Row by row, the rotation vectors are pin.log3's, from 1e-12 rad to a half turn (where
    the skew part vanishes and the symmetric part gives the axis)."""
    angles = np.concatenate(
        [[0.0, 1e-12, 1e-5, 1e-4, 2.9, 3.1, np.pi - 1e-9], rng.uniform(0, 3, 30)]
    )
    axes = rng.normal(size=(len(angles), 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    rotations = np.array([pin.exp3(w) for w in axes * angles[:, None]])
    expected = np.array([pin.log3(r) for r in rotations])
    assert np.allclose(rotation_logs(rotations), expected, rtol=1e-9, atol=1e-14)


def test_pose_errors() -> None:
    """Position error in metres and rotation error in radians."""
    a = se3([0, 0, 0])
    b = pin.SE3(pin.exp3(np.array([0.3, 0, 0])), np.array([0.0, 0.4, 0.0]))
    position_error, rotation_error = pose_errors(a, b)
    assert math.isclose(position_error, 0.4) and math.isclose(rotation_error, 0.3)


def test_pose_errors_of_turned_poses_are_measured_in_the_world(rng: np.random.Generator) -> None:
    """Both errors of any two poses: the distance between their origins and the angle
    between their orientations (scipy's rotation as the oracle), however each is turned."""
    from scipy.spatial.transform import Rotation

    for _ in range(50):
        a, b = pin.SE3.Random(), pin.SE3.Random()
        a.translation = rng.uniform(-2, 2, 3)
        position_error, rotation_error = pose_errors(a, b)
        assert math.isclose(
            position_error, float(np.linalg.norm(a.translation - b.translation)), rel_tol=1e-12
        )
        angle = Rotation.from_matrix(a.rotation.T @ b.rotation).magnitude()
        assert math.isclose(rotation_error, angle, rel_tol=1e-9, abs_tol=1e-12)


def test_pose_errors_of_many_poses_are_those_of_each(rng: np.random.Generator) -> None:
    """pose_errors_many gives, row by row, what pose_errors gives for the pair; with no
    rotations, the position errors alone."""
    achieved = [pin.SE3.Random() for _ in range(40)]
    targets = [pin.SE3.Random() for _ in range(40)]
    for a in achieved:
        a.translation = rng.uniform(-2, 2, 3)
    stacked = np.array([a.homogeneous for a in achieved])
    positions = np.array([t.translation for t in targets])
    position_error, rotation_error = pose_errors_many(
        stacked, positions, np.array([t.rotation for t in targets])
    )
    expected = np.array([pose_errors(a, t) for a, t in zip(achieved, targets, strict=True)])
    assert rotation_error is not None
    assert np.allclose(position_error, expected[:, 0], rtol=1e-12)
    assert np.allclose(rotation_error, expected[:, 1], rtol=1e-9, atol=1e-12)
    alone, none = pose_errors_many(stacked, positions, None)
    assert none is None and np.array_equal(alone, position_error)
