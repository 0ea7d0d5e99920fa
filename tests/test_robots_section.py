"""A task file's robots: and simulation: sections: robots set up for the file, each robot on
pybullet with the scene in its own simulation, and x- keys for what steps share."""

from __future__ import annotations

import multiprocessing
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.runner import run_sequence
from robobasis.core.tasks.validation import prepare
from robobasis.schemas.outcome import BehaviorOutcome


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(text).lstrip())
    return path


def _problems(path: Path, registry: RobotRegistry) -> list[str]:
    with pytest.raises(SequenceInvalid) as caught:
        prepare(path, registry)
    return [str(p).removeprefix(f"{path}:") for p in caught.value.errors]


def test_a_robots_entry_places_a_copy_and_leaves_the_registrys_robot(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """base_pose and floor apply to the file's robot; the registry's stays as plugins.toml
    places it."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        robots:
          ur5: {base_pose: {position: [1.0, 0.5, 0.0]}, floor: false}
        steps:
          - behavior: home
        """,
    )
    configured = registry.robot("ur5").world_T_base.copy()
    robot = prepare(path, registry).robots["ur5"]
    expected = np.eye(4)
    expected[:3, 3] = [1.0, 0.5, 0.0]
    assert np.allclose(robot.world_T_base.homogeneous, expected)
    assert robot.config.collision.floor is False
    assert registry.robot("ur5").world_T_base.isApprox(configured)
    assert registry.robot("ur5").config.collision.floor is True


def test_an_unknown_robot_or_executor_is_named_at_its_line(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """An entry for an unknown robot and an unknown executor each give one problem at their
    line, with the valid names."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        robots:
          nosuch: {executor: pybullet}
          ur5: {executor: gazebo}
        steps:
          - behavior: home
          - {robot: ur5, behavior: home}
        """,
    )
    problems = _problems(path, registry)
    assert len(problems) == 2  # the executor once, however many steps use the robot
    assert problems[0].startswith("3:3: robots.nosuch: unknown robot 'nosuch'; available: ")
    assert problems[1] == (
        "4:9: robots.ur5.executor: robot 'ur5': unknown executor 'gazebo'; available: "
        "kinematic, pybullet"
    )


def test_a_camera_step_on_a_robot_without_a_simulation_is_refused(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """capture, a calibration sweep and place_object on the kinematic executor: each is a
    problem before anything moves, saying what the step needs."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        simulation:
          objects: {cube: {pose: {position: [0.36, 0.0, 0.025]}}}
          camera: {eye: [0.35, -1.15, 1.05], target: [0.33, 0.0, 0.12]}
        steps:
          - {behavior: find_colored_object, input: {capture: true, color: red}}
          - behavior: calibrate
            input: {sweep: {stations: [[0.3, 0, 0.1], [0.3, 0.1, 0.1], [0.4, 0, 0.2]]}}
          - {behavior: place_object, input: {object_id: cube, position: [0.3, 0.0, 0.025]}}
        """,
    )
    problems = _problems(path, registry)
    assert len(problems) == 3
    assert "input.capture: ur5 has no camera to capture with" in problems[0]
    assert "input.sweep: ur5 has no camera to look at the marker" in problems[1]
    assert (
        "ur5 has no simulated scene: place_object needs the robot on the pybullet" in (problems[2])
    )


def test_x_keys_hold_anchors_and_are_ignored(tmp_path: Path, registry: RobotRegistry) -> None:
    """A top-level x- key is the file's own (its anchor is used by two steps); any other
    unknown key is still an error."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        x-above: &above {target_position: [0.35, 0.05, 0.2], orientation: [1, 0, 0, 0]}
        steps:
          - {behavior: reach, input: *above}
          - {behavior: reach, input: {<<: *above, path: joint}}
        """,
    )
    loaded = prepare(path, registry).loaded
    assert [s.input["target_position"] for s in loaded.sequence.steps] == [[0.35, 0.05, 0.2]] * 2
    path.write_text(path.read_text().replace("x-above", "above"))
    assert "2:1: above: unknown field;" in _problems(path, registry)[0]


