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

import functools
import hashlib
import math
import re
import weakref
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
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
        urdf = ET.fromstring(model.urdf_xml)  # parsed once (Baxter's: ~7 ms)
        self.missing = [link for link in _visible_moving_links(model, urdf) if link not in shaped]
        """Links a joint moves that are drawn and carry mass (10 g or more) but have no
        collision shape: reported by `robobasis robots` and the contract. (A sensor frame of
        0.1 g, like Baxter's hand camera link, is not a body to collide with.)"""
        self.adjacent = _adjacent_links(urdf)
        """Pairs of links joined by one URDF joint."""
        self.radii = [
            bounding_radius(obj.geometry, obj.placement) for obj in geometry.geometryObjects
        ]
        """Per shape: an upper bound of its points' distance from its joint's origin (m; a
        fixed shape's from the model's root)."""
        m = model.pin_model
        self._chains = [list(chain) for chain in m.supports]
        """Per model joint: the joints from the root to it (the root 0 first)."""
        self._carried = [set(chain) for chain in m.supports]
        self._prismatic = [
            re.fullmatch(r"JointModel(P[XYZ]|PrismaticUnaligned)", joint.shortname()) is not None
            for joint in m.joints
        ]
        self._offsets = [_offset_bound(m, j, self._prismatic) for j in range(m.njoints)]
        """Per model joint: an upper bound of the distance from its parent's origin to its."""
        self.reach = self._joint_reach()
        """Per joint: an upper bound of the distance from its axis to any point it moves (m)."""

    @functools.cached_property
    def digest(self) -> str:
        """SHA-256 of everything a check of these shapes depends on: the URDF, the kinematic
        model (joints, placements, limits), and every shape as it is checked (its joint,
        placement and points: a hull's points, a mesh's file and scale, a primitive's
        parameters). What a cache of results about this geometry is keyed by: a mesh file
        changed under the same URDF, or a hull built otherwise, changes it."""
        digest = hashlib.sha256(self.model.urdf_xml.encode())
        digest.update(self.model.pin_model.saveToString().encode())
        for k, obj in enumerate(self.geometry.geometryObjects):
            digest.update(f"{obj.name}|{obj.parentJoint}|".encode())
            digest.update(obj.placement.homogeneous.tobytes())
            for shape in (obj.geometry, self.meshes.get(k)):
                if shape is not None:
                    digest.update(_shape_bytes(shape, obj))
        return digest.hexdigest()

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
        for obj, radius in zip(self.geometry.geometryObjects, self.radii, strict=True):
            if obj.parentJoint == 0:
                continue
            extent[obj.parentJoint] = max(extent[obj.parentJoint], radius)
        reach = np.zeros((self.model.dof, m.njoints))
        for j in range(1, m.njoints):
            for k in range(j, m.njoints):
                if j not in self._carried[k]:
                    continue
                # a point carried by joint k lies within |chain j..k| + extent[k] of joint j
                chain = sum(self._offsets[i] for i in self._chains[k] if i > j)
                reach[m.joints[j].idx_q, k] = 1.0 if self._prismatic[j] else chain + extent[k]
        return reach

    def relative_rate(
        self,
        joint_a: int,
        joint_b: int,
        radius_a: float = math.inf,
        radius_b: float = math.inf,
    ) -> float:
        """How far two shapes, moved by model joints joint_a and joint_b (0: fixed, or an
        obstacle), can close in on each other per radian of the largest joint step: only the
        joints that move one but not the other change their distance.

        The bound is the motion of each shape's points seen from the joint both hang from.
        Where one shape's joint carries the other's (a fixed shape and a link; a link and
        one farther out on the arm), the other's points seen from it is a second bound: the
        motion of the inner shape's points seen from the outer one, which needs how far the
        inner shape reaches from its joint's origin (radius_a, radius_b; an obstacle's from
        the model's root). The smaller counts: the UR5's upper arm reaches 0.49 m from its
        joint and its base 0.11 m from the root, so their pair closes in at 0.54 m/rad, not
        1.11."""
        m = self.model.pin_model
        a, b = self._carried[joint_a] - {0}, self._carried[joint_b] - {0}
        rate = 0.0
        for shape_joint, own, other in ((joint_a, a, b), (joint_b, b, a)):
            for j in own - other:
                rate += float(self._reach_to[m.joints[j].idx_q, shape_joint])
        for inner, outer, radius in ((joint_a, joint_b, radius_a), (joint_b, joint_a, radius_b)):
            if inner != outer and inner in self._carried[outer] and math.isfinite(radius):
                rate = min(rate, self._seen_from_outer(inner, outer, radius))
        return rate

    def _seen_from_outer(self, inner: int, outer: int, radius: float) -> float:
        """The closing rate of a shape on joint `inner` (within radius of its origin) as seen
        from one on joint `outer`, which inner carries: each joint j between them turns the
        inner shape's points, as seen from the outer, about j's axis, and they lie within
        radius plus the chain of joint offsets from inner's origin to j's."""
        rate, chain = 0.0, 0.0
        for j in self._chains[outer]:
            if j in self._carried[inner]:
                continue  # a joint that moves both shapes alike
            chain += self._offsets[j]
            rate += 1.0 if self._prismatic[j] else radius + chain
        return rate

    def max_displacement(self, dq: FloatArray) -> float:
        """Upper bound of how far any point of the robot moves along a straight joint step."""
        return float(np.abs(dq) @ self.reach)


