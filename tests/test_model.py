"""RobotModel: FK, Jacobian, limits and the checks made when a model is built."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.errors import InvalidValue, UnknownNameError
from robobasis.core.framework.adapter import RobotAdapter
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


def test_many_random_configurations_are_the_draws_of_one_at_a_time(model: RobotModel) -> None:
    """random_configurations(rng, n) gives, row by row, the configurations n calls of
    random_configuration give from the same generator state, all inside the limits."""
    many = model.random_configurations(np.random.default_rng(5), 50)
    rng = np.random.default_rng(5)
    one_at_a_time = np.array([model.random_configuration(rng) for _ in range(50)])
    assert many.shape == (50, model.dof)
    np.testing.assert_array_equal(many, one_at_a_time)
    assert all(model.within_limits(q) for q in many)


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


def test_fk_of_many_configurations_matches_a_separate_model(
    model: RobotModel, rng: np.random.Generator
) -> None:
    """fk_many's poses are, row by row, those of a Pinocchio model built separately from the
    URDF text, within 1e-12: composed at once (BATCH_ROWS rows and more) and one by one
    (fewer), where they are fk's own."""
    from robobasis.benchmarks.ik import IndependentFK
    from robobasis.core.kinematics.model import BATCH_ROWS

    check = IndependentFK(model)
    for rows in (1, BATCH_ROWS - 1, BATCH_ROWS, 3 * BATCH_ROWS):
        joints = np.array([model.random_configuration(rng) for _ in range(rows)])
        poses = model.fk_many(joints)
        assert poses.shape == (rows, 4, 4)
        expected = np.array([check.pose(q).homogeneous for q in joints])
        assert np.abs(poses - expected).max() < 1e-12
    few = joints[: BATCH_ROWS - 1]
    np.testing.assert_array_equal(
        model.fk_many(few), np.array([model.fk(q).homogeneous for q in few])
    )


_SLIDE_AND_TILT = """<robot name="slide_tilt">
  <link name="base"/><link name="carriage"/><link name="arm"/><link name="tool"/>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/>
    <origin xyz="0.1 0 0.2" rpy="0.3 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="tilt" type="revolute"><parent link="carriage"/><child link="arm"/>
    <origin xyz="0 0.05 0.3" rpy="0 0.2 0.1"/><axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="lift" type="prismatic"><parent link="arm"/><child link="tool"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
</robot>"""


def test_fk_of_many_configurations_covers_slides_and_unaligned_axes(
    rng: np.random.Generator,
) -> None:
    """Prismatic joints and joints about unaligned axes compose as Pinocchio's one-by-one FK
    of a separately built model has them."""
    import pinocchio as pin

    model = RobotModel.from_urdf(_SLIDE_AND_TILT, "base", "tool")
    kinds = [model.pin_model.joints[j].shortname() for j in range(1, 4)]
    assert kinds == ["JointModelPrismaticUnaligned", "JointModelRevoluteUnaligned", "JointModelPZ"]
    separate = pin.buildModelFromXML(_SLIDE_AND_TILT)
    data = separate.createData()
    tool = separate.getFrameId("tool")
    joints = np.array([model.random_configuration(rng) for _ in range(100)])  # composed
    for q, pose in zip(joints, model.fk_many(joints), strict=True):
        pin.framesForwardKinematics(separate, data, q)
        assert np.abs(pose - data.oMf[tool].homogeneous).max() < 1e-12


def test_fk_of_many_configurations_rejects_bad_input(ur5_model: RobotModel) -> None:
    """A stack of the wrong width, or a non-finite value, raises naming the shape or the row."""
    with pytest.raises(InvalidValue, match=r"N x 6 values, got shape \(3, 5\)"):
        ur5_model.fk_many(np.zeros((3, 5)))
    joints = np.zeros((4, 6))
    joints[2, 1] = np.nan
    with pytest.raises(InvalidValue, match=r"must be finite, got .*nan.* \(row 2\)"):
        ur5_model.fk_many(joints)


def test_fk_of_many_configurations_falls_back_for_other_joint_kinds(
    rng: np.random.Generator,
) -> None:
    """A chain with a joint fk_many does not compose (a helical joint) gets one fk per row."""
    import pinocchio as pin

    chain = pin.Model()
    helical = chain.addJoint(0, pin.JointModelHZ(0.05), pin.SE3.Identity(), "screw")
    chain.lowerPositionLimit[:] = -3.0
    chain.upperPositionLimit[:] = 3.0
    chain.velocityLimit[:] = 1.0
    chain.addFrame(pin.Frame("base", 0, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    offset = pin.SE3(np.eye(3), np.array([0.2, 0.0, 0.1]))
    chain.addFrame(pin.Frame("tool", helical, 0, offset, pin.FrameType.OP_FRAME))
    model = RobotModel("screw", chain, "base", "tool", "<robot/>")
    joints = rng.uniform(-3, 3, (5, 1))
    expected = np.array([model.fk(q).homogeneous for q in joints])
    assert np.allclose(model.fk_many(joints), expected, atol=1e-15)


def test_use_adds_no_attribute_to_a_model(adapter: RobotAdapter, rng: np.random.Generator) -> None:
    """Every attribute of a model is made in its constructor: fk, fk_many, the Jacobian and
    IK with restarts add none (a cached_property would, and its write to __dict__ gives the
    instance a dict of its own, which slows every attribute read of fk by a fifth)."""
    model = adapter.build_model()  # a model of its own, which no other test has used
    made = set(vars(model))
    configurations = np.array([model.random_configuration(rng) for _ in range(5)])
    model.fk(configurations[0])
    model.fk_many(configurations)
    model.jacobian(configurations[1])
    ik = adapter.make_ik_solver(model, None)
    for q in configurations[2:]:
        ik.solve_pose(model.fk(q), model.random_configuration(rng))
    assert set(vars(model)) == made
