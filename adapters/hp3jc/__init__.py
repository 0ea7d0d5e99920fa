"""The Yaskawa Motoman HP3JC, the thesis's teacher robot, from its (corrected) DH table."""

from __future__ import annotations

import math

from robobasis.core.framework.adapter import DHAdapter, RobotAdapter
from robobasis.core.framework.hookspecs import hookimpl

from .dh_table import hp3jc_dh_table

__all__ = ["HP3JC_HOME", "HP3JC_PARK", "make_adapter", "robobasis_adapters"]

# Tool pointing down in front of the robot. Not all zeros: there joints 4 and 6 line up (a
# wrist singularity) and no straight tool line can start.
HP3JC_HOME = (0.0, 0.0, 0.0, 0.0, -math.pi / 2, 0.0)
# Idle: home turned a quarter turn to the robot's right, clear of the table in front that it
# shares with the UR5 and Baxter (Baxter's home reaches behind it, the UR5 faces it).
HP3JC_PARK = (-math.pi / 2, 0.0, 0.0, 0.0, -math.pi / 2, 0.0)


def make_adapter() -> DHAdapter:
    """The HP3JC adapter: corrected Table 2.1, assumed limits, home with the tool down."""
    return DHAdapter(
        "hp3jc",
        hp3jc_dh_table(),
        home=HP3JC_HOME,
        named={"park": HP3JC_PARK},
        description="Yaskawa Motoman HP3JC (thesis Table 2.1, corrected; limits assumed)",
    )


@hookimpl
def robobasis_adapters() -> list[RobotAdapter]:
    """The HP3JC."""
    return [make_adapter()]