def _offset_bound(m: pin.Model, j: int, prismatic: list[bool]) -> float:
    """An upper bound of the distance from joint j's parent's origin to j's origin: its
    placement's offset, with the parent's travel where the parent is prismatic (the root,
    joint 0, has none)."""
    if j == 0:
        return 0.0
    offset = float(np.linalg.norm(m.jointPlacements[j].translation))
    parent = m.parents[j]
    if prismatic[parent]:
        q = m.joints[parent].idx_q
        offset += float(max(abs(m.lowerPositionLimit[q]), abs(m.upperPositionLimit[q])))
    return offset


TIGHT_HULL = 0.75
"""A fixed mesh is checked as its hull first when it fills at least this much of it (the UR5's
base 0.85; Baxter's torso 0.51, pedestal 0.27). Only speed depends on it: a hull contact is
always confirmed on the mesh."""


def _mesh_volume(mesh: coal.BVHModelBase) -> float:
    """The volume a closed triangle mesh encloses (coal's sum of signed tetrahedra from the
    origin, in C++: reading Baxter's torso's 9159 triangles into numpy took 20-35 ms); an
    open mesh gives some smaller or larger number, which only changes how it is checked."""
    return abs(float(mesh.computeVolume()))


def _mesh_arrays(mesh: coal.BVHModelBase) -> tuple[FloatArray, NDArray[np.int64]]:
    """(vertices N x 3, triangles M x 3 vertex indices) of a mesh."""
    triangles = [[t[0], t[1], t[2]] for t in (mesh.tri_indices(i) for i in range(mesh.num_tris))]
    return np.asarray(mesh.vertices()), np.array(triangles, dtype=np.int64).reshape(-1, 3)


def _shape_bytes(shape: coal.CollisionGeometry, source: pin.GeometryObject) -> bytes:
    """What a shape is, as bytes: its type and its points (a hull's), a mesh's file and
    scale (what it is loaded from, which coal's version in every cache key pins) or, with
    no file to read, its vertices and triangles, or parameters (a primitive's, as coal
    serialises it). The file, not the triangles: coal hands those out one Python call
    each, 20 ms for Baxter's torso, where hashing its 0.7 MB file takes 2."""
    kind = type(shape).__name__.encode()
    if isinstance(shape, coal.ConvexBase):
        return kind + np.asarray(shape.points()).tobytes()
    if isinstance(shape, coal.BVHModelBase):
        try:
            loaded_from = Path(source.meshPath).read_bytes()
        except OSError:  # a mesh built in memory: its arrays
            vertices, triangles = _mesh_arrays(shape)
            return kind + vertices.tobytes() + triangles.tobytes()
        return kind + loaded_from + np.asarray(source.meshScale, dtype=float).tobytes()
    shape.computeLocalAABB()  # serialised too: the same whether or not it was computed before
    return kind + str(shape.saveToString()).encode()


def _hull_volume(mesh: coal.BVHModelBase) -> float:
    return float(mesh.convex.computeVolume())


_CACHE: weakref.WeakKeyDictionary[RobotModel, RobotGeometry] = weakref.WeakKeyDictionary()


def geometry_of(model: RobotModel) -> RobotGeometry:
    """The model's collision geometry, built once per model (adapters build one model each)."""
    if model not in _CACHE:
        _CACHE[model] = RobotGeometry(model)
    return _CACHE[model]


def bounding_radius(shape: coal.CollisionGeometry, placement: pin.SE3) -> float:
    """Distance from the origin of the frame the shape is placed in (its joint's, or the
    model's root for an obstacle) to the farthest point of the shape (an upper bound)."""
    if isinstance(shape, coal.ConvexBase):
        points = np.asarray(shape.points()) @ placement.rotation.T + placement.translation
        return float(np.max(np.linalg.norm(points, axis=1)))
    shape.computeLocalAABB()
    centre = placement.act(np.asarray(shape.aabb_center))
    return float(np.linalg.norm(centre) + shape.aabb_radius)


def _visible_moving_links(model: RobotModel, urdf: ET.Element) -> list[str]:
    """Links a joint moves that the URDF draws (a link with only a frame has no volume)."""
    m = model.pin_model
    drawn = {
        str(link.get("name"))
        for link in urdf.iter("link")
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


def _adjacent_links(root: ET.Element) -> set[frozenset[str]]:
    pairs = set()
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            pairs.add(frozenset((str(parent.get("link")), str(child.get("link")))))
    return pairs
