"""A task file's simulated cell: objects and a camera that exist in each simulation.

The world (`schemas.world`) is what the robots know; the scene is what is there. A robot on
the pybullet executor gets the scene's objects and camera in its own simulation (the thesis:
each robot in a world of its own), so that a calibrate step can watch its marker and a
find_colored_object step can look at the objects, and a place_object step can move one.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, Position3
from .world import WorldObject


class DepthNoiseModel(StrictModel):
    """Axial depth noise sigma(z) = sigma0 + sigma2 (z - z0)^2 (Nguyen et al. 2012, Kinect)."""

    sigma0: FiniteFloat = Field(0.0012, ge=0, le=0.1)
    """Noise at z0 (m)."""
    sigma2: FiniteFloat = Field(0.0019, ge=0, le=0.1)
    """Growth with the squared distance from z0 (m per m^2)."""
    z0: FiniteFloat = Field(0.4, ge=0, le=10)
    """Distance of least noise (m)."""
    seed: int = Field(0, ge=0)
    """Frame k of a simulation (from 1) draws its noise with seed + k."""


class SimulatedCamera(StrictModel):
    """A Kinect-like RGB-D camera (640 x 480, 43 deg vertical field of view, 0.4-4.5 m) at
    eye, looking at target (world frame); image up is towards world +z."""

    eye: Position3
    """The camera's optical centre (world, m)."""
    target: Position3
    """A point on its optical axis (world, m)."""
    depth_noise: DepthNoiseModel | None = DepthNoiseModel()
    """The depth noise model; null for exact depth."""

    @model_validator(mode="after")
    def _looks_somewhere(self) -> SimulatedCamera:
        axis = [t - e for t, e in zip(self.target, self.eye, strict=True)]
        if sum(a * a for a in axis) < 1e-6:
            raise ValueError(f"eye and target are the same point {list(self.eye)}")
        if axis[0] ** 2 + axis[1] ** 2 < 1e-9:
            raise ValueError(
                "the camera looks straight up or down: image up is undefined; move the target "
                "sideways a little"
            )
        return self


class Scene(StrictModel):
    """What each simulated robot's cell holds."""

    objects: dict[str, WorldObject] = {}
    """Objects by name, at their starting poses (world frame)."""
    camera: SimulatedCamera | None = None
    """The cell's camera; none: the scene cannot be looked at."""


__all__ = ["DepthNoiseModel", "Scene", "SimulatedCamera"]
