"""A robot's collision geometry: how far a joint step can bring two of its shapes together,
measured against the shapes' own vertices and coal's distances."""

from __future__ import annotations

import itertools
import re
import struct
import subprocess
import sys
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.planning.geometry import RobotGeometry

STEP = 0.05
"""The largest joint change of each random step (rad)."""


def _vertices(shape: coal.CollisionGeometry) -> np.ndarray:
    """A hull's or a mesh's hull's vertices; a box's corners; points on a cylinder's rims and
    on a sphere (a rigid motion moves a convex shape's points farthest at its boundary)."""
    if isinstance(shape, coal.ConvexBase):
        return np.asarray(shape.points())
    if isinstance(shape, coal.BVHModelBase):  # its hull's: the farthest move is at one
        from scipy.spatial import ConvexHull

        points = np.asarray(shape.vertices())
        return np.asarray(points[ConvexHull(points).vertices])
    if isinstance(shape, coal.Box):
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
        corners: np.ndarray = signs * np.asarray(shape.halfSide)
        return corners
    turn = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    if isinstance(shape, coal.Cylinder):
        rim: np.ndarray = np.column_stack([np.cos(turn), np.sin(turn)]) * shape.radius
        ends = (-shape.halfLength, shape.halfLength)
        return np.vstack([np.column_stack([rim, np.full(64, z)]) for z in ends])
    assert isinstance(shape, coal.Sphere), type(shape)
    polar = np.linspace(0.0, np.pi, 17)
    sphere = [
        (np.sin(t) * np.cos(a), np.sin(t) * np.sin(a), np.cos(t)) for t in polar for a in turn
    ]
    on_sphere: np.ndarray = np.array(sphere) * shape.radius
    return on_sphere


def _placements(geometry: RobotGeometry, q: np.ndarray) -> list[pin.SE3]:
    model = geometry.model.pin_model
    data, geom_data = model.createData(), geometry.geometry.createData()
    pin.updateGeometryPlacements(model, data, geometry.geometry, geom_data, q)
    return [geom_data.oMg[k].copy() for k in range(geometry.geometry.ngeoms)]


def _moved(points: np.ndarray, before: pin.SE3, after: pin.SE3) -> float:
    """How far the points (in their shape's frame) move between two placements."""
    a = points @ before.rotation.T + before.translation
    b = points @ after.rotation.T + after.translation
    return float(np.max(np.linalg.norm(b - a, axis=1)))


def _nested_pairs(geometry: RobotGeometry) -> list[tuple[int, int]]:
    """(inner, outer) shapes on different joints, inner's joint carrying outer's (or fixed)."""
    supports = geometry.model.pin_model.supports
    shapes = geometry.shapes
    return [
        (i, j)
        for i in range(len(shapes))
        for j in range(len(shapes))
        if shapes[i].joint != shapes[j].joint and shapes[i].joint in supports[shapes[j].joint]
    ]


