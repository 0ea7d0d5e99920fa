"""Validation before motion: each behavior's own check, and references typed against the
outcome they come from and the input they go to."""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.runner import run_sequence
from robobasis.core.tasks.sequence import load
from robobasis.core.tasks.validation import validate

FIRST_STEP = """
    robot: ur5
    world:
      objects:
        cube: {pose: {position: [0.35, 0.05, 0.025]}, shape: box, size: [0.05, 0.05, 0.05]}
    steps:
      - id: start
        behavior: reach
        input: {target_position: [0.35, 0.05, 0.2], orientation: [1, 0, 0, 0]}
"""


def _problems(tmp_path: Path, registry: RobotRegistry, second_step: str) -> list[str]:
    path = tmp_path / "task.yaml"
    text = textwrap.dedent(FIRST_STEP).lstrip() + textwrap.indent(
        textwrap.dedent(second_step).strip() + "\n", "  "
    )
    path.write_text(text)
    return [str(p) for p in validate(load(path), registry)]


SECOND_STEPS = {
    "unknown home configuration": (
        "- behavior: home\n  input: {configuration: parked}",
        "task.yaml:10:13: step #2 (home): input.configuration: unknown configuration 'parked'; "
        "available: home",
    ),
    "unknown object": (
        "- behavior: align\n  input: {object_id: ball}",
        "task.yaml:10:13: step #2 (align): input.object_id: object 'ball' has no object_pose "
        "and is not in the world; known objects: cube",
    ),
    "missing cloud file": (
        "- behavior: find_colored_object\n  input: {cloud_file: nowhere.npy, color: red}",
        "step #2 (find_colored_object): input.cloud_file: cloud_file ",
    ),
    "a pose where a position goes": (
        '- behavior: reach\n  input: {target_position: "${start.final_pose}"}',
        "task.yaml:10:13: step #2 (reach): input.target_position: ${start.final_pose} cannot "
        "go here: it gives a mapping where 3 values goes",
    ),
    "a joint vector where a position goes": (
        '- behavior: reach\n  input: {target_position: "${start.final_joints}"}',
        "${start.final_joints} cannot go here: it gives a list where 3 values goes",
    ),
    "a word where a quaternion goes": (
        "- behavior: reach\n  input: {target_position: [0.3, 0, 0.2], orientation: sideways}",
        "task.yaml:10:45: step #2 (reach): input.orientation: expected a unit quaternion "
        "[x, y, z, w] or one of: keep, free (got 'sideways')",
    ),
    "a quaternion of norm 3": (
        "- behavior: reach\n  input: {target_position: [0.3, 0, 0.2], orientation: [1, 0, 0, 3]}",
        "input.orientation: expected a unit quaternion [x, y, z, w] or one of: keep, free: "
        "quaternion_xyzw must be a unit quaternion (norm 1 ± 1e-6), got norm 3.16227766",
    ),
    "an unknown step in a reference": (
        '- behavior: reach\n  input: {target_position: "${nosuch.position}"}',
        "input.target_position: ${nosuch.position}: no earlier step 'nosuch'",
    ),
    "a 300-digit number": (
        "- behavior: reach\n  input: {target_position: [0.3, 0, 1" + "0" * 299 + "]}",
        "input.target_position.2: Input should be less than or equal to 10000 (got 1e+299)",
    ),
    "a number where a name goes": (
        '- behavior: home\n  input: {configuration: "${start.position_error}"}',
        "${start.position_error} cannot go here: it gives a number where a string goes",
    ),
}


@pytest.mark.parametrize("case", sorted(SECOND_STEPS))
def test_a_bad_second_step_is_found_with_its_place(
    case: str, tmp_path: Path, registry: RobotRegistry
) -> None:
    """Each kind of mistake in step 2 is one problem, with its line, column, field and fix."""
    step, expected = SECOND_STEPS[case]
    problems = _problems(tmp_path, registry, step)
    assert len(problems) == 1, problems
    assert expected in problems[0]


@pytest.mark.parametrize("case", sorted(SECOND_STEPS))
def test_a_bad_second_step_moves_nothing(
    case: str, tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """Running such a file raises before the first step: the robot stays where it was."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    _problems(tmp_path, registry, SECOND_STEPS[case][0])
    with pytest.raises(SequenceInvalid):
        run_sequence(tmp_path / "task.yaml", registry, progress=lambda _: None)
    assert np.array_equal(robot.state().joints, before)


def test_references_of_the_right_type_pass(tmp_path: Path, registry: RobotRegistry) -> None:
    """A position into a position, an element into an element, a pose field into a position:
    no problem."""
    problems = _problems(
        tmp_path,
        registry,
        """
        - behavior: reach
          input:
            target_position: "${start.final_pose.position}"
            target_offset: [0.0, "${start.position_error}", 0.0]
        """,
    )
    assert problems == []


def test_an_unknown_input_field_with_a_reference_is_named(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """A misspelt field holding a reference is reported with the input's fields."""
    problems = _problems(
        tmp_path, registry, '- behavior: reach\n  input: {target_positon: "${start.final_pose}"}'
    )
    assert any("the input has no field 'target_positon'; fields:" in p for p in problems), problems


def test_a_plugin_behavior_check_runs_at_validation(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """validate calls the check of every behavior, so a plugin's own check is reported too
    (here the built-in calibrate's: joints of the wrong length for the robot)."""
    problems = _problems(
        tmp_path,
        registry,
        """
        - behavior: calibrate
          input:
            observations:
              - {camera_position: [0, 0, 1], joints: [0, 0, 0]}
              - {camera_position: [0, 1, 1], tool_position: [0.3, 0.0, 0.2]}
              - {camera_position: [1, 0, 1], tool_position: [0.3, 0.1, 0.2]}
        """,
    )
    assert len(problems) == 1
    assert "input.observations.0.joints: ur5 has 6 joints" in problems[0]


def test_a_literal_target_inside_a_world_object_fails_validation(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """A reach whose target lies inside the file's own cube is reported with its place."""
    problems = _problems(
        tmp_path,
        registry,
        "- behavior: reach\n"
        "  input: {target_position: [0.35, 0.05, 0.025], orientation: [1, 0, 0, 0]}",
    )
    assert len(problems) == 1
    assert "task.yaml:10:13: step #2 (reach): input.target_position:" in problems[0]
    assert "every joint solution found collides" in problems[0] and "/ cube" in problems[0]
