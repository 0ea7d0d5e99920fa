"""learn_skill: a skill learned inside a task file from an earlier step's recorded motion,
used by later steps on other robots by reference."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.behaviors import LearnSkill, Reach
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.learning.skills import SkillLibrary
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.runner import run_sequence
from robobasis.schemas.world import World

EXAMPLE = Path(__file__).resolve().parent.parent / "sequences" / "teach_and_transfer.yaml"
DOWN = [1.0, 0.0, 0.0, 0.0]


def _recorded(robot: Any) -> dict[str, Any]:
    out = Reach().run(
        robot,
        None,
        {
            "target_position": [0.36, 0.0, 0.10],
            "orientation": DOWN,
            "path": "joint",
            "record_trajectory": True,
        },
    )
    assert out.status == "succeeded" and out.trajectory is not None
    return out.trajectory.model_dump()


def test_learns_the_recorded_motion_as_a_skill(connected: Any, tmp_path: Path) -> None:
    """The skill reproduces the demonstrated tool path (its RMS reported, under 1 mm) and
    ends within 0.1 mm of where the demonstration ended (it is resampled at 500 Hz, so its
    last sample falls within half a period of the end); nothing moves while learning."""
    robot = connected("hp3jc")
    trajectory = _recorded(robot)
    before = robot.state().joints.copy()
    world = World(skill_library=str(tmp_path))
    out = LearnSkill().run(robot, world, {"trajectory": trajectory, "name": "demo"})
    assert out.status == "succeeded" and out.skill == "demo", out.message
    assert out.reproduction_rms is not None and out.reproduction_rms < 1e-3
    assert np.array_equal(robot.state().joints, before)
    skill = SkillLibrary(tmp_path).load("demo")
    end = robot.model.fk(np.asarray(trajectory["positions"][-1]))
    offset = np.linalg.norm(skill.position.goal - (robot.world_T_base * end).translation)
    assert offset < 1e-4


def test_another_robot_s_joints_are_refused(connected: Any, tmp_path: Path) -> None:
    """A UR5 trajectory given to learn_skill on the HP3JC is refused, naming both robots'
    joints: the step must run on the robot that moved."""
    trajectory = _recorded(connected("ur5"))
    out = LearnSkill().run(
        connected("hp3jc"),
        World(skill_library=str(tmp_path)),
        {"trajectory": trajectory, "name": "x"},
    )
    assert out.status == "refused" and out.reason == "invalid_input"
    assert (
        "are not hp3jc's" in out.message and "give learn_skill the robot: that moved" in out.message
    )


def test_an_existing_skill_is_kept_unless_replace(connected: Any, tmp_path: Path) -> None:
    """A second learn_skill of one name is refused (the first kept byte for byte) unless
    replace: true."""
    robot = connected("hp3jc")
    trajectory = _recorded(robot)
    world = World(skill_library=str(tmp_path))
    assert (
        LearnSkill().run(robot, world, {"trajectory": trajectory, "name": "demo"}).status
        == "succeeded"
    )
    kept = (tmp_path / "demo.skill.json").read_bytes()
    again = LearnSkill().run(robot, world, {"trajectory": trajectory, "name": "demo"})
    assert again.status != "succeeded" and "already exists" in again.message
    assert (tmp_path / "demo.skill.json").read_bytes() == kept
    replaced = LearnSkill().run(
        robot, world, {"trajectory": trajectory, "name": "demo", "replace": True}
    )
    assert replaced.status == "succeeded"


def test_the_thesis_workflow_runs_as_one_task_file(
    registry: RobotRegistry, connected: Any, tmp_path: Path
) -> None:
    """sequences/teach_and_transfer.yaml: the HP3JC demonstrates, the skill is learned, and
    the UR5 and Baxter reach their goals with it by reference, each within 0.1 mm."""
    for name in ("hp3jc", "ur5", "baxter"):
        connected(name)
    path = tmp_path / EXAMPLE.name
    shutil.copy(EXAMPLE, path)
    result = run_sequence(path, registry, progress=lambda _: None)
    assert result.status == "succeeded", [s for s in result.steps if s.status != "succeeded"]
    assert [s.robot for s in result.steps] == ["hp3jc", "hp3jc", "hp3jc", "ur5", "baxter"]
    learned = result.steps[2].outcome
    assert learned is not None and learned["skill"] == "demo_reach"
    for step in result.steps[3:]:
        assert step.outcome is not None and step.outcome["position_error"] < 1e-4
    assert (tmp_path / "skills" / "demo_reach.skill.json").is_file()


def test_a_reference_to_a_motion_without_a_recording_is_found_before_motion(
    registry: RobotRegistry, tmp_path: Path
) -> None:
    """learn_skill's trajectory must come from an earlier step: a later step is refused by
    validate, like any reference."""
    path = tmp_path / "task.yaml"
    path.write_text(
        "robot: hp3jc\nsteps:\n"
        "  - {id: learn, behavior: learn_skill,\n"
        '     input: {trajectory: "${demo.trajectory}", name: a}}\n'
        "  - {id: demo, behavior: home, input: {record_trajectory: true}}\n"
    )
    with pytest.raises(SequenceInvalid) as caught:
        run_sequence(path, registry, progress=lambda _: None)
    assert any("demo" in str(e) and "later" in str(e) for e in caught.value.errors), [
        str(e) for e in caught.value.errors
    ]
