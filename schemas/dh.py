"""A Denavit-Hartenberg table: the second way (after a URDF) to define a robot."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ._model import StrictModel
from ._types import FiniteFloat, PositiveFloat
from .pose import Pose


def looks_like_degrees(lower: float, upper: float) -> bool:
    """Revolute limits that read as degrees: beyond two turns, or both whole numbers with the
    larger between 10 and 360 (a range of +-10 to +-360 rad is no arm's)."""
    largest = max(abs(lower), abs(upper))
    if largest > 4 * math.pi:
        return True
    return float(lower).is_integer() and float(upper).is_integer() and 10 <= largest <= 360


class DHJoint(StrictModel):
    """One revolute joint and the link after it. SI units: metres, radians."""

    name: str = Field(min_length=1)
    theta_offset: FiniteFloat = 0.0
    """Added to the joint value: theta = q + theta_offset (rad)."""
    d: FiniteFloat
    """Offset along the previous z axis (m)."""
    a: FiniteFloat
    """Link length along the new x axis (m)."""
    alpha: FiniteFloat
    """Link twist about the new x axis (rad)."""
    lower: FiniteFloat
    """Lowest joint value (rad)."""
    upper: FiniteFloat
    """Highest joint value (rad)."""
    velocity: PositiveFloat
    """Largest joint speed (rad/s)."""
    effort: PositiveFloat
    """Largest joint torque (N m)."""
    mass: PositiveFloat = 1.0
    """Mass of the link after the joint (kg); used by the physics simulation only."""

    @model_validator(mode="after")
    def _ordered_limits(self) -> DHJoint:
        if not self.lower < self.upper:
            raise ValueError(
                f"joint '{self.name}': lower limit {self.lower} must be below upper {self.upper}"
            )
        for field in ("alpha", "theta_offset"):
            value = getattr(self, field)
            if abs(value) > 2 * math.pi + 1e-9:
                raise ValueError(
                    f"joint '{self.name}': {field} {value:g} is more than a turn; it looks like "
                    f"degrees: give radians ({math.radians(value):.6g})"
                )
        if looks_like_degrees(self.lower, self.upper):
            raise ValueError(
                f"joint '{self.name}': limits [{self.lower:g}, {self.upper:g}] look like "
                f"degrees: give radians ([{math.radians(self.lower):.4f}, "
                f"{math.radians(self.upper):.4f}])"
            )
        return self


class DHTable(StrictModel):
    """A serial chain of revolute joints in standard (distal) or modified (Craig) DH."""

    convention: Literal["standard", "modified"] = "standard"
    """standard: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha);
    modified: T_i = Rx(alpha) Tx(a) Rz(theta) Tz(d), with (alpha, a) of the previous link."""
    base_frame: str = "base_link"
    tool_frame: str = "tool0"
    joints: list[DHJoint] = Field(min_length=1)
    tool_offset: Pose = Pose()
    """Fixed pose of the tool frame in the last DH frame (e.g. to make the tool's z axis point
    out of the flange when the table's last z axis points back into the arm)."""
    link_radius: PositiveFloat = 0.04
    """Radius of the cylinders drawn for each link (m), for display and collision."""

    @model_validator(mode="after")
    def _unique_names(self) -> DHTable:
        names = [j.name for j in self.joints]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"joint names must be unique; repeated: {', '.join(dup)}")
        return self
