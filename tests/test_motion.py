"""Planning tool motions (behaviors/_motion.py): a skill's rollout, thinned, still followed."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.behaviors._motion import plan_skill
from robobasis.benchmarks.dmp import demonstration
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.path_ik import PATH_TOLERANCE
from robobasis.core.kinematics.state import RobotState
from robobasis.core.learning.skills import Skill


@pytest.mark.parametrize("name", ["ur5", "baxter"])
def test_a_thinned_skill_path_follows_a_ten_times_denser_rollout(
    registry: RobotRegistry, name: str
) -> None:
    """The joint path a skill reach plans, linear in time between its waypoints, keeps the
    tool (on a separately built Pinocchio model) within the path tolerance of the same
    rollout sampled ten times more densely at every one of its samples, with at most half
    of the rollout's own waypoints; it ends on the target."""
    robot = registry.robot(name)
    home = robot.adapter.home_configuration(robot.model)
    start = RobotState(robot.model, robot.world_T_base, home)
    t, x = demonstration()
    skill = Skill.fit("wave", t, x, None, teacher="hp3jc")
    target = pin.SE3(start.tool_in_world.rotation, np.array([0.35, 0.05, 0.2]))
    plan, times = plan_skill(robot, start, target, False, skill, 1.0)
    assert plan.path is not None and times is not None, plan.message
    rollout = skill.rollout(start.tool_in_world, target.translation, target.rotation)
    assert len(times) <= len(rollout.times) // 2 + 1  # every other one, and the last
    fine = skill.rollout(
        start.tool_in_world, target.translation, target.rotation, dt=skill.position.duration / 5000
    )
    check, to_base = IndependentFK(robot.model), robot.world_T_base.inverse()
    inside = fine.times <= times[-1]
    path = np.column_stack(
        [np.interp(fine.times[inside], times, plan.path[:, k]) for k in range(robot.model.dof)]
    )
    worst = max(
        float(np.linalg.norm(check.pose(q).translation - to_base.act(p)))
        for q, p in zip(path, fine.positions[inside], strict=True)
    )
    assert worst <= PATH_TOLERANCE[0], f"{worst * 1e6:.1f} um off the dense rollout"
    end = check.pose(plan.path[-1])
    assert np.linalg.norm(end.translation - to_base.act(target.translation)) < 1e-6
