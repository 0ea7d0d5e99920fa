"""A robot's collision geometry: the URDF's <collision> shapes on Pinocchio's GeometryModel.

Every mesh is checked as its convex hull first: a hull contains its mesh, GJK on hulls is
fast, and pybullet collides meshes as hulls too. A hull contact is then confirmed on the exact
meshes (a hull over-approximates a bent link, such as a forearm with its elbow housing, by
centimetres, and a concave torso's hull swallows the space in front of it that the arm works
in). A fixed mesh (the base, a torso) is a hull first too where the hull fits it closely
(`TIGHT_HULL`): the UR5's exact base mesh against its upper arm's hull cost 150 us a
configuration, most of a check, and as a hull 12 us. Baxter's torso and pedestal fill half
and a quarter of their hulls: the arms working in front of them would hit the hull at nearly
every check, so they stay exact meshes (a moving mesh is always a hull: mesh against mesh is
slower still).
"""

from __future__ import annotations

import re
import weakref
import xml.etree.ElementTree as ET
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel, frame_id


class Shape(NamedTuple):
    """One collision shape of the robot."""

    name: str
    """Pinocchio's geometry name (LINK_k)."""
    link: str
    """The URDF link it belongs to."""
    joint: int
    """The model joint that moves it (0: fixed)."""


