"""find_colored_object: locate an object of a color in a colored point cloud (thesis 3.1)."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np
from pydantic import TypeAdapter, ValidationError
from robobasis.core.bounds import MAX_CLOUD_POINTS
from robobasis.core.errors import ConfigError, InvalidValue
from robobasis.core.fileio.reading import check_file_size
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, se3_from_pose
from robobasis.core.perception.camera import RGBDFrame
from robobasis.core.perception.detection import detect, detect_in_frame
from robobasis.schemas.colors import hue_range
from robobasis.schemas.find_colored_object import (
    Blob,
    FindColoredObjectInput,
    FindColoredObjectOutcome,
)
from robobasis.schemas.pointcloud import PointCloudArray
from robobasis.schemas.world import World

_CLOUD = TypeAdapter(PointCloudArray)


def load_cloud(path: str) -> np.ndarray:
    """An N x 6 cloud from .npy, or from .npz holding an array named 'cloud'."""
    file = Path(path)
    if not file.is_file():
        what = "a folder, not a file" if file.is_dir() else "no such file"
        raise FileNotFoundError(f"cloud_file {path}: {what}")
    check_file_size(file)
    if file.suffix == ".npz":
        with np.load(file) as data:
            if "cloud" not in data:
                raise InvalidValue(
                    f"cloud_file {path}: no array 'cloud' (has: {', '.join(data.files)})"
                )
            cloud = _CLOUD.validate_python(data["cloud"])
    elif file.suffix == ".npy":
        cloud = _CLOUD.validate_python(np.load(file, allow_pickle=False))
    else:
        raise InvalidValue(f"cloud_file {path}: expected a .npy or .npz file")
    MAX_CLOUD_POINTS.check(len(cloud), f"cloud_file {path}")
    return cloud


class FindColoredObject(Behavior[FindColoredObjectInput, FindColoredObjectOutcome]):
    """HSV threshold, blobs, outlier rejection, centroid; camera and world positions."""

    name = "find_colored_object"
    input_model = FindColoredObjectInput
    outcome_model = FindColoredObjectOutcome
    moves = False

    def check(
        self, robot: Robot | None, world: World, inputs: FindColoredObjectInput
    ) -> list[Problem]:
        """The cloud or frame file exists and holds what it should; a capture's robot has a
        camera."""
        if inputs.capture:
            if robot is not None and (robot.scene is None or robot.scene.camera is None):
                return [Problem(("capture",), _no_camera(robot))]
            return []
        try:
            if inputs.frame_file is not None:
                RGBDFrame.load(Path(inputs.frame_file))
            elif inputs.cloud_file is not None:
                load_cloud(inputs.cloud_file)
        except (OSError, ValueError, ValidationError) as exc:
            field = "frame_file" if inputs.frame_file is not None else "cloud_file"
            return [Problem((field,), str(exc))]
        return []

    def _run(
        self, robot: Robot, world: World, inputs: FindColoredObjectInput
    ) -> FindColoredObjectOutcome:
        object_id = inputs.object_id or inputs.color or "object"
        if inputs.hsv is not None:
            hsv = (inputs.hsv.hue, inputs.hsv.saturation, inputs.hsv.value)
        else:
            hsv = (hue_range(str(inputs.color)), (0.4, 1.0), (0.2, 1.0))
        try:
            if inputs.capture:
                result = self._in_frame(inputs, hsv, self._captured(robot))
            elif inputs.frame_file:
                result = self._in_frame(inputs, hsv, self._loaded(str(inputs.frame_file)))
            else:
                result = self._in_cloud(inputs, hsv)
        except (OSError, ValueError, ValidationError) as exc:
            return self.outcome(robot, "refused", "invalid_input", str(exc), object_id=object_id)
        return self._decide(robot, world, inputs, object_id, result)

    def _in_cloud(self, inputs: FindColoredObjectInput, hsv: _HSV) -> _Found:
        cloud = inputs.cloud if inputs.cloud is not None else load_cloud(str(inputs.cloud_file))
        found = detect(
            np.asarray(cloud),
            *hsv,
            cluster_distance=inputs.cluster_distance,
            outlier_mad=inputs.outlier_mad,
            min_points=inputs.min_points,
        )
        blobs = [
            Blob(position_camera=tuple(b.mean(axis=0).tolist()), n_points=len(b))
            for b in found.blobs
        ]
        detail = f"spread {found.spread * 1e3:.1f} mm" if found.spread is not None else ""
        return _Found(
            blobs, found.centroid, found.kept, found.spread, detail, f"{len(cloud)} points"
        )

    @staticmethod
    def _loaded(path: str) -> RGBDFrame:
        try:
            return RGBDFrame.load(Path(path))
        except (OSError, ValueError) as exc:
            raise InvalidValue(f"frame_file: {exc}") from exc

    @staticmethod
    def _captured(robot: Robot) -> RGBDFrame:
        cell = robot.cell
        if cell is None:
            raise ConfigError(_no_camera(robot))
        return cell.capture()

    def _in_frame(self, inputs: FindColoredObjectInput, hsv: _HSV, frame: RGBDFrame) -> _Found:
        """The object in an RGB-D frame, recorded or taken now."""
        found = detect_in_frame(
            frame,
            *hsv,
            shape=inputs.shape,
            size=inputs.size,
            outlier_mad=inputs.outlier_mad,
            min_pixels=inputs.min_points,
        )
        blobs = [Blob(position_camera=tuple(c.tolist()), n_points=n) for n, c in found.blobs]
        detail = (
            ""
            if found.residual is None
            else f"{inputs.shape} fit RMS {found.residual * 1e3:.2f} mm"
        )
        source = "the camera's frame" if inputs.capture else "the frame"
        return _Found(blobs, found.centre, found.n_points, None, detail, source)

    def _decide(
        self,
        robot: Robot,
        world: World,
        inputs: FindColoredObjectInput,
        object_id: str,
        found: _Found,
    ) -> FindColoredObjectOutcome:
        """No match, several blobs (a clear failure, never an average), or the object."""
        if found.centre is None:
            return self.outcome(
                robot,
                "failed",
                "no_match",
                f"no blob of at least {inputs.min_points} points matches {object_id} "
                f"in {found.source}",
                object_id=object_id,
            )
        if len(found.blobs) > 1:
            where = "; ".join(
                f"{b.n_points} points at {np.round(b.position_camera, 3).tolist()}"
                for b in found.blobs
            )
            return self.outcome(
                robot,
                "failed",
                "multiple_blobs",
                f"{len(found.blobs)} separate blobs match {object_id}: {where}; narrow the color "
                "range or the view",
                object_id=object_id,
                blobs=found.blobs,
            )
        position_world = None
        camera = inputs.camera_pose or world.camera_pose
        if camera is not None:
            position_world = tuple(float(v) for v in se3_from_pose(camera).act(found.centre))
        message = ", ".join(m for m in (f"{found.n_points} points", found.detail) if m)
        return self.outcome(
            robot,
            "succeeded",
            "found",
            message,
            object_id=object_id,
            position_camera=tuple(float(v) for v in found.centre),
            position_world=position_world,
            n_points=found.n_points,
            spread=found.spread,
            blobs=found.blobs,
        )


def _no_camera(robot: Robot) -> str:
    return (
        f"{robot.name} has no camera to capture with: capture: true needs the robot on the "
        "pybullet executor in a task file whose simulation: has a camera (or give frame_file "
        "or cloud_file)"
    )


_HSV = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]


class _Found(NamedTuple):
    blobs: list[Blob]
    centre: FloatArray | None
    n_points: int
    spread: float | None
    detail: str
    source: str
