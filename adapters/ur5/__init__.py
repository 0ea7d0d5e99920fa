"""The Universal Robots UR5 from example-robot-data, with a closed-form IK."""

from __future__ import annotations

import math

from robobasis.core.framework.adapter import RobotAdapter, UrdfAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.kinematics.ik import IKOptions, IKSolver
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.robot_data import example_robot_urdf

from .analytic_ik import URAnalyticIK

__all__ = ["UR5Adapter", "robobasis_adapters"]

# A common "ready" posture: elbow up, tool pointing down, well inside every limit.
UR5_HOME = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)
# Idle: home turned half a turn about the base, the arm behind the robot (away from the
# workspace it shares with the HP3JC and Baxter).
UR5_PARK = (math.pi, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)


class UR5Adapter(UrdfAdapter):
    """example-robot-data's ur5_robot.urdf, base_link to tool0, URDF limits."""

    def __init__(self) -> None:
        super().__init__(
            "ur5",
            lambda: example_robot_urdf("ur_description/urdf/ur5_robot.urdf"),
            "base_link",
            "tool0",
            home=UR5_HOME,
            named={"park": UR5_PARK},
            description="Universal Robots UR5 (example-robot-data ur5_robot.urdf)",
        )

    def make_ik_solver(self, model: RobotModel, options: IKOptions | None = None) -> IKSolver:
        # The closed form is derived for tool0; another tool frame uses the numeric solver.
        if model.tool_frame == "tool0" and model.base_frame == "base_link":
            return URAnalyticIK(model, options)
        return super().make_ik_solver(model, options)


@hookimpl
def robobasis_adapters() -> list[RobotAdapter]:
    """The UR5."""
    return [UR5Adapter()]
