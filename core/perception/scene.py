"""Scene objects in a pybullet simulation: colored cubes, spheres, cylinders and a table."""

from __future__ import annotations

import pybullet as p
from robobasis.core.kinematics.frames import se3_of
from robobasis.schemas.world import SceneColor, WorldObject

COLORS: dict[SceneColor, tuple[float, float, float]] = {
    "red": (0.85, 0.08, 0.08),
    "green": (0.1, 0.75, 0.15),
    "blue": (0.1, 0.2, 0.85),
    "yellow": (0.9, 0.85, 0.1),
    "orange": (0.95, 0.5, 0.05),
    "cyan": (0.1, 0.8, 0.85),
    "magenta": (0.8, 0.1, 0.75),
    "grey": (0.55, 0.55, 0.55),
    "white": (0.92, 0.92, 0.92),
    "brown": (0.45, 0.3, 0.15),
}


def rgba(color: SceneColor | None) -> list[float]:
    """RGBA of a color name (grey when None); WorldObject has already checked the name."""
    return [*COLORS[color or "grey"], 1.0]


def add_object(client: int, obj: WorldObject) -> int:
    """A static body for the object (mass 0: it stays where the world says)."""
    pose = se3_of(obj.pose)
    color = rgba(obj.color)
    if obj.shape == "box":
        half = [s / 2 for s in obj.size]
        visual = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=color, physicsClientId=client
        )
        collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    elif obj.shape == "sphere":
        radius = obj.size[0]
        visual = p.createVisualShape(
            p.GEOM_SPHERE, radius=radius, rgbaColor=color, physicsClientId=client
        )
        collision = p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=client)
    else:
        radius, length = obj.size[0], obj.size[1]
        visual = p.createVisualShape(
            p.GEOM_CYLINDER, radius=radius, length=length, rgbaColor=color, physicsClientId=client
        )
        collision = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=radius, height=length, physicsClientId=client
        )
    from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw

    return int(
        p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=collision,
            baseVisualShapeIndex=visual,
            basePosition=pose.translation.tolist(),
            baseOrientation=matrix_to_quaternion_xyzw(pose.rotation).tolist(),
            physicsClientId=client,
        )
    )


def move_object(client: int, body: int, obj: WorldObject) -> None:
    """Put an existing object body at the object's pose."""
    from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw

    pose = se3_of(obj.pose)
    p.resetBasePositionAndOrientation(
        body,
        pose.translation.tolist(),
        matrix_to_quaternion_xyzw(pose.rotation).tolist(),
        physicsClientId=client,
    )
