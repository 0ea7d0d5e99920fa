"""The main job end to end in pybullet, from its task file: calibrate, find, teach, transfer,
report."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.home import Home
from robobasis.core.errors import ConfigError
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.config import load_embedded_config
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import load_plugins
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.replay.html import unpack
from robobasis.schemas.home import HomeInput, HomeOutcome
from robobasis.schemas.world import World

from robobasis.thesis import li2016, main_job
from robobasis.thesis.errors import ThesisRunFailed

from ._replays import payload
from ._signals import default_sigint


@pytest.fixture(scope="module")
def job(
    registry: RobotRegistry, tmp_path_factory: pytest.TempPathFactory
) -> tuple[main_job.MainJob, Path]:
    run_dir = tmp_path_factory.mktemp("run")
    return main_job.run(registry, run_dir, progress=lambda _: None), run_dir


def test_students_find_and_reach_every_new_place(job: tuple[main_job.MainJob, Path]) -> None:
    """UR5 and Baxter reach all 9 new cube places within 5 mm of the true target, perception
    and calibration included (the thesis's 40-49 and 15-88 mm measured the assigned goal, not
    like for like); every calibration within 2 mm."""
    result, _ = job
    for goal in (g for student in result.students for g in student.goals):
        # the thesis's measure, against the goal given, and the triangle with perception
        assert goal.goal_error_mm is not None and goal.goal_error_mm < 1.0, goal.label
        assert goal.error_mm is not None and goal.perception_mm is not None
        assert goal.error_mm <= goal.goal_error_mm + goal.perception_mm + 1e-9
    assert result.teacher_calibration.position_error_mm < 2.0
    for student in result.students:
        assert student.calibration.position_error_mm < 2.0, student.robot
        assert len(student.goals) == 9
        for goal in student.goals:
            assert goal.status == "succeeded", (student.robot, goal)
            assert goal.error_mm is not None
            assert goal.error_mm < 5.0


def test_the_calibrations_are_the_sweeps_of_the_file(job: tuple[main_job.MainJob, Path]) -> None:
    """Every robot calibrated from its own sweep of 30 stations; a station left out (Baxter
    cannot reach some) is counted and said why."""
    result, _ = job
    calibrations = [result.teacher_calibration, *(s.calibration for s in result.students)]
    for calibration in calibrations:
        outcome = calibration.outcome
        assert calibration.observations + len(outcome.skipped) == 30
        assert all(": " in why for why in outcome.skipped)
    assert result.teacher_calibration.observations == 30
    assert main_job.describe(result.teacher_calibration).startswith(
        "30 observations, RMS residual "
    )


def test_a_file_without_the_reports_steps_is_refused_before_it_runs(
    registry: RobotRegistry, tmp_path: Path
) -> None:
    """A task file that lacks a step the report reads is refused before any motion, naming
    what it lacks; the run folder is not made."""
    task = tmp_path / "task.yaml"
    task.write_text("robot: ur5\nsteps:\n  - {id: skill, behavior: home}\n")
    with pytest.raises(ConfigError) as caught:
        main_job.run(registry, tmp_path / "run", progress=lambda _: None, task=task)
    assert str(caught.value) == (
        f"{task}: the main job's report reads steps by their ids, and this file lacks a "
        "simulation: camera, step 'demonstration', step 'calibration_ROBOT' "
        "(sequences/thesis/main_job.yaml's header lists them)"
    )
    assert not (tmp_path / "run").exists()


def test_report_and_plots_are_written(job: tuple[main_job.MainJob, Path]) -> None:
    """The run folder holds report.md with both tables and the two PNG plots."""
    result, run_dir = job
    report = main_job.write_report(result, run_dir)
    text = report.read_text()
    assert "thesis Table 5.2" in text and "thesis Table 5.3" in text
    assert "| error (mm) | vs given goal (mm) | perception (mm) |" in text
    for table in (li2016.tables().table_5_2, li2016.tables().table_5_3):  # quoted from the data
        quoted = li2016.quoted_range_mm(table)
        assert f"(the thesis: {quoted} mm against its assigned goals, without perception)" in text
    for name in ("paths.png", "errors.png"):
        assert (run_dir / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (run_dir / "skills" / "reach_colored_object.skill.json").is_file()


def test_the_replay_shows_the_teacher_demonstrating_and_the_students_reaching(
    job: tuple[main_job.MainJob, Path],
) -> None:
    """replay.html beside the report, opened in headless Chromium at two moments of the
    HP3JC's demonstration and of a UR5 and a Baxter reach of the cube: the robot is drawn
    (its pixels differ from the same view with the robots hidden) and it has moved between
    the two moments. The report links the replay and each goal to its reach; the
    screenshots go into the run folder."""
    from robobasis.testing.browser import changed_pixels, screenshot

    result, run_dir = job
    replay = run_dir / "replay.html"
    assert result.replay == replay and replay.is_file()
    document, _ = unpack(payload(replay.read_text()))
    steps = {s["label"]: s for s in document["steps"]}
    for robot, label in (
        ("hp3jc", "demonstration"),
        ("ur5", "test_ur5_1"),
        ("baxter", "test_baxter_1"),
    ):
        start, end = steps[label]["start"], steps[label]["end"]
        others = ",".join(r for r in document["robots"] if r != robot)
        shots = {}
        for name, t, hide in (
            ("early", 0.2, others),
            ("late", 0.8, others),
            ("none", 0.2, "robots"),
        ):
            at = start + t * (end - start)
            url = f"{replay.as_uri()}#t={at:.3f}&panel=0&hide={hide}"
            shots[name] = screenshot(url, run_dir / f"replay_{label}_{name}.png")
        assert changed_pixels(shots["early"], shots["none"]) > 1000, label  # the robot is drawn
        assert changed_pixels(shots["late"], shots["none"]) > 1000, label
        assert changed_pixels(shots["early"], shots["late"]) > 300, label  # and it moved
    animation = next(c for c in document["commands"] if c["type"] == "set_animation")
    (cube,) = [a for a in animation["animations"] if a["path"] == "/robobasis/objects/cube"]
    keyed = np.array([key["value"] for key in cube["clip"]["tracks"][0]["keys"]])
    for goal in (g for student in result.students for g in student.goals):  # every place
        placed = goal.true_target - np.array([0.0, 0.0, 0.075])  # the file's target_offset
        assert np.min(np.linalg.norm(keyed - placed, axis=1)) < 1e-4, goal.label
    text = main_job.write_report(result, run_dir).read_text()
    assert "[replay.html](replay.html)" in text
    first = result.students[0].goals[0]
    assert first.replay_time == pytest.approx(steps[f"test_{result.students[0].robot}_1"]["start"])
    assert f"[Test1](replay.html#t={first.replay_time:.3f})" in text


class _RefusingHome(Home):
    """A robot's own homing routine that reports it cannot run."""

    def _run(self, robot: Robot, world: World, inputs: HomeInput) -> HomeOutcome:
        return self.outcome(robot, "refused", "error", "native homing unavailable")


