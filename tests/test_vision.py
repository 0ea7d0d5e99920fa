"""Colored-object detection in RGB-D frames: the cube's centre, not its visible surface."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from robobasis.core.perception.camera import DepthNoise, look_at, render
from robobasis.core.perception.color import NAMED_HUES
from robobasis.core.perception.scene import add_object, move_object
from robobasis.core.perception.vision import detect_in_frame, hsv_mask
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

CAMERA = look_at(np.array([1.4, 0.0, 1.0]), np.array([0.45, 0.0, 0.0]))


def _cube(x: float, y: float, yaw: float, color: str = "red") -> WorldObject:
    return WorldObject(
        pose=Pose(position=(x, y, 0.025), quaternion_xyzw=(0, 0, np.sin(yaw / 2), np.cos(yaw / 2))),
        shape="box",
        size=(0.05,) * 3,
        color=color,
    )


@pytest.fixture(scope="module")
def scene():  # type: ignore[no-untyped-def]
    client = p.connect(p.DIRECT)
    add_object(
        client,
        WorldObject(
            pose=Pose(position=(0.5, 0.0, -0.01)), shape="box", size=(1.2, 1.2, 0.02), color="white"
        ),
    )
    cube = add_object(client, _cube(0.5, 0.1, 0.0))
    sphere = add_object(
        client,
        WorldObject(
            pose=Pose(position=(0.3, -0.2, 0.03)), shape="sphere", size=(0.03,), color="green"
        ),
    )
    yield client, cube, sphere
    p.disconnect(client)


def _world(frame, point):  # type: ignore[no-untyped-def]
    return frame.camera_pose[:3, :3] @ point + frame.camera_pose[:3, 3]


def test_cube_centre_within_3_mm_over_random_placements(scene) -> None:  # type: ignore[no-untyped-def]
    """20 random placements and yaws, Kinect depth noise: the fitted centre is within 3 mm of
    the truth, while the visible surface's centroid sits about 16 mm off."""
    client, cube, _ = scene
    rng = np.random.default_rng(7)
    errors, surface = [], []
    for i in range(20):
        x, y, yaw = rng.uniform(0.25, 0.7), rng.uniform(-0.3, 0.3), rng.uniform(0, np.pi)
        move_object(client, cube, _cube(x, y, yaw))
        frame = render(client, CAMERA, noise=DepthNoise(seed=i))
        found = detect_in_frame(frame, NAMED_HUES["red"], shape="cube", size=0.05)
        truth = np.array([x, y, 0.025])
        errors.append(np.linalg.norm(_world(frame, found.centre) - truth))
        surface.append(np.linalg.norm(_world(frame, found.surface_centroid) - truth))
    assert max(errors) < 3e-3
    assert 0.010 < np.mean(surface) < 0.025


def test_sphere_centre_from_its_known_radius(scene) -> None:  # type: ignore[no-untyped-def]
    """A 3 cm sphere's centre within 3 mm."""
    client, _, _ = scene
    frame = render(client, CAMERA, noise=DepthNoise(seed=3))
    found = detect_in_frame(frame, NAMED_HUES["green"], shape="sphere", size=0.03)
    assert np.linalg.norm(_world(frame, found.centre) - [0.3, -0.2, 0.03]) < 3e-3


def test_no_match_and_several_blobs(scene) -> None:  # type: ignore[no-untyped-def]
    """No blue in the scene gives no centre; two red cubes give two blobs."""
    client, cube, _ = scene
    move_object(client, cube, _cube(0.5, 0.1, 0.0))
    frame = render(client, CAMERA)
    assert detect_in_frame(frame, NAMED_HUES["blue"]).centre is None
    second = add_object(client, _cube(0.35, -0.25, 0.3))
    try:
        assert len(detect_in_frame(render(client, CAMERA), NAMED_HUES["red"]).blobs) == 2
    finally:
        p.removeBody(second, physicsClientId=client)


def test_red_hue_wraps_around_zero() -> None:
    """OpenCV's hue scale (0-180) and the wrap through 0 degrees are handled."""
    rgb = np.array([[[230, 10, 40], [230, 40, 10], [10, 230, 10]]], dtype=np.uint8)
    assert hsv_mask(rgb, (340, 15), (0.4, 1), (0.2, 1)).tolist() == [[True, True, False]]
