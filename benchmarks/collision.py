"""`robobasis bench collision`: configuration checks against pybullet's own query, guaranteed
path checks, and planning around obstacles.

Per robot (ur5, baxter): microseconds per configuration check of self + a world of 10 boxes
+ a second robot (the HP3JC where it stands), over random free-ish configurations, with
pybullet's collision query (performCollisionDetection + getContactPoints on the same bodies,
same configurations) timed in the same run; the time to check a 1000-waypoint joint path with
the sampling guarantee; and planning (avoid: plan) on fixed scenes: a box between start and
goal, a wall with a window, a shelf, the HP3JC's arm reaching into the space between them. Targets
live in the issue, not in tests.
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p, silenced
from robobasis.core.execution.pybullet_world import PybulletWorld, pose_to_pybullet
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import pose_from_se3, se3_from_pose
from robobasis.core.planning.collision import CollisionChecker
from robobasis.core.planning.goals import nearest_free_solution
from robobasis.core.planning.obstacles import robot_obstacles, world_obstacles
from robobasis.core.planning.planner import plan_joint_path
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World, WorldObject

from .ik import machine

ROBOTS = ("ur5", "baxter")
DOWN = pin.SE3(pin.Quaternion(0.0, 1.0, 0.0, 0.0).matrix(), np.zeros(3))


def _boxes(robot: Robot, rng: np.random.Generator, n: int = 10) -> World:
    """n 4 cm boxes scattered 0.4-0.7 m from the robot's base, above its floor."""
    objects = {}
    for k in range(n):
        r, a = rng.uniform(0.4, 0.7), rng.uniform(-np.pi, np.pi)
        local = np.array([r * np.cos(a), r * np.sin(a), rng.uniform(0.05, 0.5)])
        centre = robot.world_T_base.act(local)
        objects[f"box{k}"] = WorldObject(pose=Pose(position=tuple(centre)), size=(0.04,) * 3)
    return World(objects=objects)


def _checker(robot: Robot, world: World, other: Robot) -> CollisionChecker:
    obstacles = world_obstacles(world) + robot_obstacles(
        other.name, other.collision_geometry, other.world_T_base, other.home
    )
    return CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        obstacles,
        allowed=robot.collision_checker().allowed,
    )


def _pybullet_query_us(robot: Robot, world: World, other: Robot, qs: list[Any]) -> float:
    sim = PybulletWorld(robot.model, robot.world_T_base)
    try:
        c = sim.client
        for obj in world.objects.values():
            shape = p.createCollisionShape(
                p.GEOM_BOX, halfExtents=[s / 2 for s in obj.size], physicsClientId=c
            )
            position, orientation = pose_to_pybullet(se3_from_pose(obj.pose))
            p.createMultiBody(0, shape, -1, position, orientation, physicsClientId=c)
        urdf = sim._folder.name + "/other.urdf"
        with open(urdf, "w") as f:
            f.write(other.model.urdf_xml)
        position, orientation = pose_to_pybullet(
            other.world_T_base * other.model.root_T_base.inverse()
        )
        with silenced():
            p.loadURDF(urdf, position, orientation, useFixedBase=True, physicsClientId=c)
        started = time.perf_counter()
        for q in qs:
            sim.set_joints(q)
            p.performCollisionDetection(physicsClientId=c)
            p.getContactPoints(bodyA=sim.body, physicsClientId=c)
        return (time.perf_counter() - started) / len(qs) * 1e6
    finally:
        sim.close()


def _check_times(robot: Robot, other: Robot, rng: np.random.Generator) -> dict[str, Any]:
    world = _boxes(robot, rng)
    checker = _checker(robot, world, other)
    qs = [robot.home + rng.normal(scale=0.5, size=robot.dof) for _ in range(300)]
    qs = [np.clip(q, robot.model.limits.lower, robot.model.limits.upper) for q in qs]
    times = []
    for q in qs:
        t0 = time.perf_counter()
        checker.contact(q)
        times.append(time.perf_counter() - t0)
    free = sum(checker.contact(q) is None for q in qs)
    path = _free_path(robot, checker, rng)
    t0 = time.perf_counter()
    collides = checker.path_collision(path) is not None
    path_ms = (time.perf_counter() - t0) * 1e3
    return {
        "pairs": checker.pairs,
        "configurations": len(qs),
        "free": free,
        "check_median_us": float(np.median(times) * 1e6),
        "check_p95_us": float(np.percentile(times, 95) * 1e6),
        "pybullet_query_us": _pybullet_query_us(robot, world, other, qs),
        "path_1000_waypoints_ms": path_ms,
        "path_collides": collides,
        "path_span_rad": float(np.abs(path[-1] - path[0]).max()),
        "path_samples": len(checker.densified(path)),
    }