@pytest.mark.parametrize(("name", "steps"), [("ur5", 200), ("baxter", 40)])
def test_a_joint_step_moves_each_shape_less_than_its_bound_seen_from_the_other(
    registry: RobotRegistry, name: str, steps: int
) -> None:
    """For random configurations and steps (fewer among Baxter's 506 pairs of shapes), and
    every pair of shapes where one's joint carries the other's: the outer shape's vertices
    seen from the inner move less than the common-joint bound, and the inner's seen from the
    outer less than the second bound, the radius one (relative_rate takes the smaller)."""
    robot = registry.robot(name)
    geometry = robot.collision_geometry
    objects = geometry.geometry.geometryObjects
    vertices = [_vertices(obj.geometry) for obj in objects]
    bounds = {  # per (inner, outer): the common-joint bound and the radius one
        (i, j): (
            geometry.relative_rate(objects[i].parentJoint, objects[j].parentJoint) * STEP,
            geometry._seen_from_outer(
                objects[i].parentJoint, objects[j].parentJoint, geometry.radii[i]
            )
            * STEP,
        )
        for i, j in _nested_pairs(geometry)
    }
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(steps):
        q = robot.model.random_configuration(rng)
        dq = rng.uniform(-1.0, 1.0, robot.dof)
        dq *= STEP / np.abs(dq).max()
        before, after = _placements(geometry, q), _placements(geometry, q + dq)
        for (i, j), (common_bound, radius_bound) in bounds.items():
            outer_seen = _moved(vertices[j], before[i].actInv(before[j]), after[i].actInv(after[j]))
            inner_seen = _moved(vertices[i], before[j].actInv(before[i]), after[j].actInv(after[i]))
            assert outer_seen <= common_bound + 1e-12, (geometry.shapes[i], geometry.shapes[j])
            assert inner_seen <= radius_bound + 1e-12, (geometry.shapes[i], geometry.shapes[j])
            worst = max(worst, inner_seen / radius_bound)
    assert worst > 0.4  # the bound is not so loose that the check means nothing


def test_the_ur5_upper_arm_and_base_close_in_at_their_smaller_bound(
    registry: RobotRegistry,
) -> None:
    """The UR5's base and upper arm: seen from the upper arm, the base (within 0.11 m of the
    root) turns about the two shoulder joints, whose origins lie 0.09 and 0.23 m from the
    root: 0.20 + 0.34 = 0.54 m/rad, where the upper arm's 0.49 m reach seen from the base
    gave 1.11. Their hulls' distance (coal) changes by less over 300 random steps."""
    robot = registry.robot("ur5")
    geometry = robot.collision_geometry
    index = {shape.link: k for k, shape in enumerate(geometry.shapes)}
    base, arm = index["base_link"], index["upper_arm_link"]
    joints = geometry.shapes[base].joint, geometry.shapes[arm].joint
    radii = geometry.radii[base], geometry.radii[arm]
    assert geometry.relative_rate(*joints) == pytest.approx(1.11, abs=0.01)
    rate = geometry.relative_rate(*joints, *radii)
    assert rate == pytest.approx(0.535, abs=0.01)
    assert geometry.relative_rate(joints[1], joints[0], radii[1], radii[0]) == rate
    model = robot.model.pin_model
    geom = geometry.geometry.copy()
    geom.removeAllCollisionPairs()
    geom.addCollisionPair(pin.CollisionPair(base, arm))
    data, geom_data = model.createData(), geom.createData()

    def distance(q: np.ndarray) -> float:
        pin.computeDistances(model, data, geom, geom_data, q)
        return float(geom_data.distanceResults[0].min_distance)

    rng = np.random.default_rng(6)
    for _ in range(300):
        q = robot.model.random_configuration(rng)
        dq = rng.uniform(-1.0, 1.0, robot.dof)
        dq *= STEP / np.abs(dq).max()
        assert abs(distance(q + dq) - distance(q)) <= rate * STEP


def test_the_digest_names_the_shapes_as_built(registry: RobotRegistry) -> None:
    """Two builds of one model's geometry have one digest (a cache entry keyed by it is read
    again); the same URDF with one collision cylinder's radius 1 mm larger, or a
    joint limit changed, has another (an entry made for the old robot is never read)."""
    from robobasis.core.kinematics.model import RobotModel

    model = registry.robot("hp3jc").model
    digest = RobotGeometry(model).digest
    assert RobotGeometry(model).digest == digest

    def variant(xml: str) -> str:
        rebuilt = RobotModel.from_urdf(xml, model.base_frame, model.tool_frame, name="hp3jc")
        assert rebuilt.joint_names == model.joint_names
        return RobotGeometry(rebuilt).digest

    xml = model.urdf_xml
    assert variant(xml) == digest  # the same text rebuilt: the same robot
    wider = '<cylinder radius="0.08" length="0.02"/>'
    assert xml.count(wider) >= 1
    assert variant(xml.replace(wider, '<cylinder radius="0.081" length="0.02"/>', 1)) != digest
    lowest = 'lower="-2.9670597283903604"'
    assert lowest in xml
    assert variant(xml.replace(lowest, 'lower="-2.9"', 1)) != digest


