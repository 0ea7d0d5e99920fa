"""Collision verdicts checked against pybullet's own query on the same URDF (an independent
implementation: Bullet's GJK on its own convex hulls of the same meshes)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from robobasis.core._pybullet import p
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.framework.robot import Robot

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


def self_collision_agreement(robot: Robot, samples: int = 200, seed: int = 3) -> Agreement:
    """Our hull verdicts (within the padding or not) against Bullet's for every checked pair
    of links, on random configurations."""
    checker = robot.collision_checker()
    world = PybulletWorld(robot.model, robot.world_T_base)
    try:
        c = world.client
        index = {
            p.getJointInfo(world.body, i, physicsClientId=c)[12].decode(): i
            for i in range(p.getNumJoints(world.body, physicsClientId=c))
        }
        geometry = robot.collision_geometry
        meshes = {geometry.shapes[k].link for k in geometry.meshes}
        fixed = {s.link for s in geometry.shapes if s.joint == 0}
        pairs = [(a, b) for a, b in checker.checked_pairs() if a in index and b in index]
        rng = np.random.default_rng(seed)
        checked = agreed = base_hull = 0
        worst = None
        for _ in range(samples):
            q = robot.model.random_configuration(rng)
            world.set_joints(q)
            ours = {frozenset(contact) for contact in checker.hull_contacts(q)}
            for a, b in pairs:
                points = p.getClosestPoints(
                    world.body, world.body, 0.02, index[a], index[b], physicsClientId=c
                )
                hulls = sum(link in meshes for link in (a, b))
                distance = (
                    min((pt[8] for pt in points), default=np.inf) + BULLET_HULL_MARGIN * hulls
                )
                theirs, mine = distance < checker.padding, frozenset((a, b)) in ours
                checked += 1
                if theirs == mine:
                    agreed += 1
                elif theirs and not mine and {a, b} & fixed:
                    base_hull += 1
                else:
                    slack = BOUNDARY if {a, b} <= meshes else PRIMITIVE_BOUNDARY
                    if abs(distance - checker.padding) >= slack and worst is None:
                        worst = (a, b, float(distance))
        return Agreement(checked, agreed, base_hull, worst)
    finally:
        world.close()


__all__ = ["BULLET_HULL_MARGIN", "Agreement", "self_collision_agreement"]
