"""A skill file: a DMP learned from one demonstration, in the motion library (JSON)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ._types import FiniteFloat, PositiveFloat

Matrix3 = tuple[
    tuple[FiniteFloat, FiniteFloat, FiniteFloat],
    tuple[FiniteFloat, FiniteFloat, FiniteFloat],
    tuple[FiniteFloat, FiniteFloat, FiniteFloat],
]


class DMPParametersModel(BaseModel):
    """The DMP's open parameters (see robobasis.core.learning.dmp)."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    formulation: Literal["hoffmann", "ijspeert"] = "hoffmann"
    n_kernels: int = Field(50, ge=2)
    stiffness: PositiveFloat = 150.0
    alpha: PositiveFloat = 4.6
    width: PositiveFloat = 1.0
    regularization: float = Field(1e-9, ge=0)


class PositionPrimitive(BaseModel):
    """Weights of the 3-D position DMP and the demonstration's start and goal (world, m)."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    weights: list[tuple[FiniteFloat, FiniteFloat, FiniteFloat]]
    start: tuple[FiniteFloat, FiniteFloat, FiniteFloat]
    goal: tuple[FiniteFloat, FiniteFloat, FiniteFloat]
    amplitude: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = (1.0, 1.0, 1.0)


class OrientationPrimitive(BaseModel):
    """Weights of the orientation DMP; rotations as matrices (exact in JSON)."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    weights: list[tuple[FiniteFloat, FiniteFloat, FiniteFloat]]
    start_rotation: Matrix3
    goal_rotation: Matrix3


class Demonstration(BaseModel):
    """Where the skill came from."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    teacher: str
    """Robot that demonstrated it."""
    frame: Literal["world"] = "world"
    """Frame of the positions and rotations."""
    duration: PositiveFloat
    """Seconds the demonstration took (tau = 1 reproduces it)."""
    samples: int = Field(ge=3)
    source: str = ""
    """The joint file taught from, if any."""


class SkillFile(BaseModel):
    """The versioned file format of the motion library."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    format: Literal["robobasis-skill"] = "robobasis-skill"
    version: Literal[1] = 1
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    parameters: DMPParametersModel
    position: PositionPrimitive
    orientation: OrientationPrimitive | None = None
    demonstration: Demonstration

    @model_validator(mode="after")
    def _kernel_counts(self) -> SkillFile:
        n = self.parameters.n_kernels
        if len(self.position.weights) != n or (
            self.orientation is not None and len(self.orientation.weights) != n
        ):
            raise ValueError(f"weights must have n_kernels = {n} rows")
        return self
