"""The scene of a run as MeshCat viewer commands: robots, objects, camera, paths, targets.

The commands are MeshCat's own (set_object with three.js JSON objects, set_transform,
set_animation), as plain dicts whose arrays are numpy arrays: the replay file packs them
into one page, the live view sends them to a MeshCat server. Paths in the viewer's tree:

    /robobasis/robots/NAME/jK/PART   a robot's visual parts on its joint K (j0: fixed)
    /robobasis/objects/NAME          world and scene objects (the table among them)
    /robobasis/camera                the cell's camera and its field of view
    /robobasis/paths/...             tool paths, commanded (blue) and executed (orange)
    /robobasis/targets/...           each step's target (green: succeeded, red: not)
    /robobasis/collisions/...        a refused step's touching parts, red, during the step

Frames: the viewer's world is robobasis's world frame (z up), metres.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Iterable
from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import FloatArray, se3_from_pose
from robobasis.core.perception.camera import KINECT, look_at
from robobasis.core.planning.obstacles import support_height
from robobasis.core.replay.meshes import VisualPart, joint_placements, visual_parts
from robobasis.core.replay.recording import RecordedStep, Recording, world_T_root
from robobasis.schemas.colors import COLORS, SceneColor
from robobasis.schemas.world import WorldObject

Command = dict[str, Any]
ROOT = "/robobasis"
COMMANDED_RGB = (0.12, 0.47, 0.71)
EXECUTED_RGB = (1.0, 0.5, 0.05)
REFUSED_RGB = (0.85, 0.1, 0.1)
SUCCEEDED_RGB = (0.1, 0.65, 0.2)
VIEW_FROM = np.array([0.45, -1.0, 0.75]) / np.linalg.norm([0.45, -1.0, 0.75])
"""The direction the viewer's camera starts in, from the middle of the robots (world)."""
FLOOR_MARGIN = 0.8
"""How far (m) the floor plate reaches past the outermost robot or object."""
FLOOR_RGB = (0.78, 0.78, 0.76)
CAMERA_RANGE = 1.0
"""How far (m) the drawn field of view reaches from the camera."""
TYPED_ARRAYS: dict[str, tuple[str, int]] = {
    "float32": ("Float32Array", 0x17),
    "uint32": ("Uint32Array", 0x16),
}
"""numpy dtype -> the three.js typed array and MeshCat's msgpack extension code for it."""
_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
"""three.js cylinders run along y; URDF and coal cylinders along z."""


def robot_path(name: str, joint: int) -> str:
    return f"{ROOT}/robots/{name}/j{joint}"


def scene_commands(recording: Recording) -> list[Command]:
    """Everything but the motion: the viewer's camera, robots where they start, objects,
    the cell's camera, tool paths, targets, collisions."""
    return [
        *view_commands(recording),
        *static_commands(recording),
        *path_commands(recording),
        *target_commands(recording.steps),
        *collision_commands(recording),
    ]


def static_commands(recording: Recording, only_object: str | None = None) -> list[Command]:
    """The floor, the robots where they start, the objects where they are last, the cell's
    camera; only_object: just that object's command."""
    if only_object is not None:
        obj = recording.objects[only_object][-1][1]
        path = f"{ROOT}/objects/{only_object}"
        return [_set_object(path, object_json(obj)), _transform(path, _pose_matrix(obj))]
    commands: list[Command] = [
        {"type": "set_property", "path": "/Grid", "property": "visible", "value": False},
        _set_object(f"{ROOT}/floor", floor_json(recording)),
    ]
    for name, recorded in recording.robots.items():
        commands += robot_commands(name, recorded.robot)
        commands += pose_commands(name, recorded.robot, recorded.initial)
    for name in recording.objects:
        commands += static_commands(recording, only_object=name)
    if recording.camera is not None:
        eye, target = np.array(recording.camera.eye), np.array(recording.camera.target)
        commands.append(_set_object(f"{ROOT}/camera", camera_json(look_at(eye, target))))
    return commands


def view_commands(recording: Recording) -> list[Command]:
    """Aim the viewer's camera at the middle of the robots, from VIEW_FROM."""
    bases = np.array([r.robot.world_T_base.translation for r in recording.robots.values()])
    middle = bases.mean(axis=0) if len(bases) else np.zeros(3)
    spread = float(np.max(np.linalg.norm(bases - middle, axis=1))) if len(bases) else 0.0
    matrix = np.eye(4)
    matrix[:3, 3] = middle + np.array([0.2, 0.0, 0.3])
    x, y, z = VIEW_FROM * (1.3 + 1.3 * spread)
    return [
        _transform("/Cameras/default", matrix),
        {
            "type": "set_property",
            "path": "/Cameras/default/rotated/<object>",
            "property": "position",
            "value": [float(x), float(z), float(-y)],  # the camera's node is turned to y up
        },
    ]


