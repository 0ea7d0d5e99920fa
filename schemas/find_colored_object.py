"""find_colored_object: threshold a colored point cloud in HSV and locate the object."""

from __future__ import annotations

from typing import Literal

from pydantic import ConfigDict, Field, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, PositiveFloat, Vector3
from .colors import NamedColor
from .outcome import BehaviorOutcome
from .pointcloud import PointCloudArray
from .pose import Pose


class HSVRange(StrictModel):
    """Hue in degrees [0, 360) (low > high wraps through 0, as red needs); saturation and
    value in [0, 1]."""

    hue: tuple[FiniteFloat, FiniteFloat]
    saturation: tuple[FiniteFloat, FiniteFloat] = (0.4, 1.0)
    value: tuple[FiniteFloat, FiniteFloat] = (0.2, 1.0)

    @model_validator(mode="after")
    def _in_range(self) -> HSVRange:
        if not all(0 <= h < 360 for h in self.hue):
            raise ValueError(f"hue bounds must lie in [0, 360) degrees, got {self.hue}")
        for name, (lo, hi) in (("saturation", self.saturation), ("value", self.value)):
            if not (0 <= lo <= hi <= 1):
                raise ValueError(
                    f"{name} bounds must satisfy 0 <= low <= high <= 1, got {(lo, hi)}"
                )
        return self


class FindColoredObjectInput(StrictModel):
    """The cloud (inline or a file) and the color to look for."""

    model_config = ConfigDict(arbitrary_types_allowed=True)

    cloud: PointCloudArray | None = None
    """N x 6: x, y, z in the camera frame (m), r, g, b (0-255); non-finite xyz = no depth."""
    cloud_file: str | None = None
    """Or a file: .npy (N x 6) or .npz with an array 'cloud'."""
    frame_file: str | None = None
    """Or a recorded RGB-D frame (.npz, as the simulated camera saves them)."""
    capture: bool = False
    """Or true: a frame taken now by the robot's camera (its simulated cell's, in a task file
    whose simulation: has a camera); its pose there is the truth, not known to the robot:
    give camera_pose (a calibration's) for a position in the world."""
    shape: Literal["cube", "sphere"] | None = None
    """The object's shape, to fit its centre instead of the visible surface's centroid."""
    size: PositiveFloat | None = None
    """The cube's side or the sphere's radius (m), with shape."""
    color: NamedColor | None = None
    hsv: HSVRange | None = None
    """Explicit HSV range; overrides color."""
    object_id: str | None = None
    """Name for the result (default: the color)."""
    camera_pose: Pose | None = None
    """The camera in the world (e.g. a calibrate step's camera_pose); default: the world's."""
    min_points: int = Field(20, ge=1)
    """Fewer matching points than this count as no match."""
    cluster_distance: PositiveFloat = 0.02
    """Points closer than this (m) belong to the same blob."""
    outlier_mad: PositiveFloat = 3.0
    """Points further than this many median absolute deviations from the median are outliers."""

    @model_validator(mode="after")
    def _sources(self) -> FindColoredObjectInput:
        given = [x is not None for x in (self.cloud, self.cloud_file, self.frame_file)]
        if sum(given) + self.capture != 1:
            raise ValueError("give exactly one of cloud, cloud_file, frame_file or capture: true")
        if (self.shape is None) != (self.size is None):
            raise ValueError("give shape and size together")
        if self.color is None and self.hsv is None:
            raise ValueError("give a color or an hsv range")
        return self


class Blob(StrictModel):
    """A connected group of matching points."""

    position_camera: Vector3
    n_points: int


class FindColoredObjectOutcome(BehaviorOutcome):
    """Where the object is, or why it was not found."""

    object_id: str | None = None
    position_camera: Vector3 | None = None
    """Centroid in the camera frame (m)."""
    position_world: Vector3 | None = None
    """Centroid in the world frame (m); None without a camera calibration."""
    n_points: int = 0
    """Matching points kept after outlier rejection."""
    spread: FiniteFloat | None = None
    """RMS distance of the kept points from the centroid (m)."""
    blobs: list[Blob] = Field(default_factory=list)
    """Every blob found, largest first (several: reason multiple_blobs)."""
