"""A skill file: a DMP learned from one demonstration, in the motion library (JSON)."""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import AfterValidator, BeforeValidator, Field, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, PositiveFloat, _finite, _finite_schema, _not_bool

NAME_PATTERN = r"^[A-Za-z0-9_-][A-Za-z0-9_.-]*$"
"""A skill's name, which names its file NAME.skill.json: ASCII letters, digits, '_', '-' and
'.', not first (no hidden files, no '.' or '..'). Non-ASCII letters are refused: the name is
a file name on every file system the library may sit on."""
MAX_NAME_LENGTH = 100
MAX_KERNELS = 1000
"""More kernels than samples of any demonstration; 10^5 would need tens of GiB to fit."""
MAX_WEIGHT = 1e6
"""Largest forcing-term weight. Hoffmann weights are metres and radians, so a real one is a few
units; the thesis's form divides by the displacement, so a millionfold margin stays."""
MAX_DEMONSTRATION = 3600.0
"""Longest demonstration (s): an hour, far beyond any taught motion."""
ROTATION_TOLERANCE = 1e-6
"""How far R^T R may be from the identity, and det R from 1, for a rotation matrix."""


def _is_rotation(rows: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
    R = np.array(rows, dtype=float)
    gap = float(np.abs(R.T @ R - np.eye(3)).max())
    det = float(np.linalg.det(R))
    if gap > ROTATION_TOLERANCE or abs(det - 1.0) > ROTATION_TOLERANCE:
        raise ValueError(
            f"not a rotation matrix: R^T R is {gap:.3g} from the identity and det R = "
            f"{det:.6g} (a rotation has 0 and 1, within {ROTATION_TOLERANCE:g})"
        )
    return rows


Matrix3 = Annotated[
    tuple[
        tuple[FiniteFloat, FiniteFloat, FiniteFloat],
        tuple[FiniteFloat, FiniteFloat, FiniteFloat],
        tuple[FiniteFloat, FiniteFloat, FiniteFloat],
    ],
    AfterValidator(_is_rotation),
]
"""A rotation matrix, row by row (orthonormal, det 1)."""
Weight = Annotated[
    float,
    _finite_schema(ge=-MAX_WEIGHT, le=MAX_WEIGHT),
    BeforeValidator(_not_bool),
    AfterValidator(_finite),
]


Formulation = Literal["hoffmann", "ijspeert"]
"""hoffmann: Hoffmann/Pastor (2009), the default; ijspeert: the thesis's form."""


class DMPParameters(StrictModel):
    """The DMP's open parameters, shared by every dimension (see robobasis.core.learning.dmp);
    the same model is the skill file's `parameters`."""

    formulation: Formulation = "hoffmann"
    n_kernels: int = Field(50, ge=2, le=MAX_KERNELS)
    """Gaussian kernels of the forcing term."""
    stiffness: PositiveFloat = 150.0
    """K; the damping is 2 sqrt(K) (critical)."""
    alpha: PositiveFloat = 4.6
    """Canonical decay: s = exp(-alpha) = 0.01 at the end of the demonstration."""
    width: PositiveFloat = 1.0
    """Kernel width factor: h_i = width / (c_{i+1} - c_i)^2."""
    regularization: float = Field(1e-9, ge=0)
    """Ridge term of the least-squares fit, relative to the trace of Phi^T Phi."""


class PositionPrimitive(StrictModel):
    """Weights of the 3-D position DMP and the demonstration's start and goal (world, m)."""

    weights: list[tuple[Weight, Weight, Weight]]
    start: tuple[FiniteFloat, FiniteFloat, FiniteFloat]
    goal: tuple[FiniteFloat, FiniteFloat, FiniteFloat]
    amplitude: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = (1.0, 1.0, 1.0)


class OrientationPrimitive(StrictModel):
    """Weights of the orientation DMP; rotations as matrices (exact in JSON)."""

    weights: list[tuple[Weight, Weight, Weight]]
    start_rotation: Matrix3
    goal_rotation: Matrix3


class Demonstration(StrictModel):
    """Where the skill came from."""

    teacher: str
    """Robot that demonstrated it."""
    frame: Literal["world"] = "world"
    """Frame of the positions and rotations."""
    duration: float = Field(gt=0, le=MAX_DEMONSTRATION)
    """Seconds the demonstration took (tau = 1 reproduces it)."""
    samples: int = Field(ge=3)
    source: str = ""
    """The joint file taught from, if any."""


class SkillFile(StrictModel):
    """The versioned file format of the motion library."""

    format: Literal["robobasis-skill"] = "robobasis-skill"
    version: Literal[1] = 1
    name: str = Field(min_length=1, max_length=MAX_NAME_LENGTH, pattern=NAME_PATTERN)
    parameters: DMPParameters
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
