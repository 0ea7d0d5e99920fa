"""learn_skill: learn a skill from an earlier step's recorded motion, in a task file.

The thesis's workflow as one file: the teacher moves (record_trajectory: true), this step
learns the movement as a skill in the world's motion library, and later steps, on other
robots, use it by reference (`skill: ${learn.skill}`). Nothing moves.
"""

from __future__ import annotations

import numpy as np
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.core.learning.dmp import DMPParameters
from robobasis.core.learning.skills import SkillLibrary
from robobasis.core.learning.teach import resample, teach
from robobasis.schemas.learn_skill import LearnSkillInput, LearnSkillOutcome
from robobasis.schemas.world import World


class LearnSkill(Behavior[LearnSkillInput, LearnSkillOutcome]):
    """Fit a skill (position and orientation DMPs) to the tool poses of a recorded motion."""

    name = "learn_skill"
    input_model = LearnSkillInput
    outcome_model = LearnSkillOutcome
    moves = False

    def check(self, robot: Robot | None, world: World, inputs: LearnSkillInput) -> list[Problem]:
        """The motion library can be written, and a skill of that name is only replaced when
        asked (a literal trajectory is checked against the robot's joints too)."""
        problems = []
        library = SkillLibrary(world.skill_library)
        try:
            library.check_writable()
        except ValueError as exc:
            problems.append(Problem(("name",), str(exc)))
        if not inputs.replace and library.path_for(inputs.name).exists():
            problems.append(
                Problem(
                    ("name",),
                    f"skill '{inputs.name}' already exists ({library.path_for(inputs.name)}); "
                    "add replace: true, or choose another name",
                )
            )
        problem = None if robot is None else _joint_problem(robot, inputs)
        return problems + ([Problem(("trajectory",), problem)] if problem else [])

    def _run(self, robot: Robot, world: World, inputs: LearnSkillInput) -> LearnSkillOutcome:
        problem = _joint_problem(robot, inputs)
        if problem:
            return self.outcome(robot, "refused", "invalid_input", problem)
        times = np.asarray(inputs.trajectory.times, dtype=float)
        joints = np.asarray(inputs.trajectory.positions, dtype=float)
        if len(times) < 3:
            return self.outcome(
                robot,
                "refused",
                "invalid_input",
                f"the trajectory has {len(times)} samples; "
                "a skill needs at least 3 (record a motion that moves)",
            )
        times, joints = resample(times - times[0], joints, inputs.rate)
        parameters = DMPParameters(formulation=inputs.formulation, n_kernels=inputs.kernels)
        skill, rms = teach(
            robot, times, joints, inputs.name, parameters=parameters, source="a task file step"
        )
        path = SkillLibrary(world.skill_library).save(skill, replace=inputs.replace)
        return self.outcome(
            robot,
            "succeeded",
            "learned",
            f"learned '{skill.name}' from {len(times)} samples, reproduction RMS "
            f"{rms * 1e3:.3g} mm",
            skill=skill.name,
            file=str(path),
            samples=len(times),
            reproduction_rms=rms,
        )


def _joint_problem(robot: Robot, inputs: LearnSkillInput) -> str | None:
    """The trajectory is this robot's joints: learn_skill runs on the robot that moved."""
    names = inputs.trajectory.joint_names
    if names != robot.model.joint_names:
        return (
            f"the trajectory's joints ({', '.join(names)}) are not {robot.name}'s "
            f"({', '.join(robot.model.joint_names)}); give learn_skill the robot: that moved"
        )
    return None
