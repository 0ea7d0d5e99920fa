"""The command line: JSON outputs, and one-line errors with the valid choices."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry

from robobasis.cli import main


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_robots_json_lists_dof_joints_and_limits(capsys: pytest.CaptureFixture[str]) -> None:
    """`robots --json` gives each robot's DoF, joint names and limits, and the failures."""
    code, out, _ = _run(capsys, "robots", "--json")
    data = json.loads(out)
    assert code == 0 and data["failed"] == []
    by_name = {r["name"]: r for r in data["robots"]}
    assert by_name["baxter"]["dof"] == 7
    assert by_name["ur5"]["joints"][0]["name"] == "shoulder_pan_joint"
    assert by_name["ur5"]["ik_solver"] == "URAnalyticIK"
    assert all(j["lower"] < j["upper"] for r in data["robots"] for j in r["joints"])


def test_fk_json_matches_the_model(
    capsys: pytest.CaptureFixture[str], registry: RobotRegistry
) -> None:
    """`fk ROBOT Q... --json` prints position, quaternion_xyzw and rotation rows."""
    q = [0.1, -1.2, 1.0, -0.4, 0.3, 0.2]
    code, out, _ = _run(capsys, "fk", "ur5", *map(str, q), "--json")
    data = json.loads(out)
    pose = registry.robot("ur5").model.fk(q)
    assert code == 0
    assert np.allclose(data["position"], pose.translation)
    assert np.allclose(data["rotation"], pose.rotation)
    assert math.isclose(sum(v * v for v in data["quaternion_xyzw"]), 1.0)


def test_fk_degrees(capsys: pytest.CaptureFixture[str]) -> None:
    """--deg reads degrees: Table 3.2 step 1 gives Table 3.3 step 1 (0, -0.405, 0.447) m."""
    code, out, _ = _run(capsys, "fk", "hp3jc", "-90", "0", "0", "0", "0", "0", "--deg", "--json")
    assert code == 0
    assert np.allclose(json.loads(out)["position"], [0.0, -0.405, 0.447], atol=1e-6)


def test_ik_json_round_trip(capsys: pytest.CaptureFixture[str], registry: RobotRegistry) -> None:
    """`ik ... --json` solves an FK pose and reports the contract's keys."""
    robot = registry.robot("baxter")
    pose = robot.model.fk(robot.home)
    from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw

    quat = matrix_to_quaternion_xyzw(pose.rotation)
    code, out, _ = _run(
        capsys,
        "ik",
        "baxter",
        "--position",
        *map(str, pose.translation),
        "--quaternion-xyzw",
        *map(str, quat),
        "--json",
    )
    data = json.loads(out)
    assert code == 0 and data["success"] and data["reason"] == "converged"
    assert set(data) >= {"success", "joints", "position_error", "rotation_error", "reason"}
    assert np.allclose(robot.model.fk(data["joints"]).translation, pose.translation, atol=1e-6)


