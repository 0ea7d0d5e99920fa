"""A robot's visual geometry for 3-D views: the URDF's <visual> shapes on the model's joints.

The URDF is read with yourdfpy (no meshes loaded by it), each mesh file with trimesh (its
own submeshes and colors, as RViz draws a Collada file), and each part is attached to the
Pinocchio joint that moves its link, as `pin.buildGeomFromUrdf` would (a locked joint's
links ride on the joint before it). Meshes are reduced for the browser: vertices welded
within WELD and each file brought down to about MESH_TRIANGLES triangles by quadric
decimation (fast-simplification), which keeps the outline of the link to a few millimetres;
a file is read and reduced once per process, however many links or robots use it, and the
reduced mesh is kept in the cache folder (core/fileio/cache) for the next process: reading
and reducing Baxter's meshes takes 2.6 s of every replay written.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import io
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core.fileio.cache import cached_text, distribution_versions
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.replay.errors import ReplayError

MESH_TRIANGLES = 2500
"""About how many triangles a mesh file keeps (a UR5 link has 2,000 to 30,000)."""
WELD = 1e-3
"""Vertices closer than this (m) are one, so that decimation is not stopped at seams."""
DEFAULT_RGBA = (0.75, 0.75, 0.78, 1.0)
"""A part with neither a URDF material nor colors of its own."""


class Mesh(NamedTuple):
    """A triangle mesh, in the frame of its file (scaled)."""

    key: str
    """Where it came from (file and scale): parts with one key share one mesh."""
    vertices: np.ndarray
    """float32, n x 3 (m)."""
    faces: np.ndarray
    """uint32, m x 3."""
    colors: np.ndarray | None
    """float32, n x 3 (0-1): the file's own colors per vertex, when it has them."""


class VisualPart(NamedTuple):
    """One visual shape of a robot."""

    name: str
    """LINK or LINK_k (the k-th visual of a link)."""
    link: str
    joint: int
    """The model joint that moves it (0: it is fixed to the root)."""
    placement: FloatArray
    """4 x 4: the shape in its joint's frame."""
    kind: str
    """mesh, box, sphere or cylinder (a cylinder along its z axis, as in URDF)."""
    size: tuple[float, ...]
    """box: x, y, z extents; sphere: radius; cylinder: radius, length; mesh: ()."""
    rgba: tuple[float, float, float, float] | None
    """The URDF material's color; None: the mesh's own colors (or DEFAULT_RGBA)."""
    mesh: Mesh | None


def visual_parts(model: RobotModel) -> list[VisualPart]:
    """The visual shapes of a robot model, attached to its joints."""
    return list(_parts(model))


@functools.lru_cache(maxsize=16)
def _parts(model: RobotModel) -> tuple[VisualPart, ...]:
    import yourdfpy

    try:
        urdf = yourdfpy.URDF.load(
            io.BytesIO(model.urdf_xml.encode()), build_scene_graph=False, load_meshes=False
        )
    except Exception as exc:  # yourdfpy raises what lxml or its own checks raise
        raise ReplayError(f"{model.name}: cannot read the URDF's visuals: {exc}") from exc
    named = {m.name: m for m in urdf.robot.materials if m.name}
    pm = model.pin_model
    parts = []
    for link in urdf.robot.links:
        if not pm.existFrame(link.name):
            continue
        frame = pm.frames[pm.getFrameId(link.name)]
        joint_T_link = frame.placement.homogeneous
        for k, visual in enumerate(link.visuals):
            name = link.name if len(link.visuals) == 1 else f"{link.name}_{k}"
            origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin)
            kind, size, mesh = _shape(visual.geometry, model.name, name)
            if kind == "":
                continue
            parts.append(
                VisualPart(
                    name,
                    link.name,
                    int(frame.parentJoint),
                    joint_T_link @ origin,
                    kind,
                    size,
                    _rgba(visual.material, named),
                    mesh,
                )
            )
    return tuple(parts)


def _shape(geometry: object, robot: str, part: str) -> tuple[str, tuple[float, ...], Mesh | None]:
    box, cylinder = getattr(geometry, "box", None), getattr(geometry, "cylinder", None)
    sphere, mesh = getattr(geometry, "sphere", None), getattr(geometry, "mesh", None)
    if box is not None:
        return "box", tuple(float(v) for v in box.size), None
    if sphere is not None:
        return "sphere", (float(sphere.radius),), None
    if cylinder is not None:
        return "cylinder", (float(cylinder.radius), float(cylinder.length)), None
    if mesh is not None:
        scale = np.ones(3) if mesh.scale is None else np.broadcast_to(mesh.scale, 3)
        path = Path(str(mesh.filename).removeprefix("file://"))
        if not path.is_file():
            raise ReplayError(f"{robot}: the mesh of visual {part}, {path}, does not exist")
        return "mesh", (), load_mesh(str(path), tuple(float(s) for s in scale))
    return "", (), None


