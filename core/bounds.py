"""Bounds on what one request may ask for: the bytes of an input file, the points of a sweep
or a point cloud, the workers of a pool.

Without them a typo (`--workers 1000`, a 2 GB file named by mistake) hangs a command or
exhausts memory instead of failing. A request beyond a bound is refused with a message that
names the value, the bound and the environment variable that moves it; nothing is clipped.
The bounds that belong to a robot or a file format live there instead: a trajectory's
duration (robots.NAME.max_trajectory_duration in plugins.toml), DMP kernel counts, speed
scales and skill durations (their schemas).
"""

from __future__ import annotations

import os
from typing import NamedTuple

from robobasis.core.errors import ConfigError, InvalidValue


class BoundExceeded(InvalidValue):
    """A request asks for more than its bound; the message names both and how to change it."""


class Bound(NamedTuple):
    """A bound with a default, changed by an environment variable."""

    variable: str
    """The environment variable that sets it (e.g. ROBOBASIS_MAX_WORKERS=128)."""
    default: int
    unit: str
    """What the value counts ("bytes", "points", "workers")."""

    def limit(self) -> int:
        """The bound in force: the environment variable's value, else the default."""
        text = os.environ.get(self.variable)
        if text is None:
            return self.default
        try:
            value = int(text)
        except ValueError:
            value = 0
        if value < 1:
            raise ConfigError(f"{self.variable}={text!r}: expected a positive whole number")
        return value

    def check(self, value: int, subject: str) -> None:
        """Raise BoundExceeded if value is above the bound; subject says what has the value."""
        bound = self.limit()
        if value > bound:
            raise BoundExceeded(
                f"{subject}: {value} {self.unit}, above the bound of {bound} {self.unit}; "
                f"set {self.variable} to allow more"
            )


MAX_FILE_BYTES = Bound("ROBOBASIS_MAX_FILE_BYTES", 64 * 2**20, "bytes")
"""An input file (task, sweep spec, skill, demonstration, RGB-D frame, point cloud)."""
MAX_SWEEP_POINTS = Bound("ROBOBASIS_MAX_SWEEP_POINTS", 100_000, "points")
"""The grid of one sweep spec."""
MAX_CLOUD_POINTS = Bound("ROBOBASIS_MAX_CLOUD_POINTS", 5_000_000, "points")
"""A point cloud given to a behavior."""
MAX_WORKERS = Bound("ROBOBASIS_MAX_WORKERS", 64, "workers")
"""The processes (or Ray actors) of one sweep."""
