"""Collision checking: the issue's three tries refused, planning around a cube, verdicts
against pybullet's own query, and no collision missed between the checked samples."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from robobasis.behaviors.reach import Reach
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.planning.collision import CollisionChecker, Obstacle
from robobasis.core.planning.obstacles import object_shape
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World, WorldObject

from robobasis.testing.collision_oracle import self_collision_agreement

DOWN = [1.0, 0.0, 0.0, 0.0]


def _cube_world(centre: tuple[float, float, float], side: float = 0.05) -> World:
    return World(objects={"cube": WorldObject(pose=Pose(position=centre), size=(side,) * 3)})


def test_a_reach_into_a_known_cube_is_refused(connected: Any) -> None:
    """The tool inside a 5 cm cube: refused with reason collision naming the cube; nothing
    moves."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    world = _cube_world((0.36, 0.05, 0.025))
    out = Reach().run(robot, world, {"target_position": [0.36, 0.05, 0.025], "orientation": DOWN})
    assert (out.status, out.reason) == ("refused", "collision")
    assert "/ cube" in out.message and "target configuration itself collides" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_a_reach_below_the_floor_is_refused(connected: Any) -> None:
    """20 cm below the floor the UR5 stands on: refused by the default floor; nothing moves."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    out = Reach().run(robot, None, {"target_position": [0.36, 0.05, -0.2]})
    assert (out.status, out.reason) == ("refused", "collision")
    assert "/ floor" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_a_path_through_a_cube_is_refused_or_planned_around(connected: Any) -> None:
    """A straight line through a cube: refused (naming the pair and where on the path), and
    with avoid: plan the target beside the cube is reached on a path that is free at 100x the
    checker's density."""
    robot = connected("ur5")
    world = _cube_world((0.36, 0.05, 0.12), side=0.06)
    start = {"target_position": [0.36, -0.08, 0.12], "orientation": DOWN, "path": "joint"}
    assert Reach().run(robot, world, start).status == "succeeded"
    target = {"target_position": [0.36, 0.18, 0.12], "orientation": DOWN}
    refused = Reach().run(robot, world, target)
    assert (refused.status, refused.reason) == ("refused", "collision")
    assert "/ cube at" in refused.message and "% of the path (t = " in refused.message
    planned = Reach().run(robot, world, {**target, "avoid": "plan", "record_trajectory": True})
    assert planned.status == "succeeded", planned.message
    assert planned.trajectory is not None
    oracle = CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        [Obstacle("cube", object_shape(world.objects["cube"]), _se3(world, "cube"))],
        padding=1e-6,
        allowed=robot.collision_checker(world).allowed,
    )
    for q in _dense(np.array(planned.trajectory.positions), oracle, 100):
        assert oracle.contact(q) is None


def _se3(world: World, name: str) -> Any:
    from robobasis.core.kinematics.frames import se3_from_pose

    return se3_from_pose(world.objects[name].pose)


def _dense(path: np.ndarray, checker: CollisionChecker, factor: int) -> list[np.ndarray]:
    """The path at `factor` times the density the checker (at the default padding) uses."""
    out = []
    spacing = 0.005 / 2 / factor
    for a, b in itertools.pairwise(path):
        n = max(1, int(np.ceil(checker.geometry.max_displacement(b - a) / spacing)))
        out += [a + (b - a) * s / n for s in range(n)]
    return [*out, path[-1]]


def test_a_thin_keep_out_box_is_never_crossed(tmp_path: Any) -> None:
    """A 1 mm keep-out plate across straight paths is found on every try (the samples were
    4-5 mm apart before: 7 of 9 crossed it)."""
    config = tmp_path / "plugins.toml"
    config.write_text(
        '[robots.ur5]\nadapter = "ur5"\nbase_pose = { position = [0.8, 0.0, 0.0], '
        "quaternion_xyzw = [0.0, 0.0, 1.0, 0.0] }\n"
        'keep_out = [{ name = "plate", min = [0.3495, -0.2, 0.0], max = [0.3505, 0.2, 0.5] }]\n'
    )
    robot = RobotRegistry.load(config).robot("ur5")
    refused = 0
    for k in range(9):
        robot.executor.disconnect()
        robot.connect()
        y = -0.08 + 0.02 * k
        Reach().run(robot, None, {"target_position": [0.30, y, 0.2], "orientation": DOWN})
        out = Reach().run(robot, None, {"target_position": [0.40, y, 0.2], "orientation": DOWN})
        refused += out.status == "refused" and "keep-out box 'plate'" in out.message
    assert refused == 9