def robot_commands(name: str, robot: Robot) -> list[Command]:
    """A robot's visual parts on its joints' nodes, the robot's node at its base's place."""
    commands = [_transform(f"{ROOT}/robots/{name}", world_T_root(robot).homogeneous)]
    for part in visual_parts(robot.model):
        path = f"{robot_path(name, part.joint)}/{part.name}"
        commands.append(_set_object(path, part_json(part)))
    return commands


def pose_commands(name: str, robot: Robot, q: FloatArray) -> list[Command]:
    """Put a robot's joint nodes where joints q put them (the live view's update)."""
    placements = joint_placements(robot.model, q)
    return [
        _transform(robot_path(name, j), placements[j].homogeneous) for j in moving_joints(robot)
    ]


def moving_joints(robot: Robot) -> list[int]:
    """The model joints that carry a visual part."""
    return sorted({p.joint for p in visual_parts(robot.model) if p.joint != 0})


# three.js objects -------------------------------------------------------------------------


def part_json(
    part: VisualPart,
    rgba: Iterable[float] | None = None,
    opacity: float = 1.0,
    on_top: bool = False,
) -> Any:
    """A visual part as a three.js object (rgba: paint it so, instead of its own colors;
    on_top: drawn over everything, as a collision's links are, inside the robot's own)."""
    paint = tuple(rgba) if rgba is not None else part.rgba
    matrix = part.placement
    geometry: dict[str, Any]
    if part.kind == "mesh":
        assert part.mesh is not None
        attributes: dict[str, Any] = {"position": _attribute(part.mesh.vertices)}
        own_colors = paint is None and part.mesh.colors is not None
        if paint is None and part.mesh.colors is not None:
            attributes["color"] = _attribute(part.mesh.colors)
        geometry = {
            "type": "BufferGeometry",
            "data": {"attributes": attributes, "index": _attribute(part.mesh.faces, 1)},
        }
        return _mesh_json(
            geometry, paint or (1.0, 1.0, 1.0, 1.0), matrix, opacity, own_colors, on_top
        )
    if part.kind == "box":
        x, y, z = part.size
        geometry = {"type": "BoxGeometry", "width": x, "height": y, "depth": z}
    elif part.kind == "sphere":
        geometry = {
            "type": "SphereGeometry",
            "radius": part.size[0],
            "widthSegments": 24,
            "heightSegments": 16,
        }
    else:
        radius, length = part.size
        geometry = _cylinder(radius, length)
        matrix = matrix @ _Y_TO_Z
    return _mesh_json(geometry, paint or (0.75, 0.75, 0.78, 1.0), matrix, opacity, False, on_top)


def object_json(
    obj: WorldObject, rgb: Iterable[float] | None = None, opacity: float = 1.0, on_top: bool = False
) -> Any:
    """A world object's shape, in its own frame (its pose is its node's transform)."""
    color = tuple(rgb) if rgb is not None else _scene_rgb(obj.color)
    if obj.shape == "box":
        x, y, z = obj.size
        geometry: dict[str, Any] = {"type": "BoxGeometry", "width": x, "height": y, "depth": z}
        matrix = np.eye(4)
    elif obj.shape == "sphere":
        geometry = {"type": "SphereGeometry", "radius": obj.size[0], "widthSegments": 24}
        matrix = np.eye(4)
    else:
        geometry, matrix = _cylinder(*obj.size), _Y_TO_Z
    return _mesh_json(geometry, (*color, 1.0), matrix, opacity, False, on_top)


