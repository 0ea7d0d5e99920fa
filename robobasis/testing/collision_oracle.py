"""Collision verdicts checked against pybullet's own query on the same URDF (an independent
implementation: Bullet's GJK on its own convex hulls of the same meshes)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from robobasis.core._pybullet import p, silenced
from robobasis.core.execution.pybullet_world import PybulletWorld, pose_to_pybullet
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import se3_from_pose
from robobasis.core.kinematics.urdf_text import with_negligible_inertials
from robobasis.core.planning.collision import CollisionChecker
from robobasis.core.planning.obstacles import (
    FLOOR_SIZE,
    FLOOR_THICKNESS,
    floor,
    robot_obstacles,
    support_height,
    world_obstacles,
)
from robobasis.schemas.world import World, WorldObject

BULLET_HULL_MARGIN = 0.001
"""Bullet reports closest-point distances this much short per convex hull (its collision
margin; measured as exactly 2.0 mm on pairs of UR5 meshes)."""
BOUNDARY = 1e-4
"""Slack at the padding boundary for two hulls (m)."""
PRIMITIVE_BOUNDARY = 1e-3
"""Slack with a box or cylinder (m): Bullet rounds its corners by the margin."""


class Agreement(NamedTuple):
    """How the self-collision verdicts compared."""

    checked: int
    """Link pairs times configurations compared."""
    agreed: int
    base_hull: int
    """Disagreements where Bullet, taking a fixed link's mesh as its hull, found it closer
    than our exact mesh (the only direction a hull can err in)."""
    worst: tuple[str, str, float] | None
    """A disagreement outside the boundary slack (pair and Bullet's distance), if any."""
    in_contact: int
    """Of the agreements, those where both found the pair within the padding."""


class _Tally:
    """Our verdicts against Bullet's, pair by pair, counted into an Agreement."""

    def __init__(self, padding: float, hulls: set[str]) -> None:
        self.padding = padding
        self.hulls = hulls
        """Names Bullet takes as convex hulls (its margin is added back to its distance)."""
        self.checked = self.agreed = self.base_hull = self.in_contact = 0
        self.worst: tuple[str, str, float] | None = None

    def compare(self, a: str, b: str, points: Any, mine: bool, coarser: bool) -> None:
        """One pair: Bullet's closest points against our verdict; coarser: Bullet takes one
        side as its hull where we check the exact mesh, so only Bullet can find it closer."""
        distance = min((pt[8] for pt in points), default=np.inf)
        distance += BULLET_HULL_MARGIN * sum(name in self.hulls for name in (a, b))
        theirs = distance < self.padding
        self.checked += 1
        if theirs == mine:
            self.agreed += 1
            self.in_contact += mine
        elif theirs and not mine and coarser:
            self.base_hull += 1
        else:
            slack = BOUNDARY if {a, b} <= self.hulls else PRIMITIVE_BOUNDARY
            if abs(distance - self.padding) >= slack and self.worst is None:
                self.worst = (a, b, float(distance))

    def agreement(self) -> Agreement:
        return Agreement(self.checked, self.agreed, self.base_hull, self.worst, self.in_contact)


def self_collision_agreement(robot: Robot, samples: int = 200, seed: int = 3) -> Agreement:
    """Our hull verdicts (within the padding or not) against Bullet's for every checked pair
    of links, on random configurations."""
    checker = robot.collision_checker()
    world = PybulletWorld(robot.model, robot.world_T_base, merge_fixed_links=False)
    try:
        c = world.client
        index = _links(world.body, c)
        geometry = robot.collision_geometry
        meshes = {geometry.shapes[k].link for k in geometry.meshes}
        fixed = {s.link for s in geometry.shapes if s.joint == 0}
        pairs = [(a, b) for a, b in checker.checked_pairs() if a in index and b in index]
        rng = np.random.default_rng(seed)
        tally = _Tally(checker.padding, meshes)
        for _ in range(samples):
            q = robot.model.random_configuration(rng)
            world.set_joints(q)
            ours = {frozenset(contact) for contact in checker.hull_contacts(q)}
            for a, b in pairs:
                points = p.getClosestPoints(
                    world.body, world.body, 0.02, index[a], index[b], physicsClientId=c
                )
                mine = frozenset((a, b)) in ours
                tally.compare(a, b, points, mine, coarser=bool({a, b} & fixed))
        return tally.agreement()
    finally:
        world.close()


def _primitive(obj: WorldObject, client: int) -> int:
    if obj.shape == "box":
        kind = {"shapeType": p.GEOM_BOX, "halfExtents": [s / 2 for s in obj.size]}
    elif obj.shape == "sphere":
        kind = {"shapeType": p.GEOM_SPHERE, "radius": obj.size[0]}
    else:
        kind = {"shapeType": p.GEOM_CYLINDER, "radius": obj.size[0], "height": obj.size[1]}
    shape = p.createCollisionShape(**kind, physicsClientId=client)
    position, orientation = pose_to_pybullet(se3_from_pose(obj.pose))
    return int(p.createMultiBody(0, shape, -1, position, orientation, physicsClientId=client))


def _links(body: int, client: int) -> dict[str, int]:
    return {
        p.getJointInfo(body, i, physicsClientId=client)[12].decode(): i
        for i in range(p.getNumJoints(body, physicsClientId=client))
    }


def obstacle_agreement(
    robot: Robot,
    world: World,
    other: Robot,
    other_joints: ArrayLike,
    samples: int = 200,
    seed: int = 5,
) -> Agreement:
    """Our hull verdicts for the robot's links against the world's objects, the floor and
    another robot standing at other_joints (within the padding or not), against Bullet's
    closest points between the same bodies, on random configurations. base_hull counts
    where Bullet, taking a mesh of the other robot that we check exactly as its hull, found
    it closer."""
    obstacles = world_obstacles(world)
    height = support_height(robot.collision_geometry, robot.world_T_base)
    obstacles.append(floor(height))
    obstacles += robot_obstacles(
        other.name, other.collision_geometry, other.world_T_base, other_joints
    )
    checker = CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        obstacles,
        padding=robot.config.collision.padding,
        allowed=set(),
        self_collision=False,
    )
    sim = PybulletWorld(robot.model, robot.world_T_base, merge_fixed_links=False)
    try:
        c = sim.client
        bodies = {name: (_primitive(obj, c), -1) for name, obj in world.objects.items()}
        slab = p.createCollisionShape(
            p.GEOM_BOX,
            halfExtents=[FLOOR_SIZE / 2, FLOOR_SIZE / 2, FLOOR_THICKNESS / 2],
            physicsClientId=c,
        )
        floor_body = p.createMultiBody(
            0, slab, -1, [0, 0, height - FLOOR_THICKNESS / 2], physicsClientId=c
        )
        bodies["floor"] = (floor_body, -1)
        body, links = _load_other(sim, other, other_joints)
        for link, index in links.items():
            bodies[f"{other.name}.{link}"] = (body, index)
        own = _links(sim.body, c)
        geometry, other_geometry = robot.collision_geometry, other.collision_geometry
        hulls = {s.link for k, s in enumerate(geometry.shapes) if k in geometry.meshes}
        hulls |= {f"{other.name}.{other_geometry.shapes[k].link}" for k in other_geometry.meshes}
        exact = {
            f"{other.name}.{s.link}"
            for k, s in enumerate(other_geometry.shapes)
            if k not in other_geometry.meshes and s.joint == 0
        }
        pairs = sorted({(a, b) for a, b in checker.checked_pairs() if a in own})
        rng = np.random.default_rng(seed)
        tally = _Tally(checker.padding, hulls)
        for _ in range(samples):
            q = robot.model.random_configuration(rng)
            sim.set_joints(q)
            ours = {tuple(contact) for contact in checker.hull_contacts(q)}
            for a, b in pairs:
                body_b, link_b = bodies[b]
                points = p.getClosestPoints(
                    sim.body, body_b, 0.02, own[a], link_b, physicsClientId=c
                )
                tally.compare(a, b, points, (a, b) in ours, coarser=b in exact)
        return tally.agreement()
    finally:
        sim.close()


