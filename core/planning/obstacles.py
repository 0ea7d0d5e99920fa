"""The world as obstacles: its objects, the floor a robot stands on, and the other robots."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import se3_from_pose
from robobasis.core.planning.collision import Obstacle
from robobasis.core.planning.geometry import RobotGeometry
from robobasis.schemas.world import World, WorldObject

FLOOR_SIZE = 20.0
"""Side of the floor slab (m): far beyond any arm's reach."""
FLOOR_THICKNESS = 1.0


def object_shape(obj: WorldObject) -> coal.CollisionGeometry:
    """The coal shape of a world object (its size already checked against its shape)."""
    if obj.shape == "box":
        return coal.Box(*obj.size)
    if obj.shape == "sphere":
        return coal.Sphere(obj.size[0])
    return coal.Cylinder(obj.size[0], obj.size[1])  # radius, length along its z axis


def world_obstacles(world: World) -> list[Obstacle]:
    """Every object of the world, by its name."""
    return [
        Obstacle(name, object_shape(obj), se3_from_pose(obj.pose))
        for name, obj in sorted(world.objects.items())
    ]


def floor(height: float) -> Obstacle:
    """The floor: a slab whose top face is at z = height (world)."""
    centre = np.array([0.0, 0.0, height - FLOOR_THICKNESS / 2])
    return Obstacle(
        "floor", coal.Box(FLOOR_SIZE, FLOOR_SIZE, FLOOR_THICKNESS), pin.SE3(np.eye(3), centre)
    )


def support_height(geometry: RobotGeometry, world_T_base: pin.SE3) -> float:
    """Where a robot stands: the lowest point of its fixed shapes (its base, a pedestal) in
    the world, or its base frame's height when it has none."""
    model = geometry.model
    world_T_root = world_T_base * model.root_T_base.inverse()
    lows = []
    for obj in geometry.geometry.geometryObjects:
        if obj.parentJoint != 0:
            continue
        obj.geometry.computeLocalAABB()
        placement = world_T_root * obj.placement
        lows.append(_lowest_point(obj.geometry, placement))
    return min(lows) if lows else float(world_T_base.translation[2])


def _lowest_point(shape: coal.CollisionGeometry, placement: pin.SE3) -> float:
    if isinstance(shape, coal.ConvexBase):
        return float(min(placement.act(np.asarray(p))[2] for p in shape.points()))
    lo, hi = np.asarray(shape.aabb_local.min_), np.asarray(shape.aabb_local.max_)
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    return float(min(placement.act(c)[2] for c in corners))


def robot_obstacles(
    name: str, geometry: RobotGeometry, world_T_base: pin.SE3, joints: ArrayLike
) -> list[Obstacle]:
    """Another robot's shapes where it stands, named NAME.LINK: hulls, with their exact
    meshes to confirm a contact on."""
    model = geometry.model
    data = model.pin_model.createData()
    geom_data = geometry.geometry.createData()
    pin.forwardKinematics(model.pin_model, data, np.asarray(joints, dtype=float))
    pin.updateGeometryPlacements(model.pin_model, data, geometry.geometry, geom_data)
    world_T_root = world_T_base * model.root_T_base.inverse()
    return [
        Obstacle(
            f"{name}.{shape.link}",
            obj.geometry,
            world_T_root * geom_data.oMg[k],
            geometry.meshes.get(k),
        )
        for k, (shape, obj) in enumerate(
            zip(geometry.shapes, geometry.geometry.geometryObjects, strict=True)
        )
    ]


__all__ = ["floor", "object_shape", "robot_obstacles", "support_height", "world_obstacles"]
