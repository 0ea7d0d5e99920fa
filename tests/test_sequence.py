"""Sequence files: the format, and validation that reports every error with its place."""

from __future__ import annotations

import textwrap
from pathlib import Path

from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.sequence import items_of, load
from robobasis.core.tasks.validation import load_and_validate, validate


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(text).lstrip())
    return path


def _errors(
    tmp_path: Path, registry: RobotRegistry, text: str, robot: str | None = None
) -> list[str]:
    try:
        load_and_validate(_file(tmp_path, text), registry, robot)
    except SequenceInvalid as exc:
        return [str(e) for e in exc.errors]
    return []


def test_a_valid_file_loads(tmp_path: Path, registry: RobotRegistry) -> None:
    """robot, world and steps with ids, for_each and on_failure validate."""
    errors = _errors(
        tmp_path,
        registry,
        """
        robot: ur5
        steps:
          - behavior: home
          - id: go
            behavior: reach
            input: {target_position: [0.3, 0.0, 0.2]}
            on_failure: {retry: 2}
    """,
    )
    assert errors == []


def test_yaml_syntax_errors_name_line_and_column(tmp_path: Path, registry: RobotRegistry) -> None:
    """A YAML error points at the line and column."""
    errors = _errors(tmp_path, registry, "robot: ur5\nsteps:\n  - behavior: [home\n")
    assert len(errors) == 1 and ":4:1:" in errors[0] and "not valid YAML" in errors[0]


def test_no_code_execution(tmp_path: Path, registry: RobotRegistry) -> None:
    """safe_load only: a python/object tag is an error, never run."""
    errors = _errors(
        tmp_path, registry, "robot: !!python/object/apply:os.system ['echo hi']\nsteps: []\n"
    )
    assert errors and "not valid YAML" in errors[0]