def _rgba(material: object, named: dict[str, object]) -> tuple[float, float, float, float] | None:
    if material is None:
        return None
    color = getattr(material, "color", None)
    if color is None and getattr(material, "name", None) in named:
        color = getattr(named[material.name], "color", None)  # type: ignore[attr-defined]
    if color is None:
        return None
    r, g, b, a = (float(v) for v in color.rgba)
    return (r, g, b, a)


MESH_READERS = ("trimesh", "pycollada", "fast-simplification", "numpy")
"""The distributions whose versions can change a reduced mesh (trimesh reads Collada files
with pycollada)."""


@functools.lru_cache(maxsize=256)
def load_mesh(path: str, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> Mesh:
    """A mesh file (STL, OBJ, Collada, ...) as one reduced mesh with its colors per vertex:
    from the cache folder when the same file bytes, scale, code (this module's) and versions
    of MESH_READERS reduced it before."""
    try:
        content = Path(path).read_bytes()
    except OSError as exc:
        raise ReplayError(f"cannot read the mesh {path}: {exc}") from exc
    inputs = [
        hashlib.sha256(content).hexdigest(),
        repr(scale),
        Path(__file__).read_text(encoding="utf-8"),
        *distribution_versions(MESH_READERS),
    ]
    text = cached_text("replay-meshes", inputs, lambda: _read_and_reduce(path, scale))
    arrays = np.load(io.BytesIO(base64.b64decode(text)))
    return Mesh(f"{path}@{scale}", arrays["vertices"], arrays["faces"], arrays["colors"])


def _read_and_reduce(path: str, scale: tuple[float, float, float]) -> str:
    """load_mesh's work, as the text the cache keeps: read the file with trimesh, reduce
    each submesh, and write the vertices, faces and colors as a .npz file in base64."""
    import trimesh

    try:
        loaded: Any = trimesh.load(path, force="scene")
    except Exception as exc:  # trimesh raises many kinds for a file it cannot read
        raise ReplayError(f"cannot read the mesh {path}: {exc}") from exc
    pieces = [g for g in loaded.dump() if len(g.faces)]
    if not pieces:
        raise ReplayError(f"the mesh {path} has no triangles")
    total = sum(len(g.faces) for g in pieces)
    vertices, faces, colors, offset = [], [], [], 0
    for piece in pieces:
        target = max(64, round(MESH_TRIANGLES * len(piece.faces) / total))
        v, f = _reduced(np.asarray(piece.vertices, float), np.asarray(piece.faces), target)
        vertices.append(v * np.asarray(scale))
        faces.append(f + offset)
        colors.append(np.tile(_main_color(piece), (len(v), 1)))
        offset += len(v)
    buffer = io.BytesIO()  # the cache's text: a .npz file in base64
    np.savez(
        buffer,
        vertices=np.vstack(vertices).astype(np.float32),
        faces=np.vstack(faces).astype(np.uint32),
        colors=np.vstack(colors).astype(np.float32),
    )
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _reduced(vertices: FloatArray, faces: np.ndarray, target: int) -> tuple[FloatArray, np.ndarray]:
    """Weld, drop degenerate and repeated triangles, then decimate to about target."""
    keys = np.round(vertices / WELD).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    welded = np.zeros((counts.size, 3))
    np.add.at(welded, inverse, vertices)
    welded /= counts[:, None]
    f = inverse[faces]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    _, first = np.unique(np.sort(f, axis=1), axis=0, return_index=True)
    f = f[np.sort(first)]
    if len(f) <= target:
        return welded, f
    import fast_simplification

    v, f = fast_simplification.simplify(
        welded.astype(np.float32), f.astype(np.int32), target_count=target
    )
    return np.asarray(v, float), np.asarray(f)


def _main_color(piece: object) -> FloatArray:
    """A submesh's color (0-1 RGB): its material's main color, else its face colors' mean."""
    visual = getattr(piece, "visual", None)
    material = getattr(visual, "material", None)
    color = getattr(material, "main_color", None)
    if color is None and getattr(visual, "kind", None) == "face":
        color = np.mean(visual.face_colors, axis=0)  # type: ignore[union-attr]
    if color is None:
        return np.array(DEFAULT_RGBA[:3])
    return np.asarray(np.asarray(color, dtype=float)[:3] / 255.0, dtype=float)


def joint_placements(model: RobotModel, q: FloatArray) -> list[pin.SE3]:
    """Every joint's placement in the model's root frame at q (index 0: the root)."""
    data = _data(model)
    pin.forwardKinematics(model.pin_model, data, np.asarray(q, dtype=float))
    return [pin.SE3(m) for m in data.oMi]


@functools.lru_cache(maxsize=16)
def _data(model: RobotModel) -> pin.Data:
    """A Pinocchio data of the replay's own per model (the animation asks once per key)."""
    return model.pin_model.createData()


__all__ = ["MESH_TRIANGLES", "Mesh", "VisualPart", "joint_placements", "load_mesh", "visual_parts"]