class _HomeOverride:
    @hookimpl
    def robobasis_behavior_override(self, adapter: Any, behavior: Behavior[Any, Any]) -> Any:
        return _RefusingHome() if adapter.name == "hp3jc" and behavior.name == "home" else None


def test_the_main_job_uses_an_adapters_home_override(tmp_path: Path) -> None:
    """The teacher goes home through its adapter's override: a refusing one stops the job at
    once, naming the robot and the override's message."""
    config = load_embedded_config()
    registry = RobotRegistry(config, load_plugins(config.plugins, extra=[_HomeOverride()]))
    with pytest.raises(
        ThesisRunFailed,
        match=r"the main job stopped at step #1 \(home\): error: native homing unavailable",
    ):
        main_job.run(registry, tmp_path / "run", progress=lambda _: None)


def test_ctrl_c_during_the_main_job_ends_it(tmp_path: Path) -> None:
    """SIGINT while the main job moves (calibrating the camera, many motions): the motion
    stops and the whole job ends with status 130 (a stop that only skipped one station would
    have the operator press Ctrl-C again and again)."""
    import signal
    import subprocess
    import sys
    import time

    job = subprocess.Popen(
        [sys.executable, "-m", "robobasis", "demo", "--out", str(tmp_path / "run")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    assert job.stdout is not None
    began = time.monotonic()
    for line in job.stdout:  # wait until the first robot is moving through its stations
        if "[1/" in line and "home" in line:
            break
        assert time.monotonic() - began < 120
    time.sleep(1.0)
    job.send_signal(signal.SIGINT)
    _, err = job.communicate(timeout=60)
    assert job.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
