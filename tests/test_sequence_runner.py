"""Running sequences: references, for_each, on_failure, interruption, results, examples."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.reach import Reach
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.runner import run_sequence

from robobasis.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "sequences"


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(text).lstrip())
    return path


@pytest.mark.parametrize("robot", ["hp3jc", "ur5", "baxter"])
@pytest.mark.parametrize("example", sorted(p.name for p in EXAMPLES.glob("*.yaml")))
def test_examples_run_on_every_robot(
    registry: RobotRegistry, connected: Any, robot: str, example: str, tmp_path: Path
) -> None:
    """Each example sequence succeeds on each built-in robot (run from a copy, so that
    what a file writes, a learned skill, stays out of the repository)."""
    connected(robot)
    copy = tmp_path / example
    copy.write_text((EXAMPLES / example).read_text())
    (tmp_path / "data").symlink_to(EXAMPLES / "data")
    result = run_sequence(copy, registry, robot, progress=lambda _: None)
    assert result.status == "succeeded", [s for s in result.steps if s.status != "succeeded"]


def test_references_carry_outcomes_forward(registry: RobotRegistry, connected: Any) -> None:
    """reach to ${find.position_world} plus an offset ends there (the example's second step)."""
    robot = connected("ur5")
    result = run_sequence(
        EXAMPLES / "calibrate_find_reach_home.yaml", registry, "ur5", progress=lambda _: None
    )
    find = next(s for s in result.steps if s.id == "find").outcome
    above = next(s for s in result.steps if s.id == "above").outcome
    assert above is not None and find is not None
    assert np.allclose(
        above["final_pose"]["position"], np.add(find["position_world"], [0, 0, 0.08]), atol=1e-4
    )
    assert robot.state() is not None


def test_a_rejected_file_moves_nothing(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """An invalid file raises before the first step; the robot's joints are unchanged."""
    robot = connected("ur5")
    before = robot.state().joints.copy()
    path = _file(
        tmp_path,
        """
        robot: ur5
        steps:
          - behavior: reach
            input: {target_position: [0.3, 0.0, 0.2]}
          - behavior: reach
            input: {target_position: [0.3, 0.0]}
    """,
    )
    with pytest.raises(SequenceInvalid):
        run_sequence(path, registry, progress=lambda _: None)
    assert np.array_equal(robot.state().joints, before)


FAILING = """
    robot: ur5
    steps:
      - id: here
        behavior: reach
        input: {target_position: [0.3, 0.0, 0.2]}
      - id: far
        behavior: reach
        input:
          target_position: "${here.final_pose.position}"
          target_offset: [3.0, 0.0, 0.0]
        on_failure: ON_FAILURE
      - behavior: home
"""


def test_on_failure_stop_stops_there(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """A failing step with on_failure: stop ends the run there, recorded, robot stopped."""
    connected("ur5")
    result = run_sequence(
        _file(tmp_path, FAILING.replace("ON_FAILURE", "stop")), registry, progress=lambda _: None
    )
    assert result.status == "failed" and result.stopped_at == "far"
    assert result.reason.startswith("unreachable") and len(result.steps) == 2


def test_on_failure_continue_and_retry(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """continue goes on to home (the run still counts as failed); retry: 2 tries three times."""
    connected("ur5")
    result = run_sequence(
        _file(tmp_path, FAILING.replace("ON_FAILURE", "continue")),
        registry,
        progress=lambda _: None,
    )
    assert (
        result.status == "failed"
        and result.stopped_at is None
        and result.steps[-1].behavior == "home"
    )
    result = run_sequence(
        _file(tmp_path, FAILING.replace("ON_FAILURE", "{retry: 2}")),
        registry,
        progress=lambda _: None,
    )
    assert [s.attempt for s in result.steps if s.id == "far"] == [1, 2, 3]


def test_ctrl_c_stops_the_robot_and_records_where(
    tmp_path: Path, registry: RobotRegistry, connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A KeyboardInterrupt during a step stops the robot; the results say where."""
    connected("ur5")
    calls = {"n": 0}
    original = Reach._run

    def interrupted(self, robot, world, inputs):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return original(self, robot, world, inputs)

    monkeypatch.setattr(Reach, "_run", interrupted)
    results = tmp_path / "results.json"
    result = run_sequence(
        _file(tmp_path, FAILING.replace("ON_FAILURE", "stop")),
        registry,
        results=results,
        progress=lambda _: None,
    )
    assert result.status == "interrupted" and result.stopped_at == "far"
    assert json.loads(results.read_text())["status"] == "interrupted"


def test_cli_validate_and_run_exit_codes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """validate prints one line per error and exits 2; run exits 1 when a step failed."""
    bad = _file(tmp_path, "robot: ur5\nsteps:\n  - behavior: fly\n  - behavior: walk\n")
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("unknown behavior") == 2 and "2 error(s); nothing was run" in err
    failing = _file(tmp_path, FAILING.replace("ON_FAILURE", "stop"))
    out = tmp_path / "r.json"
    assert main(["run", str(failing), "--json", str(out)]) == 1
    assert json.loads(out.read_text())["stopped_at"] == "far"
    assert main(["validate", str(EXAMPLES / "reach_and_align.yaml"), "--robot", "baxter"]) == 0


def test_a_stopped_motion_ends_the_sequence_despite_continue_and_retry(
    tmp_path: Path, registry: RobotRegistry, connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """stop() from another thread during the first item of a for_each step with
    on_failure {retry: 2} ends the run there: interrupted, one record, no retry, no next item."""
    import threading
    import time

    robot = connected("ur5")
    monkeypatch.setattr(robot.executor, "real_time", True)  # undone after the test
    path = _file(
        tmp_path,
        """
        robot: ur5
        steps:
          - id: grid
            behavior: reach
            for_each: {grid: {x: [0.30, 0.36]}}
            input:
              target_position: ["${item.x}", -0.25, 0.35]
              orientation: [1, 0, 0, 0]
              speed_scale: 0.2
            on_failure: {retry: 2}
          - behavior: home
        """,
    )

    def stop_when_moving() -> None:
        while not robot.executor.moving:
            time.sleep(0.001)
        time.sleep(0.1)
        robot.executor.stop()

    stopper = threading.Thread(target=stop_when_moving, daemon=True)
    stopper.start()
    result = run_sequence(path, registry, progress=lambda _: None)
    stopper.join(10)
    assert result.status == "interrupted" and result.stopped_at == "grid"
    assert [(s.reason, s.attempt) for s in result.steps] == [("stopped", 1)]
    assert "stop() was called" in result.reason


GRID = """
robot: ur5
steps:
  - behavior: reach
    for_each: {grid: {x: [0.30, 0.33, 0.36, 0.39], y: [-0.1, 0.0, 0.1], z: [0.1, 0.15, 0.2]}}
    input: {target_position: ["${item.x}", "${item.y}", "${item.z}"], orientation: [1, 0, 0, 0]}
"""


def test_results_stream_as_steps_finish_and_a_killed_run_keeps_them(tmp_path: Path) -> None:
    """kill -9 of `run --json FILE` mid-run: FILE.partial.jsonl holds every finished step as a
    valid JSON line; a run that ends writes FILE and removes the partial file."""
    import signal
    import subprocess
    import sys
    import time

    path = _file(tmp_path, GRID)
    results = tmp_path / "results.json"
    partial = tmp_path / "results.json.partial.jsonl"
    argv = [sys.executable, "-m", "robobasis.cli", "run", str(path), "--json", str(results)]
    run = subprocess.Popen([*argv, "--executor", "pybullet"], stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not (partial.is_file() and partial.read_text().count("\n") >= 3):
        assert time.monotonic() < deadline and run.poll() is None
        time.sleep(0.02)
    run.send_signal(signal.SIGKILL)
    run.wait()
    lines = partial.read_text().splitlines()
    steps = [json.loads(line) for line in lines if line.endswith("}")]
    assert len(steps) >= 3 and all(s["status"] == "succeeded" for s in steps)
    assert not results.exists()
    assert subprocess.run(argv, stdout=subprocess.DEVNULL).returncode == 0
    assert json.loads(results.read_text())["status"] == "succeeded" and not partial.exists()


def test_a_folder_as_results_file_is_refused_before_any_motion(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """--json pointing at a folder is refused before the first motion (it was found after all
    motions ran, and the results were lost)."""
    from robobasis.core.errors import ConfigError

    robot = connected("ur5")
    before = robot.state().joints.copy()
    (tmp_path / "out").mkdir()
    with pytest.raises(ConfigError, match=r"out: a folder; give --json a file name"):
        run_sequence(_file(tmp_path, GRID), registry, results=tmp_path / "out")
    assert np.array_equal(robot.state().joints, before)


TWO_ROBOTS = """
robot: ur5
steps:
  - id: ur5_reach
    behavior: reach
    input: {target_position: [0.35, 0.05, 0.15], orientation: [1.0, 0.0, 0.0, 0.0]}
  - id: baxter_reach
    robot: baxter
    behavior: reach
    input:
      target_position: "${ur5_reach.final_pose.position}"
      target_offset: [0.0, 0.0, 0.05]
      orientation: [1.0, 0.0, 0.0, 0.0]
  - behavior: home
"""


def test_steps_name_their_robot_in_one_shared_world(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """A step with robot: runs on that robot; the others on the file's. Baxter reaches 5 cm
    above where the UR5's tool ended (world frame), the UR5 goes home, each record says
    which robot ran it."""
    ur5, baxter = connected("ur5"), connected("baxter")
    result = run_sequence(_file(tmp_path, TWO_ROBOTS), registry, progress=lambda _: None)
    assert result.status == "succeeded", result.steps
    assert [s.robot for s in result.steps] == ["ur5", "baxter", "ur5"]
    ur5_end = result.steps[0].outcome["final_pose"]["position"]  # type: ignore[index]
    assert np.allclose(
        baxter.state().tool_in_world.translation, np.add(ur5_end, [0, 0, 0.05]), atol=1e-4
    )
    assert np.allclose(ur5.state().joints, ur5.home, atol=1e-6)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            TWO_ROBOTS.replace("robot: baxter", "robot: baxtor"),
            "task.yaml:7:5: step baxter_reach: robot: unknown robot 'baxtor'; available: baxter,",
        ),
        (
            "steps:\n  - {robot: ur5, behavior: home}\n  - behavior: home\n",
            "no robot: give robot: in the file (or in this step) or --robot NAME",
        ),
        (
            "steps:\n"
            "  - {robot: baxter, behavior: reach, input: {target_position: [0.7, 0, 0.3]}}\n"
            "  - {robot: hp3jc, behavior: reach, input: {target_position: [0.7, 0, 0.3]}}\n",
            "task.yaml:3:45: step #2 (reach): input.target_position: target (+0.7000, +0.0000, "
            "+0.3000) m (world) is out of hp3jc's reach",
        ),
    ],
)
def test_a_step_s_robot_is_validated_with_its_checks(
    tmp_path: Path, registry: RobotRegistry, text: str, expected: str
) -> None:
    """An unknown step robot is reported at its key; a step without robot needs the file's;
    a step's behavior is checked on its own robot (one target, within Baxter's reach, not
    the HP3JC's: one problem, on the HP3JC's step)."""
    with pytest.raises(SequenceInvalid) as caught:
        run_sequence(_file(tmp_path, text), registry, progress=lambda _: None)
    messages = [str(e) for e in caught.value.errors]
    assert len(messages) == 1 and expected in messages[0], messages


def test_a_file_whose_steps_all_name_their_robot_needs_no_default(
    tmp_path: Path, registry: RobotRegistry, connected: Any
) -> None:
    """No robot: at the top, but every step names one: valid, and it runs."""
    connected("ur5")
    connected("hp3jc")
    path = _file(
        tmp_path, "steps:\n  - {robot: ur5, behavior: home}\n  - {robot: hp3jc, behavior: home}\n"
    )
    result = run_sequence(path, registry, progress=lambda _: None)
    assert result.status == "succeeded" and [s.robot for s in result.steps] == ["ur5", "hp3jc"]


SHARED_TABLE = """
robots:
  hp3jc: {other_robots: true}
  ur5: {other_robots: true}
x-over-the-table: &over {target_position: [0.36, 0.0, 0.15], orientation: [1.0, 0.0, 0.0, 0.0]}
steps:
  - {id: first, robot: ur5, behavior: reach, input: {<<: *over, path: joint}}
  - {id: blocked, robot: hp3jc, behavior: reach, input: *over, on_failure: continue}
  - {robot: ur5, behavior: home, input: {configuration: park}}
  - {id: after, robot: hp3jc, behavior: reach, input: *over}
"""


def test_a_file_s_robots_see_each_other_as_it_runs_them(
    tmp_path: Path, registry: RobotRegistry
) -> None:
    """other_robots on in the file: the UR5 reaches over the table while the HP3JC has not
    run yet (it rests parked; connected at home, its tool would stand 16 cm above that point);
    the HP3JC's reach to the same point is then refused naming a UR5 link, and succeeds
    once the UR5 has parked. The registry's robots are not touched (Baxter, which the file
    does not name, is one of them: disconnected first, it rests at home, off the table)."""
    for name in registry.names:
        registry.robot(name).executor.disconnect()  # where earlier tests left them
    result = run_sequence(_file(tmp_path, SHARED_TABLE), registry, progress=lambda _: None)
    by_id = {s.id: s for s in result.steps if s.id}
    assert by_id["first"].status == "succeeded", by_id["first"].outcome
    blocked = by_id["blocked"]
    assert (blocked.status, blocked.reason) == ("refused", "collision")
    assert "/ ur5." in str(blocked.outcome["message"])  # type: ignore[index]
    assert by_id["after"].status == "succeeded", by_id["after"].outcome
    assert registry.robot("ur5").config.collision.other_robots is False


def test_a_robot_the_file_leaves_alone_sees_the_file_s_others(tmp_path: Path) -> None:
    """plugins.toml turns other_robots on for the UR5; the file sets up only the HP3JC (a
    copy of the registry's): the UR5 sees that copy where the file has put it, so its reach
    to the HP3JC's tool is refused naming an HP3JC link."""
    plugins = tmp_path / "plugins.toml"
    plugins.write_text(
        (EXAMPLES.parent / "plugins.toml").read_text()
        + "\n[robots.ur5.collision]\nother_robots = true\n"
    )
    registry = RobotRegistry.load(plugins)
    text = """
    robots:
      hp3jc: {executor: kinematic}
    x-over-the-table: &over {target_position: [0.36, 0.0, 0.15], orientation: [1.0, 0.0, 0.0, 0.0]}
    steps:
      - {robot: hp3jc, behavior: reach, input: *over}
      - {id: blocked, robot: ur5, behavior: reach, input: {<<: *over, path: joint}}
    """
    result = run_sequence(_file(tmp_path, text), registry, progress=lambda _: None)
    blocked = next(s for s in result.steps if s.id == "blocked")
    assert (blocked.status, blocked.reason) == ("refused", "collision")
    assert "/ hp3jc." in str(blocked.outcome["message"])  # type: ignore[index]


def test_a_robot_that_cannot_be_stopped_leaves_the_others_stopped(
    tmp_path: Path, registry: RobotRegistry, connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C in a run of two robots, one of whose stop fails (its connection lost): the
    other is still stopped, the run ends interrupted, and the results say which stop failed."""
    from robobasis.core.execution.errors import ExecutorFault
    from robobasis.core.execution.executor import KinematicExecutor

    connected("ur5")
    connected("hp3jc")
    stopped: list[str] = []
    original_stop = KinematicExecutor.stop

    def stop(self: KinematicExecutor) -> None:
        if self.model.name == "hp3jc":
            raise ExecutorFault("the simulation of hp3jc is not running", None)
        stopped.append(self.model.name)
        original_stop(self)

    def interrupted(self, robot, world, inputs):  # type: ignore[no-untyped-def]
        raise KeyboardInterrupt

    monkeypatch.setattr(KinematicExecutor, "stop", stop)
    monkeypatch.setattr(Reach, "_run", interrupted)
    task = "robot: hp3jc\nsteps:\n  - behavior: home\n    robot: ur5\n  - behavior: reach\n"
    task += "    input: {target_position: [0.3, 0.0, 0.2]}\n"
    result = run_sequence(_file(tmp_path, task), registry, progress=lambda _: None)
    assert result.status == "interrupted"
    assert "ur5" in stopped
    assert result.reason == (
        "interrupted (Ctrl-C); stopping failed: the simulation of hp3jc is not running"
    )
