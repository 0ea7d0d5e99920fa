"""Shared field types: finite floats and fixed-length vectors."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import AfterValidator, BeforeValidator, Field


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number, got {value}")
    return value


def _not_bool(value: object) -> object:
    # pydantic's lax mode reads true as 1.0: a typo (`z: yes` in YAML) would move the robot
    if isinstance(value, bool):
        raise ValueError(f"must be a number, got {str(value).lower()}")
    return value


# Range checks go before the validators: after one, pydantic writes its own 'ge' / 'gt' into
# the JSON Schema instead of the standard minimum / exclusiveMinimum.
FiniteFloat = Annotated[float, BeforeValidator(_not_bool), AfterValidator(_finite)]
PositiveFloat = Annotated[
    float, Field(gt=0, allow_inf_nan=False), BeforeValidator(_not_bool), AfterValidator(_finite)
]
NonNegativeFloat = Annotated[
    float, Field(ge=0, allow_inf_nan=False), BeforeValidator(_not_bool), AfterValidator(_finite)
]
Vector3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]
Coordinate = Annotated[
    float,
    Field(ge=-1e4, le=1e4, allow_inf_nan=False),
    BeforeValidator(_not_bool),
    AfterValidator(_finite),
]
"""A position coordinate in metres: finite and within 10 km (beyond, arithmetic overflows)."""
Position3 = tuple[Coordinate, Coordinate, Coordinate]


def _unit_quaternion(value: tuple[float, float, float, float]) -> tuple[float, ...]:
    norm = math.sqrt(sum(c * c for c in value))
    if abs(norm - 1.0) > 1e-6:
        raise ValueError(
            f"quaternion_xyzw must be a unit quaternion (norm 1 ± 1e-6), got norm {norm:.9g}"
        )
    return tuple(c / norm for c in value)


UnitQuaternionXYZW = Annotated[
    tuple[FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat], AfterValidator(_unit_quaternion)
]


def _unit_vector(value: tuple[float, float, float]) -> tuple[float, ...]:
    norm = math.sqrt(sum(c * c for c in value))
    if norm < 1e-9:
        raise ValueError("must be a non-zero direction vector")
    if abs(norm - 1.0) > 1e-6:
        raise ValueError(f"must be a unit vector (norm 1 ± 1e-6), got norm {norm:.9g}")
    return tuple(c / norm for c in value)


UnitVector3 = Annotated[Vector3, AfterValidator(_unit_vector)]