def test_the_digest_changes_with_a_mesh_file_under_the_same_urdf(
    registry: RobotRegistry, tmp_path: Path
) -> None:
    """The UR5 with its shoulder's collision mesh in a file of its own: the mesh scaled by
    0.1 % in place (the URDF text unchanged) gives its geometry another digest."""
    import os

    from robobasis.core.kinematics.model import RobotModel

    model = registry.robot("ur5").model
    xml = model.urdf_xml
    shipped = next(
        m for m in re.findall(r'filename="([^"]+\.stl)"', xml) if m.endswith("/shoulder.stl")
    )
    mesh = tmp_path / "shoulder.stl"
    mesh.write_bytes(Path(shipped).read_bytes())
    xml = xml.replace(f'filename="{shipped}"', f'filename="{mesh}"')

    def digest() -> str:
        rebuilt = RobotModel.from_urdf(xml, model.base_frame, model.tool_frame, name="ur5")
        return RobotGeometry(rebuilt).digest

    before = digest()
    data = bytearray(mesh.read_bytes())  # binary STL: 80-byte header, count, 50 B a triangle
    (count,) = struct.unpack_from("<I", data, 80)
    for k in range(count):
        offset = 84 + 50 * k + 12  # the three vertices after the normal
        vertices = struct.unpack_from("<9f", data, offset)
        struct.pack_into("<9f", data, offset, *(v * 1.001 for v in vertices))
    mesh.write_bytes(bytes(data))
    stat = mesh.stat()
    os.utime(mesh, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**10))  # a later file
    assert digest() != before


def test_the_digest_is_the_same_in_another_process(registry: RobotRegistry) -> None:
    """A new process builds the UR5's geometry with the same digest: what lets it read the
    entries this one wrote."""
    probe = (
        "from robobasis.core.framework.registry import RobotRegistry\n"
        "print(RobotRegistry.load(None).robot('ur5').collision_geometry.digest)\n"
    )
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == registry.robot("ur5").collision_geometry.digest


@pytest.mark.parametrize("name", ["ur5", "baxter"])
def test_a_fixed_mesh_is_kept_as_a_mesh_where_it_fills_less_than_tight_hull(
    registry: RobotRegistry, name: str
) -> None:
    """A fixed link's mesh stays a mesh (its hull would block the space around it) exactly
    where its volume, summed here in numpy over its own triangles, is under TIGHT_HULL of
    its hull's; Baxter keeps two (torso 0.51, pedestal 0.27), the UR5's base becomes its
    hull (0.85)."""
    from robobasis.core.planning.geometry import TIGHT_HULL, _mesh_arrays

    model = registry.robot(name).model
    built = RobotGeometry(model)
    raw = pin.buildGeomFromUrdfString(model.pin_model, model.urdf_xml, pin.GeometryType.COLLISION)
    kept = 0
    for k, obj in enumerate(raw.geometryObjects):
        mesh = obj.geometry
        if obj.parentJoint != 0 or not isinstance(mesh, coal.BVHModelBase):
            continue
        vertices, triangles = _mesh_arrays(mesh)
        a, b, c = (vertices[triangles[:, i]] for i in range(3))
        volume = abs(float(np.einsum("ij,ij->", a, np.cross(b, c)))) / 6
        mesh.buildConvexHull(True, "Qt")
        as_mesh = volume < TIGHT_HULL * float(mesh.convex.computeVolume())
        assert isinstance(built.geometry.geometryObjects[k].geometry, coal.BVHModelBase) == as_mesh
        kept += as_mesh
    assert kept == {"ur5": 0, "baxter": 2}[name]
