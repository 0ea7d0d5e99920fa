"""find_colored_object on colored point clouds: found, nothing, several blobs, files."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.find_colored_object import FindColoredObject
from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World


def _cube(
    rng: np.random.Generator, centre: list[float], rgb: tuple[int, int, int], n: int = 400
) -> np.ndarray:
    points = np.asarray(centre) + rng.uniform(-0.025, 0.025, size=(n, 3))
    colors = np.clip(np.asarray(rgb) + rng.normal(scale=8, size=(n, 3)), 0, 255)
    return np.hstack([points, colors])


def _scene(rng: np.random.Generator) -> np.ndarray:
    table = np.hstack(
        [
            rng.uniform([-0.5, -0.5, 1.0], [0.5, 0.5, 1.01], size=(3000, 3)),
            np.full((3000, 3), 150.0),
        ]
    )  # grey
    green = _cube(rng, [-0.2, 0.1, 0.95], (30, 200, 40))
    holes = np.hstack([np.full((50, 3), np.nan), np.full((50, 3), 200.0)])  # no depth
    return np.vstack([table, green, holes, _cube(rng, [0.1, -0.05, 0.9], (220, 20, 25))])


def test_finds_the_red_cube(connected: Any, rng: np.random.Generator) -> None:
    """The red cube's centroid (camera frame) within 3 mm; points without depth are skipped."""
    out = FindColoredObject().run(connected("ur5"), None, {"cloud": _scene(rng), "color": "red"})
    assert out.status == "succeeded" and out.reason == "found" and out.object_id == "red"
    assert np.linalg.norm(np.array(out.position_camera) - [0.1, -0.05, 0.9]) < 0.003
    assert out.n_points > 350 and out.position_world is None
    assert out.spread is not None
    assert 0.02 < out.spread < 0.03  # a 5 cm cube's points: RMS radius 25 mm


def test_world_position_uses_the_camera_calibration(
    connected: Any, rng: np.random.Generator
) -> None:
    """With a calibrated camera in the world, the world position is the mapped centroid."""
    world = World(camera_pose=Pose(position=(1.0, 0.0, 1.5), quaternion_xyzw=(1.0, 0.0, 0.0, 0.0)))
    out = FindColoredObject().run(connected("ur5"), world, {"cloud": _scene(rng), "color": "green"})
    assert out.position_camera is not None and out.position_world is not None
    x, y, z = out.position_camera
    assert np.allclose(out.position_world, [1.0 + x, -y, 1.5 - z])


def test_no_matching_points_is_a_clear_failure(connected: Any, rng: np.random.Generator) -> None:
    """No blue in the scene: failed, reason no_match, no position guessed."""
    out = FindColoredObject().run(connected("ur5"), None, {"cloud": _scene(rng), "color": "blue"})
    assert out.status == "failed" and out.reason == "no_match" and out.position_camera is None


def test_two_separate_blobs_are_reported_not_averaged(
    connected: Any, rng: np.random.Generator
) -> None:
    """Two red cubes: failed, reason multiple_blobs, both listed, no centroid between them."""
    cloud = np.vstack([_scene(rng), _cube(rng, [-0.3, -0.3, 0.9], (230, 10, 10))])
    out = FindColoredObject().run(connected("ur5"), None, {"cloud": cloud, "color": "red"})
    assert out.status == "failed" and out.reason == "multiple_blobs"
    assert len(out.blobs) == 2 and out.position_camera is None


def test_explicit_hsv_range(connected: Any, rng: np.random.Generator) -> None:
    """An explicit HSV range (hue in degrees) selects the green cube."""
    out = FindColoredObject().run(
        connected("ur5"),
        None,
        {"cloud": _scene(rng), "hsv": {"hue": [90, 150]}, "object_id": "marker"},
    )
    assert out.status == "succeeded" and out.object_id == "marker"
    assert np.linalg.norm(np.array(out.position_camera) - [-0.2, 0.1, 0.95]) < 0.003


@pytest.mark.parametrize("suffix", [".npy", ".npz"])
def test_cloud_from_a_file(
    connected: Any, rng: np.random.Generator, tmp_path: Path, suffix: str
) -> None:
    """A recorded cloud in .npy or .npz gives the same result as inline."""
    cloud = _scene(rng)
    path = tmp_path / f"scene{suffix}"
    if suffix == ".npy":
        np.save(path, cloud)
    else:
        np.savez(path, cloud=cloud)
    out = FindColoredObject().run(connected("ur5"), None, {"cloud_file": str(path), "color": "red"})
    inline = FindColoredObject().run(connected("ur5"), None, {"cloud": cloud, "color": "red"})
    assert out.status == "succeeded" and out.position_camera == inline.position_camera


