"""home: go to the robot's home configuration (or another it names) in joint space."""

from __future__ import annotations

from robobasis.core.errors import UnknownNameError
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.schemas.home import HomeInput, HomeOutcome
from robobasis.schemas.world import World

from . import _motion


class Home(Behavior[HomeInput, HomeOutcome]):
    """A joint-space line to the named configuration; errors measured on the tool pose."""

    name = "home"
    input_model = HomeInput
    outcome_model = HomeOutcome

    def check(self, robot: Robot | None, world: World, inputs: HomeInput) -> list[Problem]:
        """The named configuration exists on this robot."""
        problems = _motion.skill_problems(world, inputs)
        try:
            if robot is not None:
                robot.named_configuration(inputs.configuration)
        except UnknownNameError as exc:
            problems.append(Problem(("configuration",), str(exc)))
        return problems

    def _run(self, robot: Robot, world: World, inputs: HomeInput) -> HomeOutcome:
        start = robot.state()
        try:
            goal = robot.named_configuration(inputs.configuration)
        except UnknownNameError as exc:
            return self.outcome(
                robot,
                "refused",
                "unknown_configuration",
                str(exc),
                configuration=inputs.configuration,
                **_motion.stayed(start),
            )
        plan = _motion.plan_joint(start, goal)
        assert plan.path is not None  # a joint-space line always exists
        state, report, record = _motion.execute(robot, world, plan.path, inputs)
        target = robot.fk_world(goal)
        return self.outcome(
            robot,
            **_motion.measured(state, target, inputs, False),
            configuration=inputs.configuration,
            **_motion.moved(state, report, record),
        )
