"""Denavit-Hartenberg tables: the chain's transforms, and conversion to a URDF.

Converting to a URDF (with yourdfpy) lets Pinocchio and pybullet load the same model as
every URDF-defined robot. Each link gets cylinders along its DH offsets and a mass, so the
physics simulation has inertias to work with. The URDF text is kept in the user's cache
(`robobasis.core.fileio.cache`): yourdfpy's import (trimesh, scipy.spatial) cost 0.7-1.8 s
of every process that built a DH robot's model (`robots`, `run`, the main job, each sweep
worker), more than the rest of such a command.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.fileio.cache import cached_text, distribution_versions
from robobasis.core.kinematics import frames
from robobasis.core.kinematics.frames import FloatArray, se3
from robobasis.schemas.dh import DHJoint, DHTable

if TYPE_CHECKING:
    import yourdfpy


def _rot_x(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _trans(x: float, y: float, z: float) -> FloatArray:
    out = np.eye(4)
    out[:3, 3] = (x, y, z)
    return out


def dh_link_transform(joint: DHJoint, q: float, convention: str = "standard") -> FloatArray:
    """4x4 transform of one DH row at joint value q."""
    theta = q + joint.theta_offset
    if convention == "standard":
        return _rot_z(theta) @ _trans(joint.a, 0, joint.d) @ _rot_x(joint.alpha)
    return _rot_x(joint.alpha) @ _trans(joint.a, 0, 0) @ _rot_z(theta) @ _trans(0, 0, joint.d)


def dh_forward_kinematics(table: DHTable, q: ArrayLike) -> FloatArray:
    """4x4 pose of the tool frame in the base frame: the product of the rows' transforms,
    then the table's tool offset."""
    values = np.asarray(q, dtype=float).reshape(-1)
    if values.shape[0] != len(table.joints):
        raise InvalidValue(f"DH table has {len(table.joints)} joints, got {values.shape[0]} values")
    out = np.eye(4)
    for joint, value in zip(table.joints, values, strict=True):
        out = out @ dh_link_transform(joint, float(value), table.convention)
    return out @ dh_tool_offset(table)


def dh_tool_offset(table: DHTable) -> FloatArray:
    """4 x 4 transform from the last DH frame to the table's tool frame."""
    offset = table.tool_offset
    return np.asarray(se3(offset.position, offset.quaternion_xyzw).homogeneous)


def _joint_origin(table: DHTable, i: int) -> FloatArray:
    """Origin of URDF joint i in its parent link frame (joint axis: the child's z)."""
    joint = table.joints[i]
    if table.convention == "standard":
        # Rz(q) comes first in a standard row, so the constant part of the previous row
        # becomes this joint's origin; the offset commutes with Rz(q).
        prev = (
            _trans(table.joints[i - 1].a, 0, table.joints[i - 1].d)
            @ _rot_x(table.joints[i - 1].alpha)
            if i > 0
            else np.eye(4)
        )
        return prev @ _rot_z(joint.theta_offset)
    return (
        _rot_x(joint.alpha)
        @ _trans(joint.a, 0, 0)
        @ _trans(0, 0, joint.d)
        @ _rot_z(joint.theta_offset)
    )


def _tool_origin(table: DHTable) -> FloatArray:
    last = table.joints[-1]
    if table.convention == "standard":
        return _trans(last.a, 0, last.d) @ _rot_x(last.alpha) @ dh_tool_offset(table)
    return dh_tool_offset(table)


def _link_path(table: DHTable, i: int) -> list[FloatArray]:
    """Points in link i's frame from its origin to the next joint's origin, along DH axes."""
    origin = np.zeros(3)
    if table.convention == "standard":
        j = table.joints[i]
        return [origin, np.array([0.0, 0.0, j.d]), np.array([j.a, 0.0, j.d])]
    if i + 1 < len(table.joints):
        nxt = table.joints[i + 1]
        end = _joint_origin(table, i + 1)[:3, 3]
        return [origin, np.array([nxt.a, 0.0, 0.0]), end]
    return [origin]


