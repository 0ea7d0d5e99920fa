"""Collision checking: the issue's three tries refused, planning around a cube, verdicts
against pybullet's own query, and no collision missed between the checked samples."""

from __future__ import annotations

import collections
import itertools
from typing import Any

import numpy as np
import pytest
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


def test_no_self_collision_is_missed_along_many_waypoint_paths(registry: RobotRegistry) -> None:
    """Random walks of 10 small joint steps from random UR5 configurations, against itself
    and the floor (the checker steps past waypoints as the clearance allows): every walk it
    passes is free at 100x its worst-case density with no padding; some are refused."""
    robot = registry.robot("ur5")
    checker = robot.collision_checker()
    oracle = CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        checker.obstacles,
        padding=1e-9,
        allowed=checker.allowed,
        mounted=checker.mounted,
    )
    rng = np.random.default_rng(3)
    passed = refused = 0
    for _ in range(40):
        start = robot.model.random_configuration(rng)
        walk = start + np.cumsum(rng.normal(scale=0.03, size=(10, robot.dof)), axis=0)
        walk = np.clip(walk, robot.model.limits.lower, robot.model.limits.upper)
        if checker.contact(walk[0]) is not None:
            continue
        if checker.path_collision(walk) is not None:
            refused += 1
            continue
        passed += 1
        for q in _dense(walk, checker, 100):
            assert oracle.contact(q) is None
    assert passed >= 5 and refused >= 2, (passed, refused)


def _hull_points(robot: Any, q: np.ndarray) -> np.ndarray:
    """The world positions of every hull vertex of the robot's moving links at q."""
    import pinocchio as pin

    geometry = robot.collision_geometry
    model = robot.model.pin_model
    data, geom_data = model.createData(), geometry.geometry.createData()
    pin.updateGeometryPlacements(model, data, geometry.geometry, geom_data, q)
    world_T_root = robot.world_T_base * robot.model.root_T_base.inverse()
    out = []
    for k in geometry.meshes:
        if geometry.shapes[k].joint == 0:
            continue  # the base's hull: it does not move
        placed = world_T_root * geom_data.oMg[k]
        points = np.array(geometry.geometry.geometryObjects[k].geometry.points())
        out.append(points @ placed.rotation.T + placed.translation)
    return np.vstack(out)


def test_a_grain_on_the_farthest_swept_point_is_found(registry: RobotRegistry) -> None:
    """A 1 mm sphere 0.5 mm inside the circle that the point farthest from a joint's axis
    sweeps, met only as that point passes mid-way through a 1 rad turn of the joint: the
    padding-free dense check finds it and so does the checker (1 mm padding), for every UR5
    joint. (The check has slack: it still finds every grain with 6x longer steps, and
    misses some at 10x.)"""
    import coal
    import pinocchio as pin

    robot = registry.robot("ur5")
    geometry = robot.collision_geometry
    rng = np.random.default_rng(4)
    for t in range(3 * robot.dof):
        joint = t % robot.dof
        a = robot.model.random_configuration(rng)
        b = a.copy()
        b[joint] += 1.0
        middle, nudge = (a + b) / 2, np.eye(robot.dof)[joint] * 1e-4
        here = _hull_points(robot, middle)
        ahead, behind = _hull_points(robot, middle + nudge), _hull_points(robot, middle - nudge)
        v = int(np.argmax(np.linalg.norm(ahead - here, axis=1)))  # farthest from the axis
        outward = -(ahead[v] - 2 * here[v] + behind[v])  # against the centripetal turn
        outward /= np.linalg.norm(outward)
        grain = Obstacle("grain", coal.Sphere(0.001), pin.SE3(np.eye(3), here[v] + outward * 5e-4))
        checker, oracle = (
            CollisionChecker(
                geometry,
                robot.world_T_base,
                [grain],
                padding=padding,
                allowed=set(),
                mounted=set(),
                self_collision=False,
            )
            for padding in (0.001, 1e-9)
        )
        assert checker.contact(a) is None and checker.contact(b) is None, t
        assert oracle.contact(middle) is not None, t
        assert checker.path_collision(np.array([a, b])) is not None, t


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
    free = _motion.free_solution(robot, World(), target, False, colliding, robot.home)
    assert free is not None and checker.contact(free) is None
    assert np.linalg.norm(robot.fk_world(free).translation - target.translation) < 1e-6


def _exact_contact(checker: CollisionChecker, world_T_base: Any, q: np.ndarray) -> bool:
    """Whether any checked pair is within the padding at q, every pair collided on its exact
    shapes with coal directly (no hulls, no broadphase)."""
    import pinocchio as pin

    robot_geometry = checker.geometry
    model = checker.model.pin_model
    data, geom_data = model.createData(), robot_geometry.geometry.createData()
    pin.updateGeometryPlacements(model, data, robot_geometry.geometry, geom_data, q)
    own = {s.link: k for k, s in enumerate(robot_geometry.shapes)}
    root_T_world = checker.model.root_T_base * world_T_base.inverse()
    by_name = {o.name: o for o in checker.obstacles}

    def placed(name: str) -> tuple[Any, Any]:
        if name in own:
            k = own[name]
            shape = robot_geometry.meshes.get(
                k, robot_geometry.geometry.geometryObjects[k].geometry
            )
            return shape, geom_data.oMg[k]
        obstacle = by_name[name]
        return obstacle.exact or obstacle.shape, root_T_world * obstacle.pose

    return any(_within(*placed(a), *placed(b), checker.padding) for a, b in checker.checked_pairs())


