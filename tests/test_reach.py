"""reach on every built-in robot: orientations, paths, refusals, no motion on failure."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.reach import Reach
from robobasis.core.kinematics.frames import rotation_angle

ROBOTS = ("hp3jc", "ur5", "baxter")
DOWN = [1.0, 0.0, 0.0, 0.0]  # tool z axis along world -z


@pytest.mark.parametrize("name", ROBOTS)
def test_reach_with_a_given_orientation(connected: Any, name: str) -> None:
    """A world-frame pose is reached within 0.1 mm and 1e-3 rad, inside the limits."""
    robot = connected(name)
    out = Reach().run(robot, None, {"target_position": [0.35, 0.05, 0.15], "orientation": DOWN})
    assert out.status == "succeeded", out.message
    assert (
        out.position_error is not None
        and out.orientation_error is not None
        and out.final_pose is not None
    )
    assert out.position_error < 1e-4 and out.orientation_error < 1e-3
    assert np.allclose(out.final_pose.position, [0.35, 0.05, 0.15], atol=1e-4)
    assert robot.model.within_limits(robot.state().joints)


@pytest.mark.parametrize("name", ROBOTS)
def test_reach_keeps_the_current_orientation(connected: Any, name: str) -> None:
    """orientation: keep ends with the tool turned as it started."""
    robot = connected(name)
    Reach().run(robot, None, {"target_position": [0.3, 0.0, 0.2], "orientation": DOWN})
    before = robot.state().tool_in_world.rotation
    out = Reach().run(robot, None, {"target_position": [0.38, -0.08, 0.1]})
    assert out.status == "succeeded", out.message
    assert rotation_angle(before, robot.state().tool_in_world.rotation) < 1e-3


@pytest.mark.parametrize("name", ROBOTS)
def test_reach_with_free_orientation_and_a_joint_path(connected: Any, name: str) -> None:
    """free orientation reaches the position; path joint moves in joint space."""
    robot = connected(name)
    out = Reach().run(
        robot, None, {"target_position": [0.3, 0.1, 0.25], "orientation": "free", "path": "joint"}
    )
    assert out.status == "succeeded", out.message
    assert out.position_error is not None
    assert out.position_error < 1e-4 and out.orientation_error is None


@pytest.mark.parametrize("name", ROBOTS)
def test_cartesian_path_is_straight_and_inside_the_limits(connected: Any, name: str) -> None:
    """Every recorded waypoint lies on the segment (0.1 mm) and inside the joint limits."""
    robot = connected(name)
    Reach().run(robot, None, {"target_position": [0.25, -0.1, 0.25], "orientation": DOWN})
    a = robot.state().tool_in_world.translation
    b = np.array([0.42, 0.12, 0.08])
    out = Reach().run(robot, None, {"target_position": b.tolist(), "record_trajectory": True})
    assert out.status == "succeeded", out.message
    assert out.trajectory is not None
    positions = np.array(out.trajectory.positions)
    assert all(robot.model.within_limits(q) for q in positions)
    for q in positions:
        p = robot.fk_world(q).translation
        s = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
        assert np.linalg.norm(p - (a + s * (b - a))) < 1e-4
    v = np.abs(np.diff(positions, axis=0) / np.diff(out.trajectory.times)[:, None])
    assert np.all(v <= robot.model.limits.velocity * (1 + 1e-6))


@pytest.mark.parametrize("name", ROBOTS)
def test_unreachable_target_fails_and_nothing_moves(connected: Any, name: str) -> None:
    """A target 3 m away: failed, reason unreachable, joints unchanged."""
    robot = connected(name)
    before = robot.state().joints.copy()
    out = Reach().run(robot, None, {"target_position": [3.0, 0.0, 0.0]})
    assert out.status == "failed" and out.reason == "unreachable"
    assert np.array_equal(robot.state().joints, before) and out.duration == 0.0


@pytest.mark.parametrize("bad", [[float("nan"), 0, 0], [float("inf"), 0, 0], [0.3, 0.0]])
def test_non_finite_or_malformed_targets_are_refused(connected: Any, bad: list[float]) -> None:
    """NaN, infinite or two-element targets are refused naming target_position."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    out = Reach().run(robot, None, {"target_position": bad})
    assert out.status == "refused" and out.reason == "invalid_input"
    assert "target_position" in out.message
    assert np.array_equal(robot.state().joints, before)


