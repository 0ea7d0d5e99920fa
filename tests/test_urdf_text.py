"""URDF text edits: joints fixed at their values, checked against Pinocchio moving them."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.urdf_text import with_joints_fixed

SLIDER = """<robot name="slider">
  <link name="base"/>
  <link name="carriage"/>
  <link name="arm"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.5 1.1"/>
    <axis xyz="1 2 -2"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="carriage"/><child link="arm"/>
    <origin xyz="0 0.4 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
</robot>"""


def _link_placements(xml: str, values: dict[str, float]) -> dict[str, pin.SE3]:
    """Every link's placement from Pinocchio's model of the text, its joints at values."""
    model = pin.buildModelFromXML(xml)
    data = model.createData()
    q = pin.neutral(model)
    for name, value in values.items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, q)
    return {
        frame.name: data.oMf[i]
        for i, frame in enumerate(model.frames)
        if frame.type == pin.FrameType.BODY
    }


def _assert_same_placements(a: dict[str, pin.SE3], b: dict[str, pin.SE3]) -> None:
    assert a.keys() == b.keys()
    for name in a:
        assert np.abs(a[name].homogeneous - b[name].homogeneous).max() < 1e-12, name


def test_fixed_revolute_joints_leave_every_link_where_the_joints_put_it(
    registry: RobotRegistry,
) -> None:
    """The UR5 with its elbow and second wrist joint fixed at 0.7 and -1.1 rad: every link
    sits where Pinocchio's model of the original URDF puts it with those joints at those
    values, the other joints anywhere."""
    xml = registry.robot("ur5").model.urdf_xml
    fixed = {"elbow_joint": 0.7, "wrist_2_joint": -1.1}
    rest = {"shoulder_pan_joint": 0.4, "shoulder_lift_joint": -1.2, "wrist_3_joint": 2.0}
    edited = with_joints_fixed(xml, fixed)
    _assert_same_placements(_link_placements(edited, rest), _link_placements(xml, fixed | rest))
    model = pin.buildModelFromXML(edited)
    assert model.nq == 4 and not model.existJointName("elbow_joint")


def test_a_fixed_prismatic_joint_moves_its_child_along_its_axis() -> None:
    """A prismatic joint on a turned origin, along an axis not of unit length, fixed at
    0.35 m: its child and the links after it sit where the sliding joint put them."""
    edited = with_joints_fixed(SLIDER, {"slide": 0.35})
    _assert_same_placements(
        _link_placements(edited, {"turn": 0.8}),
        _link_placements(SLIDER, {"slide": 0.35, "turn": 0.8}),
    )


def test_no_values_leave_the_text_as_it_was() -> None:
    """Nothing to fix: the same text back."""
    assert with_joints_fixed(SLIDER, {}) is SLIDER


def test_an_unknown_joint_is_named_with_the_joints() -> None:
    """A misspelt joint is an error that lists the URDF's joints."""
    with pytest.raises(ModelError, match="unknown joint 'slyde' to fix; available: slide, turn"):
        with_joints_fixed(SLIDER, {"slyde": 0.1})


def test_a_joint_no_single_value_places_is_refused() -> None:
    """A fixed (or floating, planar) joint has no one value to fix it at: an error naming its
    type and the types that can be fixed."""
    text = SLIDER.replace('type="revolute"', 'type="floating"')
    with pytest.raises(
        ModelError, match="joint 'turn' is floating: only revolute, continuous, prismatic"
    ):
        with_joints_fixed(text, {"turn": 0.1})


def test_a_joint_without_an_axis_is_refused() -> None:
    """An axis of zero length moves nothing: an error naming the joint and the axis."""
    text = SLIDER.replace('<axis xyz="1 2 -2"/>', '<axis xyz="0 0 0"/>')
    with pytest.raises(ModelError, match=r"joint 'slide' has no axis to move along: xyz \[0"):
        with_joints_fixed(text, {"slide": 0.1})
