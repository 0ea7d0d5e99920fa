"""Edits of URDF text that robobasis makes before Pinocchio or pybullet read it: a fixed tool
link at an offset from the chain's last link, and negligible inertials for frame-only links."""

from __future__ import annotations

import xml.etree.ElementTree as ET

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