def floor_json(recording: Recording) -> Any:
    """A floor plate under the robots and objects, at the lowest robot's feet (MeshCat's own
    grid, 20 m wide, hides more than it shows at the scale of a cell)."""
    points = [r.robot.world_T_base.translation for r in recording.robots.values()]
    points += [np.array(p[0][1].pose.position) for p in recording.objects.values()]
    if not points:
        points = [np.zeros(3)]
    low, high = np.min(points, axis=0) - FLOOR_MARGIN, np.max(points, axis=0) + FLOOR_MARGIN
    heights = [
        support_height(r.robot.collision_geometry, r.robot.world_T_base)
        for r in recording.robots.values()
    ]
    z = min(heights, default=0.0) - 0.001
    size = high - low
    geometry = {"type": "BoxGeometry", "width": size[0], "height": size[1], "depth": 0.002}
    matrix = np.eye(4)
    matrix[:3, 3] = [(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, z - 0.001]
    return _mesh_json(geometry, (*FLOOR_RGB, 1.0), matrix)


def camera_json(world_T_camera: pin.SE3) -> Any:
    """The camera as a small box and its field of view as lines, in the world frame."""
    k = KINECT
    eye = world_T_camera.translation
    corners = []
    for u, v in ((0, 0), (k.width, 0), (k.width, k.height), (0, k.height)):
        ray = np.array([(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0])
        corners.append(eye + world_T_camera.rotation @ (ray * CAMERA_RANGE))
    segments = []
    for i, corner in enumerate(corners):
        segments += [eye, corner, corner, corners[(i + 1) % 4]]
    return _line_json(np.array(segments), (0.2, 0.2, 0.2), segments=True)


def _mesh_json(
    geometry: dict[str, Any],
    rgba: tuple[float, ...],
    matrix: FloatArray,
    opacity: float = 1.0,
    vertex_colors: bool = False,
    on_top: bool = False,
) -> Any:
    g, m = _uuid(), _uuid()
    alpha = rgba[3] * opacity
    drawn = {"depthTest": False, "depthWrite": False} if on_top else {}
    return {
        "metadata": {"version": 4.5, "type": "Object"},
        "geometries": [{"uuid": g, **geometry}],
        "materials": [
            {
                "uuid": m,
                "type": "MeshLambertMaterial",
                "color": _hex(rgba[:3]),
                "vertexColors": vertex_colors,
                "transparent": alpha < 1.0,
                "opacity": alpha,
                "side": 2,
                **drawn,
            }
        ],
        "object": {
            "uuid": _uuid(),
            "type": "Mesh",
            "geometry": g,
            "material": m,
            "matrix": _column_major(matrix),
            **({"renderOrder": 10} if on_top else {}),
        },
    }


def _line_json(points: FloatArray, rgb: Iterable[float], segments: bool = False) -> Any:
    g, m = _uuid(), _uuid()
    return {
        "metadata": {"version": 4.5, "type": "Object"},
        "geometries": [
            {
                "uuid": g,
                "type": "BufferGeometry",
                "data": {"attributes": {"position": _attribute(points.astype(np.float32))}},
            }
        ],
        "materials": [
            {"uuid": m, "type": "LineBasicMaterial", "color": _hex(tuple(rgb)), "linewidth": 2}
        ],
        "object": {
            "uuid": _uuid(),
            "type": "LineSegments" if segments else "Line",
            "geometry": g,
            "material": m,
            "matrix": _column_major(np.eye(4)),
        },
    }


def _cylinder(radius: float, length: float) -> dict[str, Any]:
    return {
        "type": "CylinderGeometry",
        "radiusTop": radius,
        "radiusBottom": radius,
        "height": length,
        "radialSegments": 24,
    }


def _attribute(array: np.ndarray, item_size: int | None = None) -> dict[str, Any]:
    """A three.js buffer attribute; the array stays numpy until the page is packed."""
    return {
        "itemSize": item_size or int(array.shape[1]),
        "type": TYPED_ARRAYS[str(array.dtype)][0],
        "array": np.ascontiguousarray(array).reshape(-1),
        "normalized": False,
    }


# paths, targets, collisions ---------------------------------------------------------------


def path_commands(recording: Recording, start: int = 0) -> list[Command]:
    """Per motion (from the start-th): the tool's commanded path (blue) and executed path
    (orange), world frame."""
    commands = []
    for k, recorded in enumerate(recording.motions[start:], start=start):
        robot = recording.robots[recorded.robot].robot
        motion = recorded.motion
        executed = [robot.fk_world(q).translation for q in motion.positions]
        times = np.clip(motion.times, 0.0, motion.commanded.duration)
        commanded = [robot.fk_world(motion.commanded.sample(t)).translation for t in times]
        base = f"{ROOT}/paths/{recorded.robot}/{k}"
        commands.append(
            _set_object(f"{base}/commanded", _line_json(np.array(commanded), COMMANDED_RGB))
        )
        commands.append(
            _set_object(f"{base}/executed", _line_json(np.array(executed), EXECUTED_RGB))
        )
    return commands


def target_commands(steps: list[RecordedStep], start: int = 0) -> list[Command]:
    """A small sphere at each step's target (from the start-th step): green when the step
    succeeded, red if not."""
    commands = []
    for k, step in enumerate(steps[start:], start=start):
        if step.target is None:
            continue
        rgb = SUCCEEDED_RGB if step.status == "succeeded" else REFUSED_RGB
        sphere = {"type": "SphereGeometry", "radius": 0.008, "widthSegments": 12}
        matrix = np.eye(4)
        matrix[:3, 3] = step.target
        path = f"{ROOT}/targets/{k}_{_safe(step.label)}"
        commands.append(_set_object(path, _mesh_json(sphere, (*rgb, 1.0), matrix, 0.8)))
    return commands


def collision_commands(recording: Recording, start: int = 0) -> list[Command]:
    """For each step (from the start-th) refused for a collision: the robot's touching link
    where it touches, and what it touches (its own link, an object, another robot's link),
    in red."""
    commands = []
    for k, step in enumerate(recording.steps[start:], start=start):
        if step.collision is None or step.robot not in recording.robots:
            continue
        robot = recording.robots[step.robot].robot
        base = collision_path(k, step)
        commands += _link_ghost(f"{base}/link", robot, step.collision.joints, step.collision.link)
        other = step.collision.other
        if other in recording.objects:
            obj = recording.objects[other][-1][1]
            commands.append(_set_object(f"{base}/other", object_json(obj, REFUSED_RGB, 0.6, True)))
            commands.append(_transform(f"{base}/other", _pose_matrix(obj, inflate=1.02)))
        elif "." in other and other.split(".", 1)[0] in recording.robots:
            name, link = other.split(".", 1)
            neighbour = recording.robots[name].robot
            commands += _link_ghost(f"{base}/other", neighbour, neighbour.standing(), link)
        else:  # another link of the robot itself (the floor has nothing to paint)
            commands += _link_ghost(f"{base}/other", robot, step.collision.joints, other)
    return commands


def _link_ghost(path: str, robot: Robot, q: Iterable[float], link: str) -> list[Command]:
    placements = joint_placements(robot.model, np.asarray(list(q), dtype=float))
    root = world_T_root(robot)
    commands = []
    for part in visual_parts(robot.model):
        if part.link != link:
            continue
        world = (root * placements[part.joint]).homogeneous
        ghost = part._replace(placement=world @ part.placement)
        json = part_json(ghost, (*REFUSED_RGB, 1.0), opacity=0.85, on_top=True)
        commands.append(_set_object(f"{path}/{part.name}", json))
    return commands


# helpers ----------------------------------------------------------------------------------


def _set_object(path: str, obj: Any) -> Command:
    return {"type": "set_object", "path": path, "object": obj}


def _transform(path: str, matrix: FloatArray) -> Command:
    return {"type": "set_transform", "path": path, "matrix": _column_major(matrix)}


def object_pose(obj: WorldObject) -> pin.SE3:
    """A world object's pose in the world."""
    return se3_from_pose(obj.pose)


def _pose_matrix(obj: WorldObject, inflate: float = 1.0) -> FloatArray:
    matrix = np.array(object_pose(obj).homogeneous, dtype=float)
    matrix[:3, :3] *= inflate
    return matrix


def _scene_rgb(color: SceneColor | None) -> tuple[float, float, float]:
    """The simulated scene's paint of a color name (grey when None)."""
    return COLORS[color or "grey"].rgb


def _column_major(matrix: FloatArray) -> list[float]:
    return [round(float(v), 6) for v in np.asarray(matrix, dtype=float).T.reshape(-1)]


def _hex(rgb: Iterable[float]) -> int:
    r, g, b = (min(255, max(0, math.floor(float(c) * 255 + 0.5))) for c in rgb)
    return (r << 16) | (g << 8) | b


def _uuid() -> str:
    return str(uuid.uuid4())


def collision_path(k: int, step: RecordedStep) -> str:
    """Where the k-th step's collision is drawn."""
    return f"{ROOT}/collisions/{k}_{_safe(step.label)}"


def _safe(label: str) -> str:
    """A step label as one viewer path element (no slashes)."""
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in label)


__all__ = [
    "ROOT",
    "Command",
    "camera_json",
    "collision_commands",
    "collision_path",
    "moving_joints",
    "object_json",
    "object_pose",
    "part_json",
    "path_commands",
    "pose_commands",
    "robot_commands",
    "robot_path",
    "scene_commands",
    "static_commands",
    "target_commands",
    "view_commands",
]