def _within(shape_a: Any, pose_a: Any, shape_b: Any, pose_b: Any, padding: float) -> bool:
    """Whether coal, asked directly, finds the two placed shapes closer than padding."""
    import coal

    request = coal.CollisionRequest()
    request.security_margin = padding
    return bool(
        coal.collide(
            shape_a,
            coal.Transform3s(pose_a.rotation, pose_a.translation),
            shape_b,
            coal.Transform3s(pose_b.rotation, pose_b.translation),
            request,
            coal.CollisionResult(),
        )
    )


def test_the_allowed_self_pairs_are_kept_for_the_next_process(
    registry: RobotRegistry, monkeypatch: pytest.MonkeyPatch
) -> None:
    """cached_self_pairs samples MoveIt's allowed pairs once: with the in-memory copy gone,
    as in a new process, they are read from the cache folder, the same set
    allowed_self_pairs computes; another padding or home is sampled anew, never read from
    the entry of the old."""
    from robobasis.core.planning import collision

    robot = registry.robot("ur5")
    geometry, padding = robot.collision_geometry, 0.00437  # a padding no other test uses
    computed = collision.allowed_self_pairs(geometry, padding, robot.home)
    assert collision.cached_self_pairs(geometry, padding, robot.home) == computed
    collision._ALLOWED.clear()

    def sampled_again(*args: Any) -> set[frozenset[str]]:
        raise AssertionError("sampled again")

    monkeypatch.setattr(collision, "allowed_self_pairs", sampled_again)
    assert collision.cached_self_pairs(geometry, padding, robot.home) == computed
    for other_padding, other_home in ((0.00439, robot.home), (padding, robot.home + 0.01)):
        with pytest.raises(AssertionError, match="sampled again"):
            collision.cached_self_pairs(geometry, other_padding, other_home)


def _hull_contacts_one_by_one(
    checker: CollisionChecker, world_T_base: Any, q: np.ndarray
) -> collections.Counter[frozenset[str]]:
    """The checked (link, link or obstacle) pairs whose first-stage shapes (hulls, primitives,
    the obstacles' own) are within the padding at q, every shape pair collided with coal
    directly (no broadphase), counted by name (a link may have several shapes)."""
    import pinocchio as pin

    robot_geometry = checker.geometry
    model = checker.model.pin_model
    data, geom_data = model.createData(), robot_geometry.geometry.createData()
    pin.updateGeometryPlacements(model, data, robot_geometry.geometry, geom_data, q)
    root_T_world = checker.model.root_T_base * world_T_base.inverse()
    placed = [
        (s.link, robot_geometry.geometry.geometryObjects[k].geometry, geom_data.oMg[k])
        for k, s in enumerate(robot_geometry.shapes)
    ] + [(o.name, o.shape, root_T_world * o.pose) for o in checker.obstacles]
    checked = {frozenset(pair) for pair in checker.checked_pairs()}
    found: collections.Counter[frozenset[str]] = collections.Counter()
    for (a, shape_a, pose_a), (b, shape_b, pose_b) in itertools.combinations(placed, 2):
        pair, padding = frozenset((a, b)), checker.padding
        if a != b and pair in checked and _within(shape_a, pose_a, shape_b, pose_b, padding):
            found[pair] += 1
    return found


def test_hull_contacts_are_every_checked_pair_in_contact(registry: RobotRegistry) -> None:
    """The first stage's contacts, found among the pairs whose padded boxes overlap, are
    exactly the checked pairs whose shapes coal finds within the padding one pair at a time:
    Baxter's 500 self pairs, and the UR5 among 10 boxes, the floor and a second UR5, on 150
    random configurations each (the boxes only choose which pairs to query)."""
    import pinocchio as pin
    from robobasis.core.planning.obstacles import robot_obstacles, world_obstacles

    baxter, ur5 = registry.robot("baxter"), registry.robot("ur5")
    self_only = CollisionChecker(
        baxter.collision_geometry,
        baxter.world_T_base,
        allowed=set(baxter.collision_geometry.adjacent),
        mounted=set(),
    )
    twin_base = ur5.world_T_base * pin.SE3(
        pin.utils.rpyToMatrix(0, 0, np.pi), np.array([0.7, 0, 0])
    )
    rng = np.random.default_rng(12)
    among = CollisionChecker(
        ur5.collision_geometry,
        ur5.world_T_base,
        world_obstacles(_boxes_around(ur5, rng))
        + robot_obstacles("twin", ur5.collision_geometry, twin_base, ur5.home + 0.3)
        + ur5.collision_checker().obstacles,
        allowed=ur5.collision_checker().allowed,
    )
    for robot, checker in ((baxter, self_only), (ur5, among)):
        contacts = 0
        for q in robot.model.random_configurations(rng, 150):
            ours = collections.Counter(frozenset(c) for c in checker.hull_contacts(q))
            assert ours == _hull_contacts_one_by_one(checker, robot.world_T_base, q)
            contacts += sum(ours.values())
        assert contacts >= 150  # pairs in contact were there to find


