"""find_colored_object: locate an object of a color in a colored point cloud (thesis 3.1)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import TypeAdapter, ValidationError
from robobasis.core.behavior import Behavior
from robobasis.core.camera import RGBDFrame
from robobasis.core.color import NAMED_HUES, detect
from robobasis.core.frames import se3_of
from robobasis.core.robot import Robot
from robobasis.core.vision import detect_in_frame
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
        raise FileNotFoundError(f"cloud_file {path}: no such file")
    if file.suffix == ".npz":
        with np.load(file) as data:
            if "cloud" not in data:
                raise ValueError(
                    f"cloud_file {path}: no array 'cloud' (has: {', '.join(data.files)})"
                )
            return _CLOUD.validate_python(data["cloud"])
    if file.suffix == ".npy":
        return _CLOUD.validate_python(np.load(file, allow_pickle=False))
    raise ValueError(f"cloud_file {path}: expected a .npy or .npz file")


class FindColoredObject(Behavior[FindColoredObjectInput, FindColoredObjectOutcome]):
    """HSV threshold, blobs, outlier rejection, centroid; camera and world positions."""

    name = "find_colored_object"
    input_model = FindColoredObjectInput
    outcome_model = FindColoredObjectOutcome
    moves = False

    def _run(
        self, robot: Robot, world: World, inputs: FindColoredObjectInput
    ) -> FindColoredObjectOutcome:
        object_id = inputs.object_id or inputs.color or "object"
        if inputs.hsv is not None:
            hue, saturation, value = inputs.hsv.hue, inputs.hsv.saturation, inputs.hsv.value
        else:
            hue, saturation, value = NAMED_HUES[str(inputs.color)], (0.4, 1.0), (0.2, 1.0)
        if inputs.frame_file is not None:
            return self._in_frame(robot, world, inputs, object_id, (hue, saturation, value))
        if inputs.cloud is not None:
            cloud = inputs.cloud
        else:
            try:
                cloud = load_cloud(str(inputs.cloud_file))
            except (OSError, ValueError, ValidationError) as exc:
                return self.outcome(
                    robot, "refused", "invalid_input", str(exc), object_id=object_id
                )
        found = detect(
            np.asarray(cloud),
            hue,
            saturation,
            value,
            cluster_distance=inputs.cluster_distance,
            outlier_mad=inputs.outlier_mad,
            min_points=inputs.min_points,
        )
        blobs = [
            Blob(position_camera=tuple(b.mean(axis=0).tolist()), n_points=len(b))
            for b in found.blobs
        ]
        if found.centroid is None:
            return self.outcome(
                robot,
                "failed",
                "no_match",
                f"no blob of at least {inputs.min_points} points matches {object_id} among "
                f"{len(cloud)} points",
                object_id=object_id,
            )
        if len(found.blobs) > 1:
            where = "; ".join(
                f"{b.n_points} points at {np.round(b.position_camera, 3).tolist()}" for b in blobs
            )
            return self.outcome(
                robot,
                "failed",
                "multiple_blobs",
                f"{len(blobs)} separate blobs match {object_id}: {where}; narrow the color range "
                "or "
                "the view",
                object_id=object_id,
                blobs=blobs,
            )
        position_camera = tuple(float(v) for v in found.centroid)
        position_world = None
        if world.camera_pose is not None:
            position_world = tuple(float(v) for v in se3_of(world.camera_pose).act(found.centroid))
        return self.outcome(
            robot,
            "succeeded",
            "found",
            f"{found.kept} points, spread {found.spread * 1e3:.1f} mm"
            if found.spread is not None
            else "",
            object_id=object_id,
            position_camera=position_camera,
            position_world=position_world,
            n_points=found.kept,
            spread=found.spread,
            blobs=blobs,
        )

    def _in_frame(
        self,
        robot: Robot,
        world: World,
        inputs: FindColoredObjectInput,
        object_id: str,
        hsv: tuple[tuple[float, float], tuple[float, float], tuple[float, float]],
    ) -> FindColoredObjectOutcome:
        """The same detection as on a live render, on a recorded RGB-D frame."""
        try:
            frame = RGBDFrame.load(Path(str(inputs.frame_file)))
        except (OSError, ValueError) as exc:
            return self.outcome(
                robot, "refused", "invalid_input", f"frame_file: {exc}", object_id=object_id
            )
        found = detect_in_frame(
            frame,
            *hsv,
            shape=inputs.shape,
            size=inputs.size,
            outlier_mad=inputs.outlier_mad,
            min_pixels=inputs.min_points,
        )
        blobs = [Blob(position_camera=tuple(c.tolist()), n_points=n) for n, c in found.blobs]
        if found.centre is None:
            return self.outcome(
                robot,
                "failed",
                "no_match",
                f"no blob of {object_id} in the frame",
                object_id=object_id,
            )
        if len(found.blobs) > 1:
            return self.outcome(
                robot,
                "failed",
                "multiple_blobs",
                f"{len(blobs)} separate blobs match {object_id} in the frame",
                object_id=object_id,
                blobs=blobs,
            )
        centre = tuple(float(v) for v in found.centre)
        position_world = None
        if world.camera_pose is not None:
            position_world = tuple(float(v) for v in se3_of(world.camera_pose).act(found.centre))
        message = f"{found.n_points} points"
        if found.residual is not None:
            message += f", {inputs.shape} fit RMS {found.residual * 1e3:.2f} mm"
        return self.outcome(
            robot,
            "succeeded",
            "found",
            message,
            object_id=object_id,
            position_camera=centre,
            position_world=position_world,
            n_points=found.n_points,
            spread=found.residual,
            blobs=blobs,
        )
