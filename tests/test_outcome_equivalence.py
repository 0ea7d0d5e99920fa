"""The thesis's design decision: the same behavior inputs give the same outcome on every
robot, each at its own base pose in the world (plugins.toml)."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from robobasis.behaviors.reach import Reach
from robobasis.core.framework.registry import RobotRegistry

ROBOTS = ("hp3jc", "ur5", "baxter")
DOWN = [1.0, 0.0, 0.0, 0.0]
# A 3 x 3 x 3 grid in the shared workspace in front of the HP3JC (world frame, m).
GRID = [
    list(p) for p in itertools.product((0.25, 0.32, 0.40), (-0.10, 0.0, 0.10), (0.05, 0.15, 0.25))
]


def test_same_inputs_same_outcome_over_a_grid(connected: Any) -> None:
    """On all 27 targets every robot reaches within 0.1 mm of the target, so the three
    final positions agree within 0.2 mm, with the same orientation."""
    finals: dict[str, list[np.ndarray]] = {}
    for name in ROBOTS:
        robot = connected(name)
        finals[name] = []
        for target in GRID:
            out = Reach().run(robot, None, {"target_position": target, "orientation": DOWN})
            assert out.status == "succeeded", (name, target, out.message)
            assert (
                out.position_error is not None
                and out.orientation_error is not None
                and out.final_pose is not None
            )
            assert out.position_error < 1e-4 and out.orientation_error < 1e-3
            finals[name].append(np.array(out.final_pose.position))
    for a, b in itertools.combinations(ROBOTS, 2):
        gap = max(np.linalg.norm(pa - pb) for pa, pb in zip(finals[a], finals[b], strict=True))
        assert gap < 2e-4, (a, b, gap)


def test_target_beyond_one_robot_fails_only_there_and_it_does_not_move(
    connected: Any, registry: RobotRegistry
) -> None:
    """A target the UR5 and Baxter reach but the small HP3JC cannot (0.74 m out): hp3jc fails
    with reason unreachable and stays where it was; the others succeed. (Not right beside the
    UR5's base: a target 5 cm from it folds the wrist into the shoulder.)"""
    target = [0.7, 0.25, 0.15]
    for name in ROBOTS:
        robot = connected(name)
        before = robot.state().joints.copy()
        out = Reach().run(robot, None, {"target_position": target, "orientation": "free"})
        if name == "hp3jc":
            assert out.status == "failed" and out.reason == "unreachable", out.message
            assert np.array_equal(robot.state().joints, before)
        else:
            assert out.status == "succeeded", (name, out.message)
            assert out.position_error is not None
            assert out.position_error < 1e-4
