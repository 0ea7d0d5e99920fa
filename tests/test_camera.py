"""The simulated Kinect: vision-convention frames, metric depth, recorded frames."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as p
import pytest
from robobasis.core.perception.camera import KINECT, DepthNoise, RGBDFrame, render
from robobasis.core.perception.scene import add_object
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

from ._tabletop import CAMERA, TABLE


@pytest.fixture(scope="module")
def scene():  # type: ignore[no-untyped-def]
    client = p.connect(p.DIRECT)
    add_object(client, TABLE)
    add_object(
        client,
        WorldObject(
            pose=Pose(position=(0.55, 0.12, 0.04)),
            shape="box",
            size=(0.08, 0.08, 0.08),
            color="red",
        ),
    )
    yield client
    p.disconnect(client)


def test_kinect_intrinsics() -> None:
    """640 x 480 with a 43 degree vertical and about 57 degree horizontal field of view."""
    assert (KINECT.width, KINECT.height) == (640, 480)
    horizontal = np.degrees(2 * np.arctan(KINECT.width / 2 / KINECT.fx))
    assert abs(KINECT.vertical_fov_deg - 43.0) < 1e-9 and 55 < horizontal < 59


def test_camera_frame_is_the_vision_convention() -> None:
    """z looks at the target, x is right and y down in the image."""
    R = CAMERA.rotation
    view = np.array([0.45, 0.0, 0.0]) - CAMERA.translation
    assert np.allclose(R[:, 2], view / np.linalg.norm(view))
    assert R[:, 1] @ [0, 0, 1] < 0 and abs(np.linalg.det(R) - 1) < 1e-12


def test_depth_becomes_metric_points_in_the_world(scene: int) -> None:
    """The table top (z = 0) comes back at z = 0 within 1 mm; the cube's top face at 8 cm."""
    frame = render(scene, CAMERA)
    points = frame.points(world=True)
    table = points[(np.abs(points[:, 0] - 0.3) < 0.05) & (np.abs(points[:, 1]) < 0.05)]
    assert len(table) > 100 and np.abs(table[:, 2]).max() < 1e-3
    red = (frame.rgb[:, :, 0] > 150) & (frame.rgb[:, :, 1] < 80)
    cube = frame.points(red, world=True)
    top = cube[cube[:, 2] > 0.075]
    assert len(top) > 20 and np.abs(top[:, 2] - 0.08).max() < 1.5e-3
    assert np.all(np.abs(cube[:, 0] - 0.55) < 0.045) and np.all(np.abs(cube[:, 1] - 0.12) < 0.045)


def test_a_frame_is_pybullets_full_render(scene: int) -> None:
    """The frame (rendered without the segmentation mask nothing reads) has the colours and
    depth of pybullet's render with every buffer, pixel for pixel."""
    from robobasis.core.perception.camera import FAR, NEAR, view_matrix

    frame = render(scene, CAMERA)
    k = KINECT
    _, _, rgba, depth_buffer, _ = p.getCameraImage(
        k.width,
        k.height,
        viewMatrix=view_matrix(CAMERA),
        projectionMatrix=p.computeProjectionMatrixFOV(
            fov=k.vertical_fov_deg, aspect=k.width / k.height, nearVal=NEAR, farVal=FAR
        ),
        renderer=p.ER_TINY_RENDERER,
        physicsClientId=scene,
    )
    full = np.asarray(rgba, dtype=np.uint8).reshape(k.height, k.width, 4)[:, :, :3]
    np.testing.assert_array_equal(frame.rgb, full)
    d = np.asarray(depth_buffer, dtype=float).reshape(k.height, k.width)
    seen = d < 1.0 - 1e-7
    assert seen.mean() > 0.5  # the table fills most of the view
    expected = (FAR * NEAR / (FAR - (FAR - NEAR) * d)).astype(np.float32)
    np.testing.assert_array_equal(frame.depth[seen], expected[seen])


def test_depth_noise_follows_the_kinect_model(scene: int) -> None:
    """With noise on, depth scatters by the model's sigma at that range (about 2-3 mm)."""
    clean = render(scene, CAMERA).depth
    noisy = render(scene, CAMERA, noise=DepthNoise(seed=1)).depth
    both = np.isfinite(clean) & np.isfinite(noisy)
    z = clean[both]
    expected = 0.0012 + 0.0019 * (z - 0.4) ** 2
    ratio = np.std(noisy[both] - z) / np.sqrt(np.mean(expected**2))
    assert 0.9 < ratio < 1.1


def test_frames_save_and_load(scene: int, tmp_path: Path) -> None:
    """A frame written to .npz reads back identical, and gives the same colored cloud."""
    frame = render(scene, CAMERA)
    loaded = RGBDFrame.load(frame.save(tmp_path / "frame.npz"))
    assert np.array_equal(loaded.rgb, frame.rgb) and np.array_equal(
        loaded.depth, frame.depth, equal_nan=True
    )
    assert np.array_equal(loaded.cloud(world=True), frame.cloud(world=True))


def test_malformed_frame_file_is_named(tmp_path: Path) -> None:
    """A .npz that is not a frame names what is missing."""
    path = tmp_path / "bad.npz"
    np.savez(path, rgb=np.zeros((2, 2, 3)))
    with pytest.raises(ValueError, match="missing camera_pose, depth, intrinsics"):
        RGBDFrame.load(path)
