"""A Denavit-Hartenberg table: the second way (after a URDF) to define a robot."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ._types import FiniteFloat, PositiveFloat
from .pose import Pose


class DHJoint(BaseModel):
    """One revolute joint and the link after it. SI units: metres, radians."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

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
        return self


class DHTable(BaseModel):
    """A serial chain of revolute joints in standard (distal) or modified (Craig) DH."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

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
