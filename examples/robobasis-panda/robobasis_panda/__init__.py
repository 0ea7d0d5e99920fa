"""A robobasis adapter for the Franka Emika Panda: its URDF, base to hand, fingers locked."""

from __future__ import annotations

from robobasis.core.kinematics.robot_data import example_robot_urdf

from robobasis import UrdfAdapter, hookimpl

PANDA_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
# Franka's "ready" posture, inside every limit and away from singularities.
PANDA_HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)


def make_adapter() -> UrdfAdapter:
    """The Panda from example-robot-data: panda_link0 to panda_hand, the fingers locked."""
    return UrdfAdapter(
        "panda",
        lambda: example_robot_urdf("panda_description/urdf/panda.urdf"),
        "panda_link0",
        "panda_hand",
        joints=PANDA_JOINTS,
        home=PANDA_HOME,
        description="Franka Emika Panda (example-robot-data panda.urdf), an example plugin",
    )


@hookimpl
def robobasis_adapters() -> list[UrdfAdapter]:
    """The Panda."""
    return [make_adapter()]