ENDPOINTS = {
    "ur5": (np.array([0.45, -0.15, 0.15]), np.array([0.45, 0.15, 0.15])),
    "baxter": (np.array([0.65, -0.55, 0.05]), np.array([0.65, -0.25, 0.05])),
}
"""Start and goal tool positions of the box, wall and shared-workspace scenes (base frame,
tool down); the shelf's are placed from them."""
REACHING_IN = {
    "ur5": ENDPOINTS["ur5"],
    "baxter": (np.array([0.87, -0.2, 0.05]), np.array([0.63, -0.2, 0.05])),
}
"""Start and goal of the shared-workspace scene (base frame, tool down): Baxter's are 12 cm
either side of the HP3JC's approach, world (0.4, -+0.12, 0.15); its box scene's start lies
11 cm from the HP3JC's base, under the arm that reaches in."""
FORWARD = pin.SE3(pin.utils.rpyToMatrix(0.0, np.pi / 2, 0.0), np.zeros(3))
"""The tool pointing along the base's x axis (into the shelf)."""


class Scene(NamedTuple):
    """A planning problem: obstacles (base frame: centre, size of a box) and the start and
    goal tool poses. Each is laid out so that the start's and the goal's own IK solutions
    (the goal's from the start's) are free and the straight joint step between them is
    not: the planner has to find the way around, not another arm configuration."""

    boxes: dict[str, tuple[Any, tuple[float, float, float]]]
    start: pin.SE3
    goal: pin.SE3


def _free_path(robot: Robot, checker: CollisionChecker, rng: np.random.Generator) -> Any:
    """A 1000-waypoint straight joint path from home that the checker passes whole (so the
    time is that of checking all of it), as long as one is found."""
    for span in (0.6, 0.4, 0.3, 0.2, 0.1):
        for _ in range(20):
            end = robot.home + rng.uniform(-span, span, size=robot.dof)
            path = np.linspace(robot.home, end, 1000)
            if checker.path_collision(path) is None:
                return path
    return np.linspace(robot.home, robot.home + 0.05, 1000)


def _scenes(robot: Robot) -> dict[str, Scene]:
    """The box between start and goal (8 x 8 x 20 cm, its top 5 cm above the tool); a wall
    between them with a window 25 cm tall over a 5 cm sill, reaching 35 cm beyond the tool
    and 5 cm short of it; a shelf in front (two boards 40 cm apart and a back), from above
    its top board to 20 cm over its bottom one, the tool pointing in."""
    a, b = ENDPOINTS[robot.name]
    mid = (a + b) / 2
    down_a, down_b = pin.SE3(DOWN.rotation, a), pin.SE3(DOWN.rotation, b)
    wall = mid + np.array([0.15, 0.0, 0.0])
    front, bottom = a[0] + 0.15, a[2] - 0.1
    shelf = np.array([front + 0.15, mid[1], bottom])
    return {
        "box between": Scene(
            {"box": (mid + np.array([0, 0, -0.05]), (0.08, 0.08, 0.2))}, down_a, down_b
        ),
        "wall with a window": Scene(
            {
                "sill": (wall + np.array([0, 0, -0.05]), (0.4, 0.02, 0.2)),
                "lintel": (wall + np.array([0, 0, 0.45]), (0.4, 0.02, 0.3)),
            },
            down_a,
            down_b,
        ),
        "shelf": Scene(
            {
                "shelf_bottom": (shelf, (0.3, 0.5, 0.02)),
                "shelf_top": (shelf + np.array([0, 0, 0.4]), (0.3, 0.5, 0.02)),
                "shelf_back": (shelf + np.array([0.16, 0, 0.2]), (0.02, 0.5, 0.42)),
            },
            pin.SE3(FORWARD.rotation, np.array([front - 0.1, mid[1], bottom + 0.55])),
            pin.SE3(FORWARD.rotation, np.array([front + 0.1, mid[1], bottom + 0.2])),
        ),
    }