def test_the_first_contact_found_agrees_with_every_pair_on_exact_meshes(
    registry: RobotRegistry,
) -> None:
    """The UR5 among 10 boxes and a second UR5 (whose links are hulls with exact meshes
    behind): on 400 random configurations the checker says 'in contact' exactly when some
    checked pair's exact shapes, collided one by one with coal, are within the padding (the
    broadphase, the hull stage and the confirmation change nothing but speed)."""
    import pinocchio as pin
    from robobasis.core.planning.obstacles import robot_obstacles, world_obstacles

    robot = registry.robot("ur5")
    rng = np.random.default_rng(11)
    boxes = World(
        objects={
            f"box{k}": WorldObject(
                pose=Pose(position=tuple(rng.uniform([-0.6, -0.6, 0.05], [0.6, 0.6, 0.6]))),
                size=(0.06,) * 3,
            )
            for k in range(10)
        }
    )
    twin_base = robot.world_T_base * pin.SE3(
        pin.utils.rpyToMatrix(0, 0, np.pi), np.array([0.7, 0, 0])
    )
    twin = robot_obstacles("twin", robot.collision_geometry, twin_base, robot.home + 0.3)
    assert any(o.exact is not None for o in twin)
    checker = CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        world_obstacles(boxes) + twin,
        allowed=robot.collision_checker().allowed,
    )
    verdicts = []
    for _ in range(400):
        q = robot.model.random_configuration(rng)
        verdicts.append(
            (checker.contact(q) is not None, _exact_contact(checker, robot.world_T_base, q))
        )
    assert all(ours == exact for ours, exact in verdicts)
    assert 40 <= sum(ours for ours, _ in verdicts) <= 360  # both verdicts well represented


def _boxes_around(robot: Any, rng: np.random.Generator, n: int = 10) -> World:
    """n boxes of 3-8 cm, 0.3-0.7 m from the robot's base, 0-0.6 m above it."""
    objects = {}
    for k in range(n):
        r, a = rng.uniform(0.3, 0.7), rng.uniform(-np.pi, np.pi)
        centre = robot.world_T_base.act(
            np.array([r * np.cos(a), r * np.sin(a), rng.uniform(0, 0.6)])
        )
        objects[f"box{k}"] = WorldObject(
            pose=Pose(position=tuple(centre)), size=tuple(rng.uniform(0.03, 0.08, 3))
        )
    return World(objects=objects)


def test_world_and_robot_verdicts_agree_with_pybullet(registry: RobotRegistry) -> None:
    """On 200 random UR5 configurations among 10 boxes, the floor and the HP3JC reaching
    into its workspace, each checked (link, obstacle) pair is within the padding by our
    check exactly when pybullet's closest points say so (Bullet's 1 mm hull margin
    accounted), up to 1 mm at the boundary with a primitive (Bullet rounds their corners)."""
    import pinocchio as pin

    from robobasis.testing.collision_oracle import obstacle_agreement

    ur5, hp3jc = registry.robot("ur5"), registry.robot("hp3jc")
    world = _boxes_around(ur5, np.random.default_rng(8))
    reach_in = hp3jc.to_base(
        pin.SE3(
            pin.Quaternion(0.0, 1.0, 0.0, 0.0).matrix(),
            ur5.world_T_base.act(np.array([0.4, 0.0, 0.3])),
        )
    )
    standing = hp3jc.ik.solve_pose(reach_in, hp3jc.home, posture=hp3jc.home)
    assert standing.success
    result = obstacle_agreement(ur5, world, hp3jc, standing.joints)
    assert result.worst is None, result.worst
    assert result.checked >= 20000 and result.agreed / result.checked > 0.99
    assert result.in_contact >= 200, result  # many pairs close: the agreement means something


def test_robot_meshes_as_obstacles_agree_with_pybullet(registry: RobotRegistry) -> None:
    """Baxter's right arm against the UR5 reaching toward it (the UR5's links are hulls with
    their meshes behind) and 10 boxes: our verdicts agree with pybullet's on 200 random
    configurations, as above."""
    from robobasis.testing.collision_oracle import obstacle_agreement

    baxter, ur5 = registry.robot("baxter"), registry.robot("ur5")
    world = _boxes_around(baxter, np.random.default_rng(9))
    toward = ur5.world_T_base.actInv(np.array([0.6, 0.4, 0.4]))
    standing = ur5.ik.solve_position(toward, ur5.home, posture=ur5.home)
    assert standing.success
    result = obstacle_agreement(baxter, world, ur5, standing.joints)
    assert result.worst is None, result.worst
    assert result.checked >= 20000 and result.agreed / result.checked > 0.99
    assert result.in_contact >= 100, result
