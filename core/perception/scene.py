"""Scene objects in a pybullet simulation: colored cubes, spheres, cylinders and a table."""

from __future__ import annotations

from robobasis.core._pybullet import p
from robobasis.core.kinematics.frames import se3_from_pose
from robobasis.schemas.colors import COLORS
from robobasis.schemas.world import SceneColor, WorldObject


def rgba(color: SceneColor | None) -> list[float]:
    """RGBA of a color name (grey when None); WorldObject has already checked the name."""
    return [*COLORS[color or "grey"].rgb, 1.0]


def add_object(client: int, obj: WorldObject) -> int:
    """A static body for the object (mass 0: it stays where the world says)."""
    pose = se3_from_pose(obj.pose)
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

    pose = se3_from_pose(obj.pose)
    p.resetBasePositionAndOrientation(
        body,
        pose.translation.tolist(),
        matrix_to_quaternion_xyzw(pose.rotation).tolist(),
        physicsClientId=client,
    )
