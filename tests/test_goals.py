"""Choosing a motion's goal: the nearest whole turn of each revolute joint, and the
collision-free IK solution nearest the start."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.planning.collision import CollisionChecker
from robobasis.core.planning.goals import nearest_free_solution, nearest_turn
from robobasis.core.planning.obstacles import world_obstacles
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World, WorldObject


def test_a_wrist_a_turn_away_is_turned_back_and_the_pose_kept(registry: RobotRegistry) -> None:
    """The UR5's wrist_1 at 5.0 rad seen from 0 becomes 5.0 - 2 pi; the elbow (limits
    +-pi) cannot turn a whole turn and stays; every link's pose is the same."""
    model = registry.robot("ur5").model
    q = np.array([0.3, -1.2, 3.0, 5.0, -1.57, 0.1])
    turned = nearest_turn(model, q, np.array([0.0, -1.2, -3.0, 0.0, -1.57, 0.0]))
    assert np.allclose(turned, [0.3, -1.2, 3.0, 5.0 - 2 * np.pi, -1.57, 0.1])
    assert np.allclose(model.fk(turned).homogeneous, model.fk(q).homogeneous, atol=1e-12)


def test_a_turn_is_taken_only_within_the_limits(registry: RobotRegistry) -> None:
    """Baxter's wrist (limits +-3.06 rad) at 3.0 seen from -3.0 stays at 3.0: 3.0 - 2 pi is
    beyond its lower limit."""
    model = registry.robot("baxter").model
    q = np.zeros(model.dof)
    q[6] = 3.0
    near = np.zeros(model.dof)
    near[6] = -3.0
    assert nearest_turn(model, q, near)[6] == 3.0


def test_the_free_solution_that_moves_the_robot_least_is_chosen(registry: RobotRegistry) -> None:
    """Of the IK solutions of a tool-down pose from 12 seeds, with a box in the way of some,
    the one chosen is free, reaches the pose, and no free solution found from those seeds
    (turned to its nearest turn) moves the robot less from the start."""
    robot = registry.robot("ur5")
    box = WorldObject(pose=Pose(position=(0.45, 0.0, 0.1)), size=(0.08, 0.08, 0.2))
    checker = CollisionChecker(
        robot.collision_geometry,
        robot.world_T_base,
        world_obstacles(World(objects={"box": box})),
        allowed=robot.collision_checker().allowed,
    )
    target = pin.SE3(pin.Quaternion(0.0, 1.0, 0.0, 0.0).matrix(), np.array([0.45, 0.15, 0.15]))
    rng = np.random.default_rng(4)
    seeds = [robot.home, *(robot.model.random_configuration(rng) for _ in range(11))]

    def solve(seed: np.ndarray):  # type: ignore[no-untyped-def]
        return robot.ik.solve_pose(target, seed, posture=seed)

    start = robot.home
    chosen = nearest_free_solution(checker, solve, start, seeds)
    assert chosen is not None and checker.contact(chosen) is None
    assert np.allclose(robot.model.fk(chosen).translation, target.translation, atol=1e-6)
    moves, colliding = [], 0
    for seed in seeds:
        result = solve(seed)
        if result.success:
            q = nearest_turn(robot.model, result.joints, start)
            if checker.contact(q) is None:
                moves.append(robot.collision_geometry.max_displacement(q - start))
            else:
                colliding += 1
    assert len(moves) >= 2 and colliding >= 1
    assert robot.collision_geometry.max_displacement(chosen - start) == min(moves)
