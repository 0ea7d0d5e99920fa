"""calibrate: fit the camera-to-world transform from paired marker observations."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, Position3, PositiveFloat, UnitQuaternionXYZW, Vector3
from .colors import SceneColor
from .outcome import BehaviorOutcome
from .pose import Pose
from .sequence import exactly_one_of


class CalibrationObservation(StrictModel):
    """One marker seen by the camera, with where the tool was (by joints or by position)."""

    camera_position: Position3
    """Marker position in the camera frame (m)."""
    joints: list[FiniteFloat] | None = None
    """Robot joints at that moment (rad); the tool position comes from FK."""
    tool_position: Position3 | None = None
    """Or the tool (marker) position directly, in the robot's base frame (m)."""

    @model_validator(mode="after")
    def _one_source(self) -> CalibrationObservation:
        if (self.joints is None) == (self.tool_position is None):
            raise ValueError("give exactly one of joints or tool_position")
        return self


class MarkerSweep(StrictModel):
    """The robot takes the marker on its tool to each station; the camera (the robot's
    simulated cell's) looks at it there, and each sighting is an observation."""

    stations: list[Position3] = Field(min_length=3)
    """Where the marker goes (world frame, m): at least three, spread in 3-D."""
    orientation: UnitQuaternionXYZW = (1.0, 0.0, 0.0, 0.0)
    """The tool's orientation at every station (world, xyzw; default: pointing down)."""
    marker_color: SceneColor = "green"
    marker_radius: PositiveFloat = 0.02
    """The marker is a sphere of this radius (m), centred at marker_offset."""
    speed_scale: FiniteFloat = Field(1.0, ge=0.01, le=1)
    """Fraction of the joint velocity and acceleration limits for the moves."""


def _one_source(schema: dict[str, Any]) -> None:
    exactly_one_of(schema, "observations", "sweep", ("array", "object"))


class CalibrateInput(StrictModel):
    """Paired observations (or a marker sweep that makes them) and the quality bar."""

    model_config = ConfigDict(json_schema_extra=_one_source)

    observations: list[CalibrationObservation] | None = Field(None, min_length=3)
    """At least three, not all on one line."""
    sweep: MarkerSweep | None = None
    """Or make the observations: the marker taken to stations and seen by the camera; a
    station the robot cannot reach, or where the camera does not see the marker exactly
    once, is left out (the outcome counts them)."""
    points_in: Literal["base", "world"] = "base"
    """Frame of the tool_position values: the robot's base frame, or the world frame."""
    marker_offset: Vector3 = (0.0, 0.0, 0.0)
    """Marker position in the tool frame (m), added to FK for observations given by joints."""
    good_rms: PositiveFloat = 0.002
    """RMS residual (m) at or below which the calibration is 'good'."""
    usable_rms: PositiveFloat = 0.01
    """RMS residual (m) above which the calibration is 'poor' and not usable."""

    @model_validator(mode="after")
    def _observed_or_swept(self) -> CalibrateInput:
        if (self.observations is None) == (self.sweep is None):
            raise ValueError("give exactly one of observations or sweep")
        return self


Quality = Literal["good", "marginal", "poor", "degenerate"]


class CalibrateOutcome(BehaviorOutcome):
    """The least-squares rigid transform and how well it explains the data."""

    camera_pose: Pose | None = None
    """Camera frame in the world frame."""
    camera_in_base: Pose | None = None
    """Camera frame in the robot's base frame (the thesis's R and d)."""
    rotation: list[list[FiniteFloat]] | None = None
    """R of base_p = R camera_p + d (3 x 3, rows)."""
    translation: Vector3 | None = None
    """d of base_p = R camera_p + d (m)."""
    residuals: list[FiniteFloat] | None = None
    """Per observation, distance between the mapped camera point and the tool point (m)."""
    rms: FiniteFloat | None = None
    """Root mean square of the residuals (m)."""
    max_residual: FiniteFloat | None = None
    quality: Quality | None = None
    """good (rms <= good_rms), marginal, poor (rms > usable_rms) or degenerate (the points
    do not span 3-D space well enough to fix a rotation)."""
    usable: bool = False
    """Whether the transform is fit for use (good or marginal)."""
    observations: list[CalibrationObservation] = Field(default_factory=list)
    """The observations fitted (a sweep's as it made them)."""
    skipped: list[str] = Field(default_factory=list)
    """Stations a sweep left out, each with why."""
