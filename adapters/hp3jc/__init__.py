"""The Yaskawa Motoman HP3JC, the thesis's teacher robot, from its (corrected) DH table."""

from __future__ import annotations

from robobasis.core.adapter import DHAdapter, RobotAdapter
from robobasis.core.hookspecs import hookimpl

from .dh_table import hp3jc_dh_table

__all__ = ["make_adapter", "robobasis_adapters"]


def make_adapter() -> DHAdapter:
    """The HP3JC adapter: corrected Table 2.1, assumed limits, home at all zeros."""
    return DHAdapter(
        "hp3jc",
        hp3jc_dh_table(),
        home=[0.0] * 6,
        description="Yaskawa Motoman HP3JC (thesis Table 2.1, corrected; limits assumed)",
    )


@hookimpl
def robobasis_adapters() -> list[RobotAdapter]:
    """The HP3JC."""
    return [make_adapter()]
