"""The right arm of Rethink Robotics' Baxter, from example-robot-data, as a 7-DoF arm."""

from __future__ import annotations

from robobasis.core.framework.adapter import RobotAdapter, UrdfAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.kinematics.robot_data import example_robot_urdf

__all__ = ["BAXTER_RIGHT_ARM", "make_adapter", "robobasis_adapters"]

BAXTER_RIGHT_ARM = (
    "right_s0",
    "right_s1",
    "right_e0",
    "right_e1",
    "right_w0",
    "right_w1",
    "right_w2",
)
# Rethink's "neutral" right arm posture.
BAXTER_HOME = (0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0)


def make_adapter() -> UrdfAdapter:
    """Baxter's right arm, base to right_gripper; every other joint is locked at 0."""
    return UrdfAdapter(
        "baxter",
        lambda: example_robot_urdf("baxter_description/urdf/baxter.urdf"),
        "base",
        "right_gripper",
        joints=BAXTER_RIGHT_ARM,
        home=BAXTER_HOME,
        description="Rethink Robotics Baxter, right arm (example-robot-data baxter.urdf)",
    )


@hookimpl
def robobasis_adapters() -> list[RobotAdapter]:
    """Baxter's right arm."""
    return [make_adapter()]