class RobotGeometry:
    """The collision shapes of one robot model, and how far each joint can move them."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        try:
            geometry = pin.buildGeomFromUrdfString(
                model.pin_model, model.urdf_xml, pin.GeometryType.COLLISION
            )
        except (RuntimeError, ValueError) as exc:
            raise ModelError(f"{model.name}: cannot load the collision geometry: {exc}") from exc
        self.meshes: dict[int, coal.CollisionGeometry] = {}
        """The exact mesh of each shape checked as its hull, by shape index: a hull contact is
        confirmed on the meshes before it counts."""
        for k, obj in enumerate(geometry.geometryObjects):
            if isinstance(obj.geometry, coal.BVHModelBase):
                mesh = obj.geometry
                mesh.buildConvexHull(True, "Qt")
                if obj.parentJoint != 0 or _mesh_volume(mesh) >= TIGHT_HULL * _hull_volume(mesh):
                    self.meshes[k] = mesh
                    obj.geometry = mesh.convex
        self.geometry: pin.GeometryModel = geometry
        frames = model.pin_model.frames
        self.shapes = [
            Shape(obj.name, str(frames[obj.parentFrame].name), int(obj.parentJoint))
            for obj in geometry.geometryObjects
        ]
        shaped = {s.link for s in self.shapes}
        self.missing = [link for link in _visible_moving_links(model) if link not in shaped]
        """Links a joint moves that are drawn and carry mass (10 g or more) but have no
        collision shape: reported by `robobasis robots` and the contract. (A sensor frame of
        0.1 g, like Baxter's hand camera link, is not a body to collide with.)"""
        self.adjacent = _adjacent_links(model.urdf_xml)
        """Pairs of links joined by one URDF joint."""
        self.reach = self._joint_reach()
        """Per joint: an upper bound of the distance from its axis to any point it moves (m)."""

    @property
    def moving(self) -> list[int]:
        """Indices of the shapes a joint moves."""
        return [k for k, s in enumerate(self.shapes) if s.joint != 0]

    def _joint_reach(self) -> FloatArray:
        """r_j such that a joint step dq moves no point of the robot farther than
        sum_j |dq_j| r_j (every joint is revolute or prismatic; a prismatic one counts 1)."""
        self._reach_to = self._reach_matrix()
        reach: FloatArray = np.max(self._reach_to, axis=1)
        return reach

    def _reach_matrix(self) -> FloatArray:
        """R[i, k]: an upper bound of the distance from the axis of the joint of q index i to
        any point that model joint k carries directly (0 where that joint does not move k)."""
        m = self.model.pin_model
        extent = np.zeros(m.njoints)  # farthest point of any shape a joint carries directly
        tool = m.frames[frame_id(m, self.model.tool_frame)]  # the tool point moves too
        extent[tool.parentJoint] = float(np.linalg.norm(tool.placement.translation))
        for obj in self.geometry.geometryObjects:
            if obj.parentJoint == 0:
                continue
            radius = _bounding_radius(obj.geometry, obj.placement)
            extent[obj.parentJoint] = max(extent[obj.parentJoint], radius)
        reach = np.zeros((self.model.dof, m.njoints))
        for j in range(1, m.njoints):
            prismatic = re.fullmatch(
                r"JointModel(P[XYZ]|PrismaticUnaligned)", m.joints[j].shortname()
            )
            for k in range(j, m.njoints):
                if j not in m.supports[k]:
                    continue
                # a point carried by joint k lies within |chain j..k| + extent[k] of joint j
                chain = sum(
                    np.linalg.norm(m.jointPlacements[i].translation) for i in m.supports[k] if i > j
                )
                reach[m.joints[j].idx_q, k] = 1.0 if prismatic else chain + extent[k]
        return reach

    def relative_rate(self, joint_a: int, joint_b: int) -> float:
        """How far two shapes, moved by model joints joint_a and joint_b (0: fixed, or an
        obstacle), can close in on each other per radian of the largest joint step: only the
        joints that move one but not the other change their distance."""
        m = self.model.pin_model
        a, b = set(m.supports[joint_a]) - {0}, set(m.supports[joint_b]) - {0}
        rate = 0.0
        for shape_joint, own, other in ((joint_a, a, b), (joint_b, b, a)):
            for j in own - other:
                rate += float(self._reach_to[m.joints[j].idx_q, shape_joint])
        return rate

    def max_displacement(self, dq: FloatArray) -> float:
        """Upper bound of how far any point of the robot moves along a straight joint step."""
        return float(np.abs(dq) @ self.reach)


TIGHT_HULL = 0.75
"""A fixed mesh is checked as its hull first when it fills at least this much of it (the UR5's
base 0.85; Baxter's torso 0.51, pedestal 0.27). Only speed depends on it: a hull contact is
always confirmed on the mesh."""


def _mesh_volume(mesh: coal.BVHModelBase) -> float:
    """The volume a closed triangle mesh encloses (signed tetrahedra from the origin); an open
    mesh gives some smaller or larger number, which only changes how it is checked."""
    vertices = np.asarray(mesh.vertices())
    triangles = np.array(
        [[t[0], t[1], t[2]] for t in (mesh.tri_indices(i) for i in range(mesh.num_tris))]
    )
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    return abs(float(np.einsum("ij,ij->", a, np.cross(b, c)))) / 6


def _hull_volume(mesh: coal.BVHModelBase) -> float:
    return float(mesh.convex.computeVolume())


_CACHE: weakref.WeakKeyDictionary[RobotModel, RobotGeometry] = weakref.WeakKeyDictionary()


def geometry_of(model: RobotModel) -> RobotGeometry:
    """The model's collision geometry, built once per model (adapters build one model each)."""
    if model not in _CACHE:
        _CACHE[model] = RobotGeometry(model)
    return _CACHE[model]


def _bounding_radius(shape: coal.CollisionGeometry, placement: pin.SE3) -> float:
    """Distance from the joint's origin to the farthest point of the shape (an upper bound)."""
    if isinstance(shape, coal.ConvexBase):
        points = np.array([placement.act(np.asarray(p)) for p in shape.points()])
        return float(np.max(np.linalg.norm(points, axis=1)))
    shape.computeLocalAABB()
    centre = placement.act(np.asarray(shape.aabb_center))
    return float(np.linalg.norm(centre) + shape.aabb_radius)


def _visible_moving_links(model: RobotModel) -> list[str]:
    """Links a joint moves that the URDF draws (a link with only a frame has no volume)."""
    m = model.pin_model
    drawn = {
        str(link.get("name"))
        for link in ET.fromstring(model.urdf_xml).iter("link")
        if link.find("visual") is not None and _mass(link) >= MIN_BODY_MASS
    }
    return [
        str(f.name)
        for f in m.frames
        if f.type == pin.FrameType.BODY and f.parentJoint != 0 and str(f.name) in drawn
    ]


MIN_BODY_MASS = 0.01
"""kg: a lighter drawn link is a sensor or a frame marker, not a body to collide with."""


def _mass(link: ET.Element) -> float:
    mass = link.find("inertial/mass")
    return float(mass.get("value", "0")) if mass is not None else float("inf")


def _adjacent_links(urdf_xml: str) -> set[frozenset[str]]:
    root = ET.fromstring(urdf_xml)
    pairs = set()
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            pairs.add(frozenset((str(parent.get("link")), str(child.get("link")))))
    return pairs