def test_bad_inputs_are_refused(connected: Any, tmp_path: Path) -> None:
    """Wrong shapes, colors out of range, missing files and bad HSV bounds are refused."""
    robot = connected("ur5")
    cases: list[tuple[dict[str, Any], str]] = [
        ({"cloud": np.zeros((5, 4)), "color": "red"}, "shape N x 6"),
        ({"cloud": np.full((5, 6), 300.0), "color": "red"}, "0..255"),
        ({"cloud_file": str(tmp_path / "none.npy"), "color": "red"}, "no such file"),
        ({"cloud": np.zeros((5, 6)), "hsv": {"hue": [0, 400]}}, "hue bounds"),
        ({"cloud": np.zeros((5, 6))}, "give a color or an hsv range"),
    ]
    for inputs, expected in cases:
        out = FindColoredObject().run(robot, None, inputs)
        assert out.status == "refused" and expected in out.message, (inputs, out.message)


def test_recorded_frame_gives_the_live_result(connected: Any, tmp_path: Path) -> None:
    """A saved RGB-D frame runs through the same detection as the live render, shape fitted."""
    import pybullet as p
    from robobasis.core.perception.camera import look_at, render
    from robobasis.core.perception.detection import detect_in_frame
    from robobasis.core.perception.scene import add_object
    from robobasis.schemas.colors import hue_range
    from robobasis.schemas.world import WorldObject

    client = p.connect(p.DIRECT)
    try:
        add_object(
            client,
            WorldObject(
                pose=Pose(position=(0.45, 0.05, 0.025)), shape="box", size=(0.05,) * 3, color="red"
            ),
        )
        frame = render(client, look_at(np.array([1.4, 0.0, 1.0]), np.array([0.45, 0.0, 0.0])))
    finally:
        p.disconnect(client)
    live = detect_in_frame(frame, hue_range("red"), shape="cube", size=0.05)
    world = World(
        camera_pose=Pose(
            position=tuple(frame.camera_pose[:3, 3]),
            quaternion_xyzw=tuple(matrix_to_quaternion_xyzw(frame.camera_pose[:3, :3])),
        )
    )
    out = FindColoredObject().run(
        connected("ur5"),
        world,
        {
            "frame_file": str(frame.save(tmp_path / "frame.npz")),
            "color": "red",
            "shape": "cube",
            "size": 0.05,
        },
    )
    assert (
        out.position_camera is not None
        and live.centre is not None
        and out.position_world is not None
    )
    assert out.status == "succeeded" and np.allclose(out.position_camera, live.centre)
    assert np.linalg.norm(np.array(out.position_world) - [0.45, 0.05, 0.025]) < 3e-3


def test_capture_finds_the_cube_in_the_robots_camera(ur5_in_scene: Any) -> None:
    """capture: true takes a frame from the cell's camera; with the camera's true pose the
    cube's world position is within 3 mm of where the scene put it."""
    from robobasis.core.kinematics.frames import pose_from_se3

    from ._scene import CUBE_CENTRE

    truth = ur5_in_scene.cell.camera_pose
    out = FindColoredObject().run(
        ur5_in_scene,
        None,
        {
            "capture": True,
            "color": "yellow",
            "shape": "cube",
            "size": 0.05,
            "camera_pose": pose_from_se3(truth).model_dump(),
        },
    )
    assert out.status == "succeeded", out.message
    assert np.linalg.norm(np.array(out.position_world) - CUBE_CENTRE) < 3e-3
    assert "cube fit RMS" in out.message


def test_capture_needs_a_camera(connected: Any) -> None:
    """Without a simulated camera the check names the robot and the other sources."""
    from robobasis.schemas.find_colored_object import FindColoredObjectInput

    inputs = FindColoredObjectInput(capture=True, color="red")
    problems = FindColoredObject().check(connected("ur5"), World(), inputs)
    assert [p.field for p in problems] == [("capture",)]
    assert problems[0].message == (
        "ur5 has no camera to capture with: capture: true needs the robot on the pybullet "
        "executor in a task file whose simulation: has a camera (or give frame_file or "
        "cloud_file)"
    )
    out = FindColoredObject().run(connected("ur5"), None, inputs)
    assert out.status == "refused" and "has no camera" in out.message


def test_one_source_of_points(connected: Any, rng: np.random.Generator) -> None:
    """capture: true with a cloud is refused: exactly one source."""
    out = FindColoredObject().run(
        connected("ur5"), None, {"cloud": _scene(rng), "capture": True, "color": "red"}
    )
    assert out.status == "refused"
    assert "give exactly one of cloud, cloud_file, frame_file or capture: true" in out.message