def test_self_collision_verdicts_agree_with_pybullet(registry: RobotRegistry) -> None:
    """On 200 random UR5 configurations, each checked link pair is within the padding by our
    hull check exactly when pybullet's closest-point query says so (Bullet's 1 mm margin per
    hull accounted), up to 0.1 mm at the boundary (1 mm with a box); the one disagreement
    allowed is Bullet finding a fixed link (taken as its hull) closer than our exact mesh."""
    result = self_collision_agreement(registry.robot("ur5"))
    assert result.worst is None, result.worst
    assert result.checked >= 2000 and (result.agreed + result.base_hull) / result.checked > 0.99


def test_no_collision_is_missed_between_the_checked_samples(registry: RobotRegistry) -> None:
    """Short random joint paths past thin obstacles put right at the tool's path (a 1 mm
    plate, a 4 mm sphere): every path the checker passes is free when checked again at 100x
    its density with no padding at all."""
    import coal
    import pinocchio as pin

    robot = registry.robot("ur5")
    geometry = robot.collision_geometry
    allowed = robot.collision_checker().allowed
    rng = np.random.default_rng(11)
    passed = refused = 0
    for k in range(150):
        a = robot.home + rng.normal(scale=0.3, size=robot.dof)
        b = a + rng.normal(scale=0.03, size=robot.dof)
        middle = robot.fk_world((a + b) / 2).translation + rng.normal(scale=0.01, size=3)
        shape = coal.Box(0.2, 0.2, 0.001) if k % 2 else coal.Sphere(0.002)
        tilt = pin.exp3(rng.normal(size=3))
        obstacle = Obstacle("thin", shape, pin.SE3(tilt, middle))
        checker = CollisionChecker(
            geometry, robot.world_T_base, [obstacle], allowed=allowed, mounted=set()
        )
        if checker.contact(a) is not None or checker.contact(b) is not None:
            continue
        if checker.path_collision(np.array([a, b])) is not None:
            refused += 1
            continue
        passed += 1
        oracle = CollisionChecker(
            geometry, robot.world_T_base, [obstacle], padding=1e-9, allowed=allowed, mounted=set()
        )
        for q in _dense(np.array([a, b]), checker, 100):
            assert oracle.contact(q) is None, k
    assert passed >= 5 and refused >= 5, (passed, refused)


def test_a_colliding_ik_branch_gives_way_to_a_free_one(connected: Any) -> None:
    """For a low target the UR5 has IK solutions with the forearm in the floor and others
    clear of it; from a colliding solution, the motion's goal becomes a free one reaching
    the same pose (1e-6 m), so a joint-space reach does not refuse what it can do."""
    import pinocchio as pin
    from robobasis.behaviors import _motion

    robot = connected("ur5")
    checker = robot.collision_checker()
    target = pin.SE3(pin.Quaternion(0.0, 1.0, 0.0, 0.0).matrix(), np.array([0.45, 0.1, 0.04]))
    rng = np.random.default_rng(5)
    colliding = None
    for _ in range(200):
        goal = _motion.solve_target(robot, target, robot.model.random_configuration(rng), False)
        if goal.success and checker.contact(goal.joints) is not None:
            colliding = goal
            break
    assert colliding is not None
    free = _motion.free_solution(robot, World(), target, False, colliding)
    assert free is not None and checker.contact(free) is None
    assert np.linalg.norm(robot.fk_world(free).translation - target.translation) < 1e-6
