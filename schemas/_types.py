"""Shared field types: finite floats and fixed-length vectors."""

from __future__ import annotations

import math
import sys
from typing import Annotated, Any

from pydantic import AfterValidator, BeforeValidator, Field


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number, got {value}")
    return value


NOT_FINITE: dict[str, Any] = {
    "anyOf": [
        {"type": "number", "minimum": sys.float_info.max},
        {"type": "number", "maximum": -sys.float_info.max},
    ]
}
"""NaN and the infinities, in standard keywords: NaN passes every bound (each comparison
is false), so it matches minimum MAX; an editor flags a YAML .nan or .inf under `not`."""


def _finite_schema(
    *, ge: float | None = None, gt: float | None = None, le: float | None = None
) -> Any:
    """A finite float's Field: its bounds, and the JSON Schema rule that excludes NaN and the
    infinities (placed before the validators, or pydantic writes non-standard 'ge' / 'gt')."""
    return Field(ge=ge, gt=gt, le=le, allow_inf_nan=False, json_schema_extra={"not": NOT_FINITE})


def _not_bool(value: object) -> object:
    # pydantic's lax mode reads true as 1.0: a typo (`z: yes` in YAML) would move the robot
    if isinstance(value, bool):
        raise ValueError(f"must be a number, got {str(value).lower()}")
    return value


FiniteFloat = Annotated[
    float, _finite_schema(), BeforeValidator(_not_bool), AfterValidator(_finite)
]
PositiveFloat = Annotated[
    float, _finite_schema(gt=0), BeforeValidator(_not_bool), AfterValidator(_finite)
]
NonNegativeFloat = Annotated[
    float, _finite_schema(ge=0), BeforeValidator(_not_bool), AfterValidator(_finite)
]
Vector3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]
Coordinate = Annotated[
    float, _finite_schema(ge=-1e4, le=1e4), BeforeValidator(_not_bool), AfterValidator(_finite)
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
