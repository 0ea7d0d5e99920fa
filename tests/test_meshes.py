"""The robots' visual geometry for the replay: on the joints Pinocchio gives them, meshes
reduced without losing the links' outline, each file read once."""

from __future__ import annotations

import functools
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.replay.errors import ReplayError
from robobasis.core.replay.meshes import MESH_TRIANGLES, visual_parts


@functools.cache
def _pinocchio_visuals(model: RobotModel) -> dict[str, list[pin.GeometryObject]]:
    """Pinocchio's own visual geometry (its URDF parser, meshes loaded by assimp), by link."""
    geometry = pin.buildGeomFromUrdfString(model.pin_model, model.urdf_xml, pin.GeometryType.VISUAL)
    by_link: dict[str, list[pin.GeometryObject]] = defaultdict(list)
    for obj in geometry.geometryObjects:
        by_link[str(model.pin_model.frames[obj.parentFrame].name)].append(obj)
    return by_link


def test_parts_ride_on_the_joints_pinocchio_gives_them(model: RobotModel) -> None:
    """Each visual part has the parent joint and placement of Pinocchio's own visual
    geometry object for that link (a locked joint's links ride on the joint before)."""
    expected = _pinocchio_visuals(model)
    parts = visual_parts(model)
    assert len(parts) == sum(len(v) for v in expected.values())
    seen: dict[str, int] = defaultdict(int)
    for part in parts:
        obj = expected[part.link][seen[part.link]]
        seen[part.link] += 1
        assert part.joint == obj.parentJoint, part.name
        assert np.allclose(part.placement, obj.placement.homogeneous, atol=1e-9), part.name


@pytest.mark.parametrize("robot", ["ur5", "baxter"])
def test_reduced_meshes_keep_the_outline(adapters: dict, robot: str) -> None:  # type: ignore[type-arg]
    """Every reduced mesh lies within 3 % of its size (and 2 cm) of the full mesh's surface,
    and spans the box assimp (Pinocchio's loader) finds for the file, to 3 % of its size;
    about MESH_TRIANGLES triangles at most."""
    import trimesh

    model = adapters[robot].model()
    expected = _pinocchio_visuals(model)
    checked = set()
    for part in visual_parts(model):
        if part.mesh is None or part.mesh.key in checked:  # both of Baxter's arms: once
            continue
        checked.add(part.mesh.key)
        path = part.mesh.key.split("@")[0]
        (full,) = [o for o in expected[part.link] if o.meshPath == path]
        vertices = np.asarray(full.geometry.vertices())
        size = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))
        reduced = part.mesh.vertices.astype(float)
        scene: Any = trimesh.load(path, force="scene")
        surface = trimesh.util.concatenate(scene.dump())
        _, distance, _ = trimesh.proximity.closest_point(surface, reduced)  # type: ignore[no-untyped-call]
        assert distance.max() <= min(0.03 * size, 0.02), part.name
        for ours, theirs in ((reduced.min(0), vertices.min(0)), (reduced.max(0), vertices.max(0))):
            assert np.allclose(ours, theirs, atol=0.03 * size), part.name
        assert len(part.mesh.faces) <= 1.15 * MESH_TRIANGLES, part.name
        assert part.mesh.faces.max() < len(reduced)


def test_a_mesh_file_is_read_once(baxter_model: RobotModel) -> None:
    """Baxter's left and right arms draw the same mesh objects (one per file)."""
    parts = {p.name: p for p in visual_parts(baxter_model)}
    assert parts["left_upper_shoulder"].mesh is parts["right_upper_shoulder"].mesh
    assert parts["left_wrist"].mesh is parts["right_wrist"].mesh


def test_a_missing_mesh_file_is_named(tmp_path: Path) -> None:
    """A URDF whose visual mesh does not exist gives a ReplayError naming the file."""
    missing = tmp_path / "nowhere" / "link.stl"
    urdf = f"""<robot name="one">
      <link name="base"/>
      <link name="tip"><visual><geometry><mesh filename="{missing}"/></geometry></visual></link>
      <joint name="j" type="revolute"><parent link="base"/><child link="tip"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    </robot>"""
    model = RobotModel.from_urdf(urdf, "base", "tip", name="one")
    with pytest.raises(
        ReplayError, match=f"one: the mesh of visual tip, {missing}, does not exist"
    ):
        visual_parts(model)


def test_a_reduced_mesh_is_kept_for_the_next_process(
    ur5_model: RobotModel, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A mesh reduced once is read back from the cache folder, with the in-memory copy gone
    as in a new process: the same arrays, without reading the file with trimesh again; the
    file rewritten (one byte of its header changed) is read and reduced anew."""
    from robobasis.core.replay import meshes

    shipped = next(p.mesh.key.split("@")[0] for p in visual_parts(ur5_model) if p.mesh)
    copy = tmp_path / Path(shipped).name
    copy.write_bytes(Path(shipped).read_bytes())
    first = meshes.load_mesh(str(copy))
    meshes.load_mesh.cache_clear()

    def read_again(path: str, scale: tuple[float, float, float]) -> str:
        raise AssertionError("read again")

    monkeypatch.setattr(meshes, "_read_and_reduce", read_again)
    again = meshes.load_mesh(str(copy))
    assert again.key == first.key
    for ours, theirs in ((again.vertices, first.vertices), (again.faces, first.faces)):
        assert ours.dtype == theirs.dtype
        np.testing.assert_array_equal(ours, theirs)
    assert again.colors is not None and first.colors is not None
    np.testing.assert_array_equal(again.colors, first.colors)
    content = bytearray(copy.read_bytes())
    content[0] ^= 1  # a comment or header byte: the mesh may not even change, the file does
    copy.write_bytes(bytes(content))
    meshes.load_mesh.cache_clear()
    with pytest.raises(AssertionError, match="read again"):
        meshes.load_mesh(str(copy))