def _placed(robot: Robot, scene: Scene) -> World:
    """The scene's boxes, given in the base frame, placed in the world."""
    return World(
        objects={
            name: WorldObject(
                pose=pose_from_se3(robot.world_T_base * pin.SE3(np.eye(3), np.asarray(centre))),
                size=size,
            )
            for name, (centre, size) in scene.boxes.items()
        }
    )


def _free_ik(robot: Robot, checker: CollisionChecker, target: pin.SE3, near: Any) -> Any:
    """The collision-free IK solution of the pose (base frame) nearest `near` (from near
    and 30 random seeds), as a reach's goal is chosen."""
    rng = np.random.default_rng(1)
    seeds = [near, *(robot.model.random_configuration(rng) for _ in range(30))]
    return nearest_free_solution(
        checker, lambda seed: robot.ik.solve_pose(target, seed, posture=seed), near, seeds
    )


def _reaching_in(robot: Robot, other: Robot, a: Any, b: Any) -> CollisionChecker | None:
    """robot's checker with the other robot's arm as the obstacle: its tool 10 cm above the
    middle of the start and goal (the shared workspace), or None when it cannot reach there."""
    middle = robot.world_T_base.act((a + b) / 2 + np.array([0.0, 0.0, 0.1]))
    target = other.world_T_base.actInv(pin.SE3(DOWN.rotation, middle))
    rng = np.random.default_rng(2)
    for seed in [other.home, *(other.model.random_configuration(rng) for _ in range(8))]:
        result = other.ik.solve_pose(target, seed, posture=seed)
        if result.success:
            break
    else:
        return None
    checker = robot.collision_checker()
    arm = robot_obstacles(other.name, other.collision_geometry, other.world_T_base, result.joints)
    return CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        checker.obstacles + arm,
        padding=checker.padding,
        allowed=checker.allowed,
        mounted=checker.mounted,
    )


def _planning(robot: Robot, other: Robot, tries: int = 10) -> dict[str, Any]:
    out: dict[str, Any] = {}
    scenes = {
        name: (robot.collision_checker(_placed(robot, scene)), scene.start, scene.goal)
        for name, scene in _scenes(robot).items()
    }
    a, b = REACHING_IN[robot.name]
    shared = _reaching_in(robot, other, a, b)
    if shared is None:
        out[f"{other.name} reaching in"] = {"error": f"{other.name} cannot reach between"}
    else:
        scenes[f"{other.name} reaching in"] = (
            shared,
            pin.SE3(DOWN.rotation, a),
            pin.SE3(DOWN.rotation, b),
        )
    for name, (checker, start, goal) in scenes.items():
        qa = _free_ik(robot, checker, start, robot.home)
        qb = None if qa is None else _free_ik(robot, checker, goal, qa)
        if qa is None or qb is None:
            out[name] = {"error": "no collision-free start or goal"}
            continue
        times, lengths, solved = [], [], 0
        for _ in range(tries):
            t0 = time.perf_counter()
            path = plan_joint_path(checker, qa, qb)
            times.append(time.perf_counter() - t0)
            if path is not None:
                solved += 1
                lengths.append(float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
        out[name] = {
            "direct_path_collides": checker.path_collision(np.array([qa, qb])) is not None,
            "goal_span_rad": float(np.abs(qb - qa).max()),
            "success_rate": solved / tries,
            "median_ms": float(np.median(times) * 1e3),
            "p95_ms": float(np.percentile(times, 95) * 1e3),
            "path_length_rad": float(np.median(lengths)) if lengths else None,
        }
    return out


def run(registry: RobotRegistry) -> dict[str, Any]:
    """The whole benchmark as JSON-ready data."""
    rng = np.random.default_rng(0)
    other = registry.robot("hp3jc")
    results = []
    for name in ROBOTS:
        robot = registry.robot(name)
        results.append(
            {
                "robot": name,
                **_check_times(robot, other, rng),
                "planning": _planning(robot, other),
            }
        )
    return {"benchmark": "collision", "machine": machine(), "results": results}
