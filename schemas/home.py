"""home: go to the adapter's home configuration, or to a named one."""

from __future__ import annotations

from pydantic import Field

from .motion import MotionInput
from .outcome import MotionOutcome


class HomeInput(MotionInput):
    """Which configuration is home."""

    configuration: str = Field("home", min_length=1)
    """'home', or another name the robot's adapter defines (see `robobasis robots`)."""


class HomeOutcome(MotionOutcome):
    """Outcome of home."""

    configuration: str | None = None
