"""RobotState: joints with their kinematics always up to date (computed when it is made)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel


class RobotState:
    """An immutable snapshot: joints, and the tool pose they give in the base and world frames."""

    __slots__ = ("joints", "tool_in_base", "tool_in_world")

    def __init__(self, model: RobotModel, world_T_base: pin.SE3, joints: ArrayLike) -> None:
        q = model.joint_vector(joints)
        q.setflags(write=False)
        self.joints: FloatArray = q
        self.tool_in_base: pin.SE3 = model.fk(q)
        self.tool_in_world: pin.SE3 = world_T_base * self.tool_in_base

    def __repr__(self) -> str:
        p = self.tool_in_world.translation
        joints = np.round(self.joints, 4).tolist()
        return f"RobotState(joints={joints}, tool at {np.round(p, 4).tolist()})"