def test_an_empty_or_scalar_file_says_what_a_sequence_is(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """An empty file or a bare scalar is refused at 1:1 with the expected shape."""
    for text in ("", "just text\n"):
        errors = _errors(tmp_path, registry, text)
        assert errors == [f"{tmp_path / 'task.yaml'}:1:1: a sequence file is a mapping with steps:"]


def test_unknown_field_lists_the_valid_ones(tmp_path: Path, registry: RobotRegistry) -> None:
    """A misspelt top-level key names its line and the valid keys."""
    errors = _errors(tmp_path, registry, "robot: ur5\nstep:\n  - behavior: home\n")
    assert any(
        e.startswith(
            f"{tmp_path / 'task.yaml'}:2:1: step: unknown field; valid fields: version, robot, "
            "robots, world, simulation, steps"
        )
        for e in errors
    ), errors


def test_unknown_input_field_lists_the_behaviors_fields(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """A misspelt field in a step's input lists that behavior's input fields."""
    errors = _errors(
        tmp_path,
        registry,
        "robot: ur5\nsteps:\n  - behavior: reach\n"
        "    input: {target_position: [0.3, 0, 0.2], sped: 1}\n",
    )
    assert len(errors) == 1, errors
    assert ":4:45: step #1 (reach): input.sped: unknown field; valid fields: " in errors[0]
    assert "speed_scale" in errors[0] and "target_position" in errors[0]


def test_every_error_at_once_with_step_and_field(tmp_path: Path, registry: RobotRegistry) -> None:
    """Unknown behavior, wrong type, missing field, out-of-range value: all four reported,
    each with line:column, the step and the field."""
    errors = _errors(
        tmp_path,
        registry,
        """
        robot: ur5
        steps:
          - behavior: fly
          - id: a
            behavior: reach
            input: {target_position: abc}
          - id: b
            behavior: reach
            input: {speed_scale: 0.5}
          - id: c
            behavior: home
            input: {speed_scale: 2.0}
    """,
    )
    text = "\n".join(errors)
    assert len(errors) == 4, text
    assert (
        ":3:5: step #1 (fly): behavior: unknown behavior 'fly'; available: align, calibrate" in text
    )
    assert ":6:13: step a: input.target_position: Input should be a valid tuple" in text
    assert ":9:5: step b: input.target_position: required field is missing" in text
    assert "step c: input.speed_scale: Input should be less than or equal to 1" in text


def test_bad_references(tmp_path: Path, registry: RobotRegistry) -> None:
    """Unknown step, unknown outcome field (with the fields), reference to a later step."""
    errors = _errors(
        tmp_path,
        registry,
        """
        robot: ur5
        steps:
          - id: early
            behavior: reach
            input: {target_position: "${late.final_pose}"}
          - id: find
            behavior: find_colored_object
            input: {cloud_file: x.npy, color: red}
          - behavior: reach
            input: {target_position: "${find.position}"}
          - behavior: reach
            input: {target_position: "${nowhere.position}"}
          - id: late
            behavior: home
    """,
    )
    text = "\n".join(errors)
    assert "refers to step 'late', which runs later (#5)" in text
    assert "${find.position}: step 'find': the outcome has no field 'position'; fields:" in text
    assert "position_world" in text
    assert "${nowhere.position}: no earlier step 'nowhere' (earlier step ids: early, find" in text


def test_unknown_robot_skill_and_world_object(tmp_path: Path, registry: RobotRegistry) -> None:
    """The robot, a skill and a world object that do not exist are each named."""
    errors = _errors(
        tmp_path,
        registry,
        """
        robot: ur10
        steps:
          - behavior: reach
            input: {target_position: [0.3, 0, 0.2], skill: wave}
          - behavior: reach
            input: {target_position: "${world.objects.ball.pose.position}"}
    """,
    )
    text = "\n".join(errors)
    assert "robot: unknown robot 'ur10'; available: baxter, hp3jc, ur5" in text
    assert "input.skill: unknown skill" in text and "'wave'" in text
    assert "world has no 'ball' (objects: (none))" in text


def test_unreachable_literal_target_is_caught_before_motion(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """A literal target beyond the chosen robot's reach is an error for that robot only (not
    right beside the UR5's base, where every solution folds its wrist into its shoulder)."""
    text = """
        steps:
          - behavior: reach
            input: {target_position: [0.7, 0.25, 0.15]}
    """
    errors = _errors(tmp_path, registry, text, robot="hp3jc")
    assert len(errors) == 1 and "is out of hp3jc's reach within its joint limits" in errors[0]
    assert _errors(tmp_path, registry, text, robot="ur5") == []


def test_for_each_lists_and_grids(tmp_path: Path, registry: RobotRegistry) -> None:
    """A grid expands to every combination; a path into a list item that is not there is an
    error naming the variable."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        steps:
          - behavior: reach
            for_each: {grid: {x: [0.3, 0.35, 0.4], y: [-0.05, 0.05], z: [0.1, 0.2, 0.3]}}
            input: {target_position: "${item}"}
          - behavior: reach
            for_each: {var: p, values: [[0.3, 0.0, 0.2]]}
            input: {target_position: "${p.w}"}
    """,
    )
    loaded = load(path)
    items = items_of(loaded.sequence.steps[0])
    assert len(items) == 18 and items[0] == {"x": 0.3, "y": -0.05, "z": 0.1}
    errors = [str(e) for e in validate(loaded, registry)]
    assert len(errors) == 1 and errors[0].endswith(
        ":8:5: step #2 (reach): input: ${p} has no 'w'"
    ), errors


def test_grid_axis_reference_is_checked(tmp_path: Path, registry: RobotRegistry) -> None:
    """${item.q} for a grid without an axis q names the axes."""
    errors = _errors(
        tmp_path,
        registry,
        """
        robot: ur5
        steps:
          - behavior: reach
            for_each: {grid: {x: [0.3], y: [0.0]}}
            input: {target_position: ["${item.x}", "${item.q}", 0.2]}
    """,
    )
    assert any("the grid has no axis 'q'; axes: x, y" in e for e in errors), errors
