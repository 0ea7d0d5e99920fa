"""Edits of URDF text that robobasis makes before Pinocchio or pybullet read it: a fixed tool
link at an offset from the chain's last link, negligible inertials for frame-only links, and
locked joints made fixed at their values."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.errors import ModelError

NEGLIGIBLE_MASS = 1e-6
"""kg: what a link without <inertial> weighs for pybullet, which otherwise gives it 1 kg and
1 kg m^2 (and prints a warning); Pinocchio already counts it as massless."""


def with_tool_link(xml: str, parent: str, name: str, offset: pin.SE3) -> str:
    """The URDF with a link `name` fixed to link `parent` at `offset` (parent frame)."""
    root = ET.fromstring(xml)
    links = [link.get("name") for link in root.iter("link")]
    if parent not in links:
        raise ModelError(
            f"tool_offset needs tool frame '{parent}' to be a link of the URDF; links: "
            f"{', '.join(str(link) for link in links)}"
        )
    if name in links or any(j.get("name") == f"{name}_joint" for j in root.iter("joint")):
        raise ModelError(f"the URDF already has a link '{name}'; name the offset tool frame anew")
    rpy = pin.rpy.matrixToRpy(offset.rotation)
    ET.SubElement(root, "link", {"name": name})
    joint = ET.SubElement(root, "joint", {"name": f"{name}_joint", "type": "fixed"})
    ET.SubElement(joint, "parent", {"link": parent})
    ET.SubElement(joint, "child", {"link": name})
    ET.SubElement(
        joint,
        "origin",
        {
            "xyz": " ".join(f"{v:.12g}" for v in np.asarray(offset.translation)),
            "rpy": " ".join(f"{v:.12g}" for v in np.asarray(rpy)),
        },
    )
    return ET.tostring(root, encoding="unicode")


def with_negligible_inertials(xml: str) -> str:
    """The URDF with a tiny <inertial> in every link that has none (frame-only links such as
    a tool point or a base_link with no mass)."""
    root = ET.fromstring(xml)
    changed = False
    for link in root.iter("link"):
        if link.find("inertial") is None:
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "mass", {"value": f"{NEGLIGIBLE_MASS:g}"})
            small = f"{NEGLIGIBLE_MASS * 1e-3:g}"
            axes = {"ixx": small, "iyy": small, "izz": small, "ixy": "0", "ixz": "0", "iyz": "0"}
            ET.SubElement(inertial, "inertia", axes)
            changed = True
    return ET.tostring(root, encoding="unicode") if changed else xml


ONE_AXIS_JOINTS = ("revolute", "continuous", "prismatic")
"""The joint types a single value (an angle or a length) places, which with_joints_fixed
can fix."""


def with_joints_fixed(xml: str, values: Mapping[str, float]) -> str:
    """The URDF with each joint named in values fixed at its value (rad for a revolute or
    continuous joint, m for a prismatic one): the joint's motion at that value folded into
    its origin, so that every link sits where the moving joint at that value put it.

    For pybullet, where a locked joint held by a position motor is a constraint the solver
    meets every step: Baxter's twelve (the other arm, the head, the fingers) took half of
    each step's time, and a fixed joint holds its value exactly. The joints keep their names
    and indices; only their type changes."""
    if not values:
        return xml
    root = ET.fromstring(xml)
    # the robot's own joints: a <transmission> names joints in <joint> elements too
    joints = {joint.get("name"): joint for joint in root.findall("joint")}
    for name, value in values.items():
        joint = joints.get(name)
        if joint is None:
            raise ModelError(
                f"unknown joint '{name}' to fix; available: {', '.join(str(j) for j in joints)}"
            )
        kind = joint.get("type")
        if kind not in ONE_AXIS_JOINTS:
            raise ModelError(
                f"joint '{name}' is {kind}: only {', '.join(ONE_AXIS_JOINTS)} joints are fixed "
                "at a value"
            )
        axis = _floats(joint.find("axis"), "xyz", "1 0 0")
        length = float(np.linalg.norm(axis))
        if not length > 0:
            raise ModelError(f"joint '{name}' has no axis to move along: xyz {axis.tolist()}")
        axis /= length
        origin = joint.find("origin")
        if origin is None:
            origin = ET.SubElement(joint, "origin")
        placement = pin.SE3(
            pin.rpy.rpyToMatrix(_floats(origin, "rpy", "0 0 0")), _floats(origin, "xyz", "0 0 0")
        )
        if kind == "prismatic":
            motion = pin.SE3(np.eye(3), axis * value)
        else:
            motion = pin.SE3(pin.exp3(axis * value), np.zeros(3))
        placement = placement * motion
        origin.set("xyz", " ".join(f"{v:.17g}" for v in placement.translation))
        origin.set("rpy", " ".join(f"{v:.17g}" for v in pin.rpy.matrixToRpy(placement.rotation)))
        joint.set("type", "fixed")
        for part in ("axis", "limit", "dynamics", "safety_controller", "mimic"):
            for element in joint.findall(part):
                joint.remove(element)
    return ET.tostring(root, encoding="unicode")


def _floats(element: ET.Element | None, attribute: str, default: str) -> np.ndarray:
    """The attribute's space-separated numbers (URDF's xyz and rpy), or the default's."""
    text = default if element is None else element.get(attribute, default)
    return np.array([float(v) for v in text.split()])
