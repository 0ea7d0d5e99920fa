"""The Baxter adapter: the right arm of example-robot-data's baxter.urdf as 7 DoF."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.adapters.baxter import BAXTER_RIGHT_ARM
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.robot_data import example_robot_urdf


def test_seven_right_arm_joints_with_urdf_limits(baxter_model: RobotModel) -> None:
    """The model keeps the 7 right-arm joints in order, with the URDF's limits."""
    assert baxter_model.joint_names == list(BAXTER_RIGHT_ARM)
    full = pin.buildModelFromUrdf(str(example_robot_urdf("baxter_description/urdf/baxter.urdf")))
    for i, name in enumerate(BAXTER_RIGHT_ARM):
        idx = full.joints[full.getJointId(name)].idx_q
        assert baxter_model.limits.lower[i] == full.lowerPositionLimit[idx]
        assert baxter_model.limits.upper[i] == full.upperPositionLimit[idx]
        assert baxter_model.limits.velocity[i] == full.velocityLimit[idx]


def test_other_joints_are_locked_at_zero(
    baxter_model: RobotModel, rng: np.random.Generator
) -> None:
    """FK of the reduced model equals the full model's with every other joint at 0."""
    full = pin.buildModelFromUrdf(str(example_robot_urdf("baxter_description/urdf/baxter.urdf")))
    data = full.createData()
    assert set(baxter_model.locked_joints) == {
        n for n in full.names[1:] if n not in BAXTER_RIGHT_ARM
    }
    assert all(v == 0.0 for v in baxter_model.locked_joints.values())
    for _ in range(5):
        q = baxter_model.random_configuration(rng)
        q_full = pin.neutral(full)
        for i, name in enumerate(BAXTER_RIGHT_ARM):
            q_full[full.joints[full.getJointId(name)].idx_q] = q[i]
        pin.framesForwardKinematics(full, data, q_full)
        expected = data.oMf[full.getFrameId("base")].actInv(
            data.oMf[full.getFrameId("right_gripper")]
        )
        assert np.allclose(baxter_model.fk(q).homogeneous, expected.homogeneous, atol=1e-12)
