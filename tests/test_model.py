"""RobotModel: FK, Jacobian, limits and the checks made when a model is built."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.errors import InvalidValue, UnknownNameError
from robobasis.core.kinematics.errors import FrameNotFound, JointCountError, ModelError
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.robot_data import example_robot_urdf


def test_jacobian_matches_finite_differences_of_fk(
    model: RobotModel, rng: np.random.Generator
) -> None:
    """Each Jacobian column equals the FK derivative (linear and angular) within 1e-6."""
    for _ in range(5):
        q = model.random_configuration(rng)
        J, numeric = model.jacobian(q), model.numeric_jacobian(q)
        for i in range(model.dof):
            assert np.allclose(J[:3, i], numeric[:3, i], atol=1e-6), (model.name, i)
            assert np.allclose(J[3:, i], numeric[3:, i], atol=1e-6), (model.name, i)
        assert np.isclose(np.linalg.det(model.fk(q).rotation), 1.0)


def test_numeric_jacobian_is_central_differences(ur5_model: RobotModel) -> None:
    """numeric_jacobian's first column is the difference quotient of FK about joint 1."""
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.4, 0.1])
    dq = np.r_[1e-6, np.zeros(5)]
    expected = (ur5_model.fk(q + dq).translation - ur5_model.fk(q - dq).translation) / 2e-6
    assert np.allclose(ur5_model.numeric_jacobian(q)[:3, 0], expected, atol=1e-12)


def test_limits_are_finite_ordered_and_positive(model: RobotModel) -> None:
    """Position limits are finite with lower < upper; velocity limits are > 0."""
    lim = model.limits
    assert np.all(np.isfinite(lim.lower)) and np.all(np.isfinite(lim.upper))
    assert np.all(lim.lower < lim.upper)
    assert np.all(lim.velocity > 0)
    assert len(set(model.joint_names)) == model.dof


def test_unknown_frame_lists_the_available_links(ur5_model: RobotModel) -> None:
    """An unknown tool frame raises FrameNotFound naming the valid link names."""
    with pytest.raises(FrameNotFound) as info:
        ur5_model.with_tool_frame("tool")
    message = str(info.value)
    assert message.startswith("unknown frame 'tool'; available:")
    assert "tool0" in message and "ee_link" in message


def test_wrong_joint_count_names_the_joints(ur5_model: RobotModel) -> None:
    """A joint vector of the wrong length names the robot's joints and the count given."""
    with pytest.raises(
        JointCountError, match=r"ur5 has 6 joints \(shoulder_pan_joint.*got 2 values"
    ):
        ur5_model.fk([0.0, 1.0])


@pytest.mark.parametrize("length", [0, 5, 7, 12])
def test_a_joint_array_of_the_wrong_length_is_refused_by_name(
    ur5_model: RobotModel, length: int
) -> None:
    """A float array of the wrong length (the case Pinocchio sees first) raises
    JointCountError from fk and the Jacobian, not Pinocchio's own error."""
    for call in (ur5_model.fk, ur5_model.jacobian):
        with pytest.raises(JointCountError, match=rf"ur5 has 6 joints .*got {length} values"):
            call(np.zeros(length))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_every_joint_of_every_robot_refuses_a_value_that_is_not_finite(
    model: RobotModel, bad: float, dtype: type
) -> None:
    """fk and the Jacobian check finiteness through the pose: a NaN or an infinity at any
    joint of any robot, in an array of either float type, is refused by name."""
    q0 = np.clip(np.zeros(model.dof), model.limits.lower, model.limits.upper)
    for joint in range(model.dof):
        q: np.ndarray = q0.astype(dtype)
        q[joint] = bad
        for call in (model.fk, model.jacobian):
            with pytest.raises(InvalidValue, match="joint values must be finite"):
                call(q)


def test_non_finite_joints_are_rejected(ur5_model: RobotModel) -> None:
    """NaN or infinite joint values raise instead of producing a NaN pose."""
    with pytest.raises(ValueError, match="finite"):
        ur5_model.fk([0, 0, np.nan, 0, 0, 0])


def test_unknown_joint_to_keep_lists_the_joints() -> None:
    """Keeping a joint that the URDF lacks raises with the URDF's joint names."""
    with pytest.raises(UnknownNameError, match=r"unknown joint 'right_s9'; available:.*right_s0"):
        RobotModel.from_urdf(
            example_robot_urdf("baxter_description/urdf/baxter.urdf"),
            "base",
            "right_gripper",
            joints=["right_s9"],
        )


def test_joints_not_moving_the_tool_are_refused() -> None:
    """Keeping a joint outside the base-to-tool chain is an error naming that joint."""
    with pytest.raises(ModelError, match=r"\['left_s0'\] do not move tool frame 'right_gripper'"):
        RobotModel.from_urdf(
            example_robot_urdf("baxter_description/urdf/baxter.urdf"),
            "base",
            "right_gripper",
            joints=["left_s0", "right_s0"],
        )


