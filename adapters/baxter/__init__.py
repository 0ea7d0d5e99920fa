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
# The *_visual links of example-robot-data's baxter.urdf are covers over the elbow and the
# forearm joint, each a cylinder that overlaps the links on both sides of the joint it
# covers in most postures. collision_head_link_1 and _2 are MoveIt's padding spheres around
# the head, which the elbow's sweep crosses when the arm rises from its neutral posture; the
# head's own shapes (head, screen) are still checked against the whole arm.
_ARM = (
    "right_upper_shoulder",
    "right_lower_shoulder",
    "right_upper_elbow",
    "right_lower_elbow",
    "right_upper_forearm",
    "right_lower_forearm",
    "right_wrist",
    "right_hand_link",
    "right_gripper_base_link",
    "right_upper_elbow_visual",
    "right_upper_forearm_visual",
)
COSMETIC_PAIRS = (
    ("right_upper_elbow_visual", "right_upper_elbow"),
    ("right_upper_elbow_visual", "right_lower_elbow"),
    ("right_upper_elbow_visual", "right_upper_forearm"),
    ("right_upper_forearm_visual", "right_upper_forearm"),
    ("right_upper_forearm_visual", "right_lower_forearm"),
    ("right_upper_forearm_visual", "right_wrist"),
    *(
        (sphere, link)
        for sphere in ("collision_head_link_1", "collision_head_link_2")
        for link in _ARM
    ),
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
        allowed_collisions=COSMETIC_PAIRS,
        description="Rethink Robotics Baxter, right arm (example-robot-data baxter.urdf)",
    )


@hookimpl
def robobasis_adapters() -> list[RobotAdapter]:
    """Baxter's right arm."""
    return [make_adapter()]