def test_a_simulated_run_sees_its_scene_and_ends_its_simulations(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """On pybullet with a scene: the cube is placed, seen by the camera where it was put
    (within 6 mm, with the camera's true pose given), reached above; on_outcome gets the
    recorded trajectory the records leave out; the file's simulations end with the run."""
    path = _file(
        tmp_path,
        """
        robot: ur5
        robots: {ur5: {executor: pybullet}}
        simulation:
          objects: {cube: {pose: {position: [0.36, 0.0, 0.025]}, color: yellow}}
          camera: {eye: [0.35, -1.15, 1.05], target: [0.33, 0.0, 0.12]}
        steps:
          - id: place
            behavior: place_object
            input: {object_id: cube, position: [0.40, 0.05, 0.025]}
          - id: found
            behavior: find_colored_object
            input: {capture: true, color: yellow, shape: cube, size: 0.05, camera_pose: CAMERA}
          - id: above
            behavior: reach
            input:
              target_position: "${found.position_world}"
              target_offset: [0, 0, 0.1]
              orientation: [1, 0, 0, 0]
              record_trajectory: true
        """,
    )
    from robobasis.core.kinematics.frames import pose_from_se3
    from robobasis.core.perception.camera import look_at

    camera = pose_from_se3(look_at(np.array([0.35, -1.15, 1.05]), np.array([0.33, 0.0, 0.12])))
    path.write_text(path.read_text().replace("CAMERA", str(camera.model_dump(mode="json"))))
    before = len(multiprocessing.active_children())
    seen: dict[str, BehaviorOutcome] = {}

    def keep(record: Any, outcome: BehaviorOutcome, robot: Any) -> None:
        assert robot.name == record.robot and robot.executor.name == "pybullet"
        seen[record.id] = outcome

    result = run_sequence(path, registry, progress=lambda _: None, on_outcome=keep)
    assert result.status == "succeeded", result.steps
    found = seen["found"].position_world  # type: ignore[attr-defined]
    assert np.linalg.norm(np.array(found) - [0.40, 0.05, 0.025]) < 6e-3
    assert seen["above"].trajectory is not None  # type: ignore[attr-defined]
    assert result.steps[-1].outcome is not None and "trajectory" not in result.steps[-1].outcome
    assert result.executor == "pybullet"
    assert len(multiprocessing.active_children()) <= before
    assert registry.robot("ur5").executor.name == "kinematic"  # the registry's is untouched


def test_a_file_robot_that_runs_no_step_is_not_the_runs_robot(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """When every step names its robot, the results name the first step's robot and its
    executor (the file's robot: runs nothing, and is not connected for it)."""
    path = _file(
        tmp_path,
        """
        robot: baxter
        robots: {ur5: {floor: false}}
        steps:
          - {robot: ur5, behavior: home}
        """,
    )
    result = run_sequence(path, registry, progress=lambda _: None)
    assert (result.status, result.robot, result.executor) == ("succeeded", "ur5", "kinematic")


@pytest.mark.parametrize(
    ("camera", "message"),
    [
        (
            "{eye: [0.3, 0.0, 1.0], target: [0.3, 0.0, 1.0]}",
            "eye and target are the same point [0.3, 0.0, 1.0]",
        ),
        (
            "{eye: [0.3, 0.0, 1.0], target: [0.3, 0.0, 0.0]}",
            "the camera looks straight up or down: image up is undefined; move the target "
            "sideways a little",
        ),
    ],
)
def test_a_camera_that_cannot_look_is_refused_at_its_line(
    tmp_path: Path, registry: RobotRegistry, camera: str, message: str
) -> None:
    """A simulated camera without a direction, or looking along the vertical (image up
    undefined), is refused where it stands, saying why."""
    path = _file(
        tmp_path,
        f"""
        robot: ur5
        simulation:
          camera: {camera}
        steps:
          - behavior: home
        """,
    )
    problems = _problems(path, registry)
    assert problems == [f"3:3: simulation.camera: {message}"], problems