def test_non_unit_quaternion_is_refused(connected: Any) -> None:
    """An orientation that is not a unit quaternion is refused with its norm."""
    out = Reach().run(
        connected("ur5"), None, {"target_position": [0.3, 0, 0.2], "orientation": [0, 0, 0, 2]}
    )
    assert out.status == "refused" and "unit quaternion" in out.message


def test_reach_with_a_learned_skill(connected: Any, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """skill: NAME follows the skill's rollout from the current pose to the target."""
    from robobasis.benchmarks.dmp import demonstration
    from robobasis.core.learning.skills import Skill, SkillLibrary
    from robobasis.schemas.world import World

    t, x = demonstration()
    SkillLibrary(tmp_path).save(Skill.fit("wave", t, x, None, teacher="hp3jc"), replace=False)
    robot = connected("ur5")
    world = World(skill_library=str(tmp_path))
    out = Reach().run(
        robot,
        world,
        {
            "target_position": [0.35, 0.05, 0.2],
            "orientation": DOWN,
            "skill": "wave",
            "record_trajectory": True,
        },
    )
    assert out.status == "succeeded", out.message
    assert out.position_error is not None and out.orientation_error is not None
    assert out.position_error < 1e-4 and out.orientation_error < 1e-3
    assert out.duration >= 2.0  # the skill's own timing (2 s), slowed only if needed


def test_unknown_skill_is_refused_with_the_library(connected: Any, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A skill name not in the library is refused, nothing moves."""
    from robobasis.schemas.world import World

    robot = connected("ur5")
    before = robot.state().joints.copy()
    out = Reach().run(
        robot,
        World(skill_library=str(tmp_path)),
        {"target_position": [0.3, 0, 0.2], "skill": "nope"},
    )
    assert (
        out.status == "refused" and out.reason == "unknown_skill" and "unknown skill" in out.message
    )
    assert np.array_equal(robot.state().joints, before)


def test_a_missed_tolerance_is_reported_with_significant_digits(connected: Any) -> None:
    """A micrometre-scale miss against a tighter tolerance reads in significant digits with
    both tolerances, never as 'ended 0.000 mm'."""
    out = Reach().run(
        connected("ur5"),
        None,
        {"target_position": [0.4, 0.1, 0.3], "orientation": DOWN, "position_tolerance": 1e-12},
    )
    assert out.status == "failed" and out.reason == "tolerance"
    assert "0.000 mm" not in out.message and "(tolerance 1e-09 mm)" in out.message
    assert "rad (tolerance 0.001 rad) from the target" in out.message
    assert out.position_error is not None
    assert f"{out.position_error * 1e3:.3g} mm" in out.message


def test_a_colliding_goal_branch_is_replaced_when_planning_is_allowed(connected: Any) -> None:
    """From this start, the straight line's IK ends with the UR5's upper arm in its base:
    refused (the target configuration collides), nothing moves; with avoid: plan the same
    tool pose is reached on another, free branch, 0.1 mm from the target."""
    start = [0.914, -2.215, 0.487, -1.813, -1.979, -0.092]
    target = {"target_position": [0.45, 0.1, 0.04], "orientation": [1.0, 0.0, 0.0, 0.0]}
    robot = connected("ur5", start)
    refused = Reach().run(robot, None, target)
    assert (refused.status, refused.reason) == ("refused", "collision")
    assert "target configuration itself collides: base_link / upper_arm_link" in refused.message
    assert np.allclose(robot.state().joints, start)
    planned = Reach().run(robot, None, {**target, "avoid": "plan"})
    assert planned.status == "succeeded", planned.message
    assert planned.position_error is not None and planned.position_error < 1e-4
    assert robot.collision_checker().contact(robot.state().joints) is None