def _segment_frame(p0: FloatArray, p1: FloatArray) -> FloatArray:
    """Pose whose z axis runs from p0 to p1, centred between them."""
    axis = p1 - p0
    z = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    out = np.eye(4)
    out[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    out[:3, 3] = (p0 + p1) / 2
    return out


def _link_geometry(
    name: str, points: list[FloatArray], radius: float, mass: float
) -> tuple[list[yourdfpy.Visual], list[yourdfpy.Collision], yourdfpy.Inertial]:
    import yourdfpy  # here: it imports trimesh and scipy.spatial (1-1.4 s), not needed for FK

    material = yourdfpy.Material(
        name="robobasis_grey", color=yourdfpy.Color(np.array([0.6, 0.6, 0.65, 1]))
    )
    segments = [(p0, p1) for p0, p1 in itertools.pairwise(points) if np.linalg.norm(p1 - p0) > 1e-9]
    joint_ball = yourdfpy.Geometry(sphere=yourdfpy.Sphere(radius=radius * 1.2))
    visuals = [
        yourdfpy.Visual(
            name=f"{name}_joint", origin=np.eye(4), geometry=joint_ball, material=material
        )
    ]
    collisions = [yourdfpy.Collision(name=f"{name}_joint", origin=np.eye(4), geometry=joint_ball)]
    lengths = [float(np.linalg.norm(p1 - p0)) for p0, p1 in segments]
    total = sum(lengths)
    if total == 0:
        inertia = np.eye(3) * (2 / 5) * mass * (radius * 1.2) ** 2
        return visuals, collisions, yourdfpy.Inertial(origin=np.eye(4), mass=mass, inertia=inertia)
    com = (
        sum(
            ((p0 + p1) / 2 * ln for (p0, p1), ln in zip(segments, lengths, strict=True)),
            np.zeros(3),
        )
        / total
    )
    inertia = np.zeros((3, 3))
    for k, ((p0, p1), length) in enumerate(zip(segments, lengths, strict=True)):
        frame = _segment_frame(p0, p1)
        geometry = yourdfpy.Geometry(cylinder=yourdfpy.Cylinder(radius=radius, length=length))
        visuals.append(
            yourdfpy.Visual(name=f"{name}_{k}", origin=frame, geometry=geometry, material=material)
        )
        collisions.append(yourdfpy.Collision(name=f"{name}_{k}", origin=frame, geometry=geometry))
        m = mass * length / total
        local = np.diag([m * (3 * radius**2 + length**2) / 12] * 2 + [m * radius**2 / 2])
        R, c = frame[:3, :3], frame[:3, 3] - com
        inertia += R @ local @ R.T + m * (c @ c * np.eye(3) - np.outer(c, c))
    return visuals, collisions, yourdfpy.Inertial(origin=_trans(*com), mass=mass, inertia=inertia)


def dh_to_urdf(table: DHTable, robot_name: str) -> str:
    """URDF text of the chain: base frame, one link per joint, and a fixed tool frame. From
    the cache when the same table, name, code (this module's and frames') and versions of
    the libraries that write it made it before (see the module)."""
    return cached_text(
        "dh-urdf", _urdf_inputs(table, robot_name), lambda: _written_urdf(table, robot_name)
    )


URDF_WRITERS = ("yourdfpy", "lxml", "numpy")
"""The distributions whose versions can change the URDF text (yourdfpy writes it with lxml,
numpy's types format the numbers)."""


def _urdf_inputs(table: DHTable, robot_name: str) -> list[str]:
    """Everything dh_to_urdf's text depends on."""
    versions = distribution_versions(URDF_WRITERS)
    # this module's code, and that of frames.se3, which turns the tool offset into a matrix
    sources = [Path(f).read_text(encoding="utf-8") for f in (__file__, frames.__file__)]
    return [table.model_dump_json(), robot_name, *sources, *versions]


def _written_urdf(table: DHTable, robot_name: str) -> str:
    """dh_to_urdf's text, written by yourdfpy."""
    import yourdfpy

    base_visual = yourdfpy.Visual(
        name="base",
        origin=np.eye(4),
        geometry=yourdfpy.Geometry(
            cylinder=yourdfpy.Cylinder(radius=table.link_radius * 2, length=0.02)
        ),
    )
    base_collision = yourdfpy.Collision(
        name="base", origin=base_visual.origin, geometry=base_visual.geometry
    )
    links = [
        yourdfpy.Link(
            name=table.base_frame,
            visuals=[base_visual],
            collisions=[base_collision],
            inertial=yourdfpy.Inertial(origin=np.eye(4), mass=5.0, inertia=np.eye(3) * 0.05),
        )
    ]
    joints = []
    parent = table.base_frame
    for i, joint in enumerate(table.joints):
        child = f"{joint.name}_link"
        visuals, collisions, inertial = _link_geometry(
            child, _link_path(table, i), table.link_radius, joint.mass
        )
        links.append(
            yourdfpy.Link(name=child, visuals=visuals, collisions=collisions, inertial=inertial)
        )
        joints.append(
            yourdfpy.Joint(
                name=joint.name,
                type="revolute",
                parent=parent,
                child=child,
                origin=_joint_origin(table, i),
                axis=np.array([0.0, 0.0, 1.0]),
                limit=yourdfpy.Limit(
                    effort=joint.effort,
                    velocity=joint.velocity,
                    lower=joint.lower,
                    upper=joint.upper,
                ),
                dynamics=yourdfpy.Dynamics(damping=0.1, friction=0.0),
            )
        )
        parent = child
    # A frame-only link still needs an inertial: pybullet would give it 1 kg and 1 kg m^2.
    links.append(
        yourdfpy.Link(
            name=table.tool_frame,
            inertial=yourdfpy.Inertial(origin=np.eye(4), mass=1e-3, inertia=np.eye(3) * 1e-9),
        )
    )
    joints.append(
        yourdfpy.Joint(
            name=f"{table.tool_frame}_fixed_joint",
            type="fixed",
            parent=parent,
            child=table.tool_frame,
            origin=_tool_origin(table),
        )
    )
    robot = yourdfpy.Robot(name=robot_name, links=links, joints=joints)
    urdf = yourdfpy.URDF(robot=robot, build_scene_graph=False, load_meshes=False)
    xml = urdf.write_xml_string()
    return xml.decode() if isinstance(xml, bytes) else str(xml)