def test_moving_base_frame_is_refused() -> None:
    """A base frame downstream of a kept joint is an error that says which joint moves it."""
    with pytest.raises(
        ModelError, match="base frame 'shoulder_link' moves with joint 'shoulder_pan_joint'"
    ):
        RobotModel.from_urdf(
            example_robot_urdf("ur_description/urdf/ur5_robot.urdf"), "shoulder_link", "tool0"
        )


def test_missing_urdf_file_is_named(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A URDF path that does not exist raises ModelError naming it."""
    with pytest.raises(ModelError, match="does not exist"):
        RobotModel.from_urdf(tmp_path / "nope.urdf", "base", "tool")


def test_continuous_joint_is_refused() -> None:
    """A continuous joint (no limits) is refused with the fix."""
    urdf = """<robot name="c"><link name="a"/><link name="b"/>
      <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
      <axis xyz="0 0 1"/></joint></robot>"""
    with pytest.raises(ModelError, match=r"'spin'.*not a bounded 1-DoF joint"):
        RobotModel.from_urdf(urdf, "a", "b")


def test_tool_frame_override_keeps_the_chain(ur5_model: RobotModel) -> None:
    """with_tool_frame gives the same joints and FK of the new frame."""
    ee = ur5_model.with_tool_frame("ee_link")
    q = np.array([0.1, -1.0, 1.2, -0.5, 0.3, 0.2])
    assert ee.joint_names == ur5_model.joint_names
    assert np.allclose(ee.fk(q).translation, ur5_model.frame_pose(q, "ee_link").translation)


def test_limit_violations_name_joint_value_and_bound(hp3jc_model: RobotModel) -> None:
    """limit_violations says which joint is out, its value and the bound it passes."""
    q = np.zeros(6)
    q[1] = 3.0
    assert hp3jc_model.limit_violations(q) == ["joint_l = 3 > 1.91986"]


def test_within_limits_is_numpys_comparison(model: RobotModel, rng: np.random.Generator) -> None:
    """One configuration (compared as Python floats) gets numpy's verdict: at and beyond
    each bound, with a tolerance, and with a NaN or an infinity at any joint."""
    lim = model.limits
    cases = [lim.lower.copy(), lim.upper.copy(), (lim.lower + lim.upper) / 2]
    for i in range(model.dof):
        for value in (lim.lower[i] - 1e-12, lim.upper[i] + 1e-12, np.nan, np.inf, -np.inf):
            q = (lim.lower + lim.upper) / 2
            q[i] = value
            cases.append(q)
    cases += list(rng.uniform(lim.lower - 0.05, lim.upper + 0.05, (200, model.dof)))
    for q in cases:
        for tolerance in (0.0, 0.01):
            oracle = bool(np.all(q >= lim.lower - tolerance) and np.all(q <= lim.upper + tolerance))
            assert model.within_limits(q, tolerance) is oracle
            assert model.within_limits(q.tolist(), tolerance) is oracle
        assert model.within_limits(q) is not bool(model.limit_violations(q))  # they agree


def test_joint_limits_are_read_only(ur5_model: RobotModel) -> None:
    """Writing into a model's limits raises instead of changing every robot of the adapter."""
    with pytest.raises(ValueError, match="read-only"):
        ur5_model.limits.upper[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        ur5_model.limits.velocity[:] = 1.0


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_fk_and_the_jacobian_refuse_a_value_that_is_not_finite(
    ur5_model: RobotModel, bad: float
) -> None:
    """A NaN or an infinity among the joints (float64 array or list) is refused by name,
    however it comes."""
    for q in (np.array([0.1, 0.2, bad, 0.0, 0.0, 0.0]), [0.1, 0.2, bad, 0.0, 0.0, 0.0]):
        with pytest.raises(InvalidValue, match="joint values must be finite"):
            ur5_model.fk(q)
        with pytest.raises(InvalidValue, match="joint values must be finite"):
            ur5_model.jacobian(q)


def test_a_pose_is_not_overwritten_by_the_next_call(ur5_model: RobotModel) -> None:
    """fk returns a pose of its own: the next call does not change the last one's."""
    first = ur5_model.fk(np.zeros(6))
    kept = first.translation.copy()
    ur5_model.fk(np.full(6, 0.5))
    assert np.array_equal(first.translation, kept)


def test_a_base_frame_that_is_not_the_root(rng: np.random.Generator) -> None:
    """With the UR5's `base` link (turned by pi from base_link) as the base frame, fk is
    Pinocchio's own base-to-tool placement and the Jacobian matches FK's differences."""
    import pinocchio as pin

    path = example_robot_urdf("ur_description/urdf/ur5_robot.urdf")
    model = RobotModel.from_urdf(path, "base", "tool0")
    assert not model.root_T_base.isIdentity()  # the path with the transform
    raw = pin.buildModelFromUrdf(str(path))
    data = raw.createData()
    base, tool = raw.getFrameId("base"), raw.getFrameId("tool0")
    for _ in range(3):
        q = model.random_configuration(rng)
        pin.framesForwardKinematics(raw, data, q)
        expected = data.oMf[base].inverse() * data.oMf[tool]
        assert np.allclose(model.fk(q).homogeneous, expected.homogeneous, atol=1e-12)
        assert np.allclose(model.jacobian(q), model.numeric_jacobian(q), atol=1e-6)