def test_ik_unreachable_exits_non_zero(capsys: pytest.CaptureFixture[str]) -> None:
    """An unreachable target prints the failure and exits 1."""
    code, out, _ = _run(capsys, "ik", "hp3jc", "--position", "3", "0", "0", "--json")
    assert code == 1 and json.loads(out)["reason"].startswith("unreachable")


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (
            ["fk", "ur10", "0"],
            "robobasis fk: error: unknown robot 'ur10'; available: baxter, hp3jc, ur5",
        ),
        (["fk", "ur5", "0", "1"], "robobasis fk: error: ur5 has 6 joints (shoulder_pan_joint"),
        (["fk", "ur5", "a"], "robobasis fk: error: argument Q: invalid float value: 'a'"),
        (
            ["bench", "fly"],
            "robobasis bench: error: argument suite: invalid choice: 'fly' "
            "(choose from 'ik', 'kinematics', 'dmp', 'transfer', 'vision', 'sweep', 'collision', "
            "'startup', 'executor', 'targets')",
        ),
        (
            ["ik", "ur5", "--position", "0", "0", "0", "--quaternion-xyzw", "0", "0", "0", "0"],
            "robobasis ik: error: --quaternion-xyzw: quaternion_xyzw must be a unit quaternion "
            "(norm 1 ± 1e-6), got norm 0",
        ),
        (["walk"], "robobasis: error: argument command: invalid choice: 'walk'"),
    ],
)
def test_bad_arguments_give_one_line_and_a_non_zero_status(
    capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    """Each bad argument gives exactly one stderr line naming it (and the choices)."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = int(exc.code or 0)
    err = capsys.readouterr().err
    assert code != 0
    assert err.count("\n") == 1 and err.startswith(expected), err


TEACH_X = ["teach", "ur5", "--joints", "{tmp}/six.csv", "--name", "x"]
"""teach a skill x from six.csv (the tests add the timing and the bad value)."""


BAD_COMMANDS = [
    ["robots", "--plugins", "{tmp}/missing.toml"],
    ["fk", "ur5", "nan", "0", "0", "0", "0", "0"],
    ["fk", "ur5", "1", "2"],
    ["fk", "nosuch", "0"],
    ["ik", "ur5", "--position", "0.4", "0.1", "0.3", "--seed", "nan", "0", "0", "0", "0", "0"],
    ["ik", "ur5", "--position", "nan", "0", "0"],
    ["ik", "ur5", "--position", "0.4", "0.1", "0.3", "--quaternion-xyzw", "0", "0", "0", "0"],
    ["bench", "ik", "--robots", "nosuch"],
    ["bench", "ik", "--samples", "0"],
    ["bench", "ik", "--rounds", "-1"],
    ["teach", "ur5", "--joints", "{tmp}/missing.csv", "--name", "x"],
    ["teach", "ur5", "--joints", "{tmp}/six.csv", "--name", "x", "--duration", "nan"],
    ["teach", "ur5", "--joints", "{tmp}/six.csv", "--name", "x", "--rate", "0"],
    [*TEACH_X, "--duration", "1", "--kernels", "1"],
    ["teach", "ur5", "--joints", "{tmp}/six.csv", "--name", "a/b", "--duration", "1"],
    ["sweep", "{tmp}/missing.yaml"],
    ["sweep", "{tmp}/teleport.yaml", "--workers", "1"],
    ["sweep", "{tmp}/teleport.yaml", "--workers", "0"],
    ["sweep", "{tmp}/teleport.yaml", "--workers", "1000"],
    ["teach", "ur5", "--joints", "{tmp}/six.csv", "--name", "x", "--kernels", "100000"],
    ["contract", "nosuch"],
    ["validate", "{tmp}/missing.yaml"],
    ["validate", "{tmp}/fly.yaml"],
    ["run", "{tmp}/fly.yaml"],
    ["run", "{tmp}/fly.yaml", "--executor", "nosuch"],
    ["schema", "--out", "/dev/null/x"],
    ["experiments", "--tables", "5.4"],
    ["demo", "{tmp}/fly.yaml", "--out", "{tmp}/run"],
]


@pytest.mark.parametrize("argv", BAD_COMMANDS, ids=lambda argv: " ".join(argv))
def test_every_subcommand_answers_bad_values_in_one_line(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each subcommand given a bad value says so in one line (a line per problem for a task
    file) with a bad-input or failure status: never a traceback, never an internal error."""
    np.savetxt(tmp_path / "six.csv", np.zeros((5, 6)), delimiter=",")
    (tmp_path / "fly.yaml").write_text("robot: ur5\nsteps:\n  - behavior: fly\n")
    (tmp_path / "teleport.yaml").write_text("behavior: teleport\nrobots: [ur5]\ngrid: {x: [1]}\n")
    args = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's usage errors
        code = int(exc.code or 0)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert code in (1, 2), err
    assert "Traceback" not in err and "internal error" not in err, err
    if argv[0] not in ("validate", "run"):
        assert len(lines) == 1, err
    assert not (tmp_path / "run").exists() and not (Path("skills") / "x.skill.json").exists()


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["demo", "{tmp}/afile"], "{tmp}/afile:1:1: a sequence file is a mapping with steps:"),
        (["demo", "--out", "{tmp}/afile"], "error: run folder {tmp}/afile: a file, not a folder"),
        (["experiments", "--library", "{tmp}/afile"], "error: motion library {tmp}/afile: a file"),
        (
            ["experiments", "--library", "{tmp}/afile/sub"],
            "error: motion library {tmp}/afile/sub: {tmp}/afile is a file, so the folder cannot",
        ),
        ([*TEACH_X, "--duration", "1", "--library", "{tmp}/afile"], "error: motion library"),
        (["sweep", "{tmp}/grid.yaml", "--out", "{tmp}"], "a folder, not a results file"),
        (["sweep", "{tmp}/grid.yaml", "--out", "{tmp}/afile"], "already holds 1 result lines"),
        (["bench", "ik", "--samples", "0.5"], "--samples: '0.5' is not a whole number"),
        (["bench", "ik", "--rounds", "0"], "--rounds: must be a whole number > 0, got 0"),
        (["bench", "kinematics", "--peers"], "has no peers; --peers applies to: ik, dmp, vision"),
    ],
)
def test_jobs_check_their_robots_and_folders_before_any_work(
    argv: list[str], expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A job given an unknown robot, a broken task file or an output folder it cannot write
    says so in one line (a task file's problem, and the summary) before it starts: nothing
    printed on stdout, no file made or changed (not a lock file)."""
    np.savetxt(tmp_path / "six.csv", np.zeros((5, 6)), delimiter=",")
    (tmp_path / "afile").write_text("a line\n")
    (tmp_path / "grid.yaml").write_text("behavior: home\nrobots: [ur5]\ngrid: {x: [1]}\n")
    before = sorted(tmp_path.rglob("*"))
    args = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's usage errors
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert code == 2 and out == "", (out, err)
    lines = 2 if ":1:1:" in expected else 1  # a task file's problem, and its summary
    assert err.count("\n") == lines and expected.replace("{tmp}", str(tmp_path)) in err, err
    assert sorted(tmp_path.rglob("*")) == before
    assert (tmp_path / "afile").read_text() == "a line\n"


@pytest.mark.parametrize(
    "argv",
    [
        ["fk", "ur5", "nan", "0", "0", "0", "0", "0"],
        ["ik", "ur5", "--position", "0.4", "0.1", "0.3", "--seed", "nan", "0", "0", "0", "0", "0"],
    ],
)
def test_the_process_prints_one_line_and_no_traceback(argv: list[str]) -> None:
    """As a user runs it, the whole process: one line on stderr, exit status 2."""
    done = subprocess.run(
        [sys.executable, "-m", "robobasis", *argv], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "robobasis " + argv[0] + ": error: ur5: joint values must be finite, got "
        "[nan, 0.0, 0.0, 0.0, 0.0, 0.0]"
    ]


def test_the_console_entry_exits_with_main_s_status_after_the_usual_exit_work(
    tmp_path: Path,
) -> None:
    """entry() (the console script, python -m robobasis) leaves the command's objects out of
    the shutdown collections, and still runs atexit handlers and weakref finalizers, writes
    its output whole, and exits with main()'s status; odd entries of sys.modules (not a
    module, a lazy module whose __getattr__ raises) do not upset its look for nanobind."""
    probe = (
        "import atexit, gc, sys, types, weakref\n"
        "sys.modules['not_a_module'] = 42\n"
        "lazy = types.ModuleType('lazy')\n"
        "lazy.__getattr__ = lambda name: 1 / 0\n"
        "sys.modules['lazy'] = lazy\n"
        "class Held: pass\n"
        "held = Held()\n"
        f"weakref.finalize(held, lambda: open({str(tmp_path / 'finalized')!r}, 'w').close())\n"
        "atexit.register(lambda: sys.stderr.write(f'frozen {gc.get_freeze_count() > 0}\\n'))\n"
        "sys.argv = ['robobasis', *sys.argv[1:]]\n"
        "from robobasis.cli import entry\n"
        "entry()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, "fk", "ur5", "0", "0", "0", "0", "0", "0", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert len(json.loads(done.stdout)["position"]) == 3  # flushed whole
    assert done.stderr.strip().splitlines()[-1] == "frozen True"
    assert (tmp_path / "finalized").exists()
    failed = subprocess.run(
        [sys.executable, "-c", probe, "fk", "no_such_robot", "0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert failed.returncode == 2 and "no_such_robot" in failed.stderr


def test_a_command_that_loaded_ompl_exits_the_usual_way_without_leak_reports() -> None:
    """After a command that loaded OMPL (nanobind), entry() freezes nothing, so nanobind's
    teardown finds its objects freed and prints no leak report."""
    probe = (
        "import atexit, gc, sys\n"
        "import ompl.base\n"
        "space = ompl.base.RealVectorStateSpace(2)\n"
        "atexit.register(lambda: sys.stderr.write(f'frozen {gc.get_freeze_count()}\\n'))\n"
        "sys.argv = ['robobasis', 'fk', 'ur5', '0', '0', '0', '0', '0', '0']\n"
        "from robobasis.cli import entry\n"
        "entry()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "frozen 0" in done.stderr and "leaked" not in done.stderr


def test_an_internal_error_is_one_line_and_logged_with_its_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bug (an exception that is no RobobasisError) is one line on stderr naming the log
    file, exit status 3; the traceback is in the log file, and on stderr with --debug."""
    from robobasis.cli import robots

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))

    def broken(args: Any) -> int:
        raise ZeroDivisionError("deliberately broken for the test")

    monkeypatch.setattr(robots, "cmd_robots", broken)
    code = main(["robots"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(lines) == 1
    assert "internal error in `robobasis robots`: ZeroDivisionError" in lines[0]
    log = (tmp_path / "robobasis" / "robobasis.log").read_text()
    assert "Traceback" in log and "deliberately broken" in log
    code = main(["robots", "--debug"])
    assert code == 3 and "Traceback" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (
            ["sweep", "{tmp}/one.yaml", "--workers", "1000"],
            "the sweep's workers (--workers): 1000 workers, above the bound of 64 workers; set "
            "ROBOBASIS_MAX_WORKERS to allow more",
        ),
        (
            [*TEACH_X, "--duration", "1", "--kernels", "100000"],
            "n_kernels",
        ),
    ],
)
def test_oversized_requests_are_refused_naming_the_bound(
    argv: list[str], expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--workers 1000 on a one-point sweep and --kernels 100000 are refused at once (they hung
    or tried to allocate 74.5 GiB), saying the value and the bound."""
    np.savetxt(tmp_path / "six.csv", np.zeros((5, 6)), delimiter=",")
    (tmp_path / "one.yaml").write_text("behavior: home\nrobots: [ur5]\ngrid: {x: [1]}\n")
    code = main([a.replace("{tmp}", str(tmp_path)) for a in argv])
    err = capsys.readouterr().err
    assert code == 2 and expected in err, err
    if "kernels" in expected:
        assert "less than or equal to 1000" in err, err


def test_teach_refuses_to_replace_a_skill_without_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Teaching 'wave' twice: the second run fails in one line naming --force and keeps the
    first file; with --force it replaces it."""
    np.savetxt(tmp_path / "six.csv", np.linspace(0.0, 0.3, 30)[:, None] * np.ones(6), delimiter=",")
    argv = ["teach", "ur5", "--joints", str(tmp_path / "six.csv"), "--name", "wave"]
    argv += ["--duration", "2", "--library", str(tmp_path / "skills")]
    assert main(argv) == 0
    first = (tmp_path / "skills" / "wave.skill.json").read_bytes()
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "skill 'wave' already exists" in err and "--force" in err
    assert (tmp_path / "skills" / "wave.skill.json").read_bytes() == first
    assert main([*argv, "--force"]) == 0


def test_negative_numbers_in_any_notation_are_values(capsys: pytest.CaptureFixture[str]) -> None:
    """fk ur5 -1e-3 ... (argparse took -1e-3 for an option) gives the same pose as -0.001."""
    assert main(["fk", "ur5", "-1e-3", "0", "0", "0", "0", "0", "--json"]) == 0
    scientific = json.loads(capsys.readouterr().out)
    assert main(["fk", "ur5", "-0.001", "0", "0", "0", "0", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == scientific


def test_ik_refuses_a_non_unit_quaternion_as_task_files_do(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """--quaternion-xyzw 1 0 0 0.1 (norm 1.005) is refused with the task files' rule, not
    normalised."""
    argv = ["ik", "ur5", "--position", "0.4", "0.1", "0.3", "--quaternion-xyzw", "1", "0", "0"]
    assert main([*argv, "0.1"]) == 2
    assert capsys.readouterr().err == (
        "robobasis ik: error: --quaternion-xyzw: quaternion_xyzw must be a unit quaternion "
        "(norm 1 ± 1e-6), got norm 1.00498756\n"
    )


def test_robots_says_which_plugin_each_robot_came_from(capsys: pytest.CaptureFixture[str]) -> None:
    """robots (text and --json) names the entry point each built-in robot came from."""
    assert main(["robots"]) == 0
    assert "  plugin: entry point robobasis.adapters:ur5 = robobasis.adapters.ur5\n" in (
        capsys.readouterr().out
    )
    assert main(["robots", "--json"]) == 0
    by_name = {r["name"]: r for r in json.loads(capsys.readouterr().out)["robots"]}
    assert (
        by_name["hp3jc"]["plugin"]
        == "entry point robobasis.adapters:hp3jc = robobasis.adapters.hp3jc"
    )


def test_ray_without_a_cluster_says_how_to_start_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--ray auto with no Ray running: one line naming `ray start --head` and --ray local."""
    pytest.importorskip("ray")
    spec = tmp_path / "one.yaml"
    spec.write_text("behavior: home\nrobots: [ur5]\ngrid: {x: [1]}\n")
    assert main(["sweep", str(spec), "--ray", "auto"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "`ray start --head`" in err and "--ray local" in err


def test_run_replay_writes_the_page(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """`run FILE --replay PATH` writes the replay and says where."""
    replay = tmp_path / "out" / "replay.html"
    sequences = Path(__file__).resolve().parent.parent / "sequences"
    code, out, _ = _run(
        capsys, "run", str(sequences / "reach_and_align.yaml"), "--replay", str(replay)
    )
    assert code == 0 and f"replay: {replay}" in out
    assert replay.read_text().startswith("<!DOCTYPE html>")


def test_run_replay_into_a_file_is_refused_before_anything_runs(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """A replay path under a file is a one-line error (status 2) before the first step: no
    step runs, no results are written."""
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    results = tmp_path / "results.json"
    sequences = Path(__file__).resolve().parent.parent / "sequences"
    code, out, err = _run(
        capsys, "run", str(sequences / "reach_and_align.yaml"), "--json", str(results),
        "--replay", str(blocker / "replay.html"),
    )  # fmt: skip
    assert code == 2
    assert f"replay folder {blocker}: a file, not a folder" in err
    assert "[1/" not in out and not results.exists()


def test_every_command_names_a_function_of_its_module() -> None:
    """Each command's function, imported only when the command runs, exists in the module
    the parser names: a misspelt name fails here, not in a user's first run of it."""
    import argparse
    import importlib

    from robobasis.cli import build_parser
    from robobasis.cli._parser import Command

    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert len(commands.choices) == 13
    for name, command_parser in commands.choices.items():
        command = command_parser.get_default("func")
        assert isinstance(command, Command), name
        module = importlib.import_module(f"robobasis.cli.{command.module}")
        assert callable(getattr(module, command.function)), name
