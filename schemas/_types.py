"""Shared field types: finite floats and fixed-length vectors."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import AfterValidator, Field


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number, got {value}")
    return value


FiniteFloat = Annotated[float, AfterValidator(_finite)]
PositiveFloat = Annotated[float, AfterValidator(_finite), Field(gt=0)]
Vector3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]
Coordinate = Annotated[float, AfterValidator(_finite), Field(ge=-1e4, le=1e4)]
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