def link_distance(
    robot: Robot,
    joints: ArrayLike,
    link: str,
    other: Robot,
    other_joints: ArrayLike,
    other_link: str,
) -> float:
    """Bullet's closest distance (m, its hull margins added back) between a link of the
    robot at joints and a link of another robot at other_joints, each at its place in the
    world; 1 m or more is reported as 1.0."""
    sim = PybulletWorld(robot.model, robot.world_T_base, merge_fixed_links=False)
    try:
        sim.set_joints(np.asarray(joints, dtype=float))
        body, links = _load_other(sim, other, other_joints)
        points = p.getClosestPoints(
            sim.body, body, 1.0, _links(sim.body, sim.client)[link], links[other_link],
            physicsClientId=sim.client,
        )  # fmt: skip
        if not points:
            return 1.0
        return min(float(point[8]) for point in points) + 2 * BULLET_HULL_MARGIN
    finally:
        sim.close()


def _load_other(sim: PybulletWorld, other: Robot, joints: ArrayLike) -> tuple[int, dict[str, int]]:
    """Another robot's URDF in sim's client at its place and joints: its body and its links'
    indices by name (the root link -1)."""
    c = sim.client
    urdf = Path(sim._folder.name) / f"{other.name}.urdf"
    urdf.write_text(with_negligible_inertials(other.model.urdf_xml))
    position, orientation = pose_to_pybullet(other.world_T_base * other.model.root_T_base.inverse())
    with silenced():
        body = p.loadURDF(str(urdf), position, orientation, useFixedBase=True, physicsClientId=c)
    indices = {
        p.getJointInfo(body, i, physicsClientId=c)[1].decode(): i
        for i in range(p.getNumJoints(body, physicsClientId=c))
    }
    standing = {
        **dict(zip(other.model.joint_names, np.asarray(joints, float), strict=True)),
        **other.model.locked_joints,
    }
    for name, value in standing.items():
        p.resetJointState(body, indices[name], float(value), physicsClientId=c)
    return int(body), {**_links(body, c), _root_link(other): -1}


def _root_link(robot: Robot) -> str:
    """The URDF's root link (pybullet's link index -1): the one no joint has as its child."""
    root = ET.fromstring(robot.model.urdf_xml)
    children = {str(child.get("link")) for child in root.iter("child")}
    return next(
        str(link.get("name")) for link in root.iter("link") if link.get("name") not in children
    )


__all__ = [
    "BULLET_HULL_MARGIN",
    "Agreement",
    "link_distance",
    "obstacle_agreement",
    "self_collision_agreement",
]
