"""Fuzzing with hypothesis: bad input of every kind gives a clear error or a clean outcome,
never a traceback from deep inside, and never motion."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from robobasis.behaviors import Align, Calibrate, FindColoredObject, Home, Reach
from robobasis.benchmarks.dmp import demonstration
from robobasis.core.errors import ConfigError
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.config import load_config
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.learning.skills import Skill, load_skill, save_skill
from robobasis.core.perception.camera import Intrinsics, RGBDFrame
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.core.tasks.validation import load_and_validate

REPO = Path(__file__).resolve().parent.parent
SETTINGS = settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.just(1e300),
    st.just(-1e300),
    st.integers(-(10**6), 10**6),
)
values = st.recursive(
    st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=8)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=7), st.dictionaries(st.text(max_size=6), inner, max_size=4)
    ),
    max_leaves=12,
)


def _inputs(model: Any) -> st.SearchStrategy[dict[str, Any]]:
    keys = st.one_of(st.sampled_from(sorted(model.model_fields)), st.text(max_size=6))
    return st.dictionaries(keys, values, max_size=6)


BEHAVIORS: list[Behavior[Any, Any]] = [Reach(), Align(), Home(), Calibrate(), FindColoredObject()]


@SETTINGS
@given(data=st.data())
def test_behavior_inputs(registry: RobotRegistry, data: st.DataObject) -> None:
    """Random inputs (NaN, inf, huge, empty, wrong shapes and types): the behavior's outcome
    type, no internal error, and no motion unless it succeeded."""
    robot = registry.robot("ur5")
    if not robot.executor.connected:
        robot.connect()
    behavior = data.draw(st.sampled_from(BEHAVIORS))
    inputs = data.draw(_inputs(behavior.input_model))
    before = robot.state().joints.copy()
    out = behavior.run(robot, None, inputs)
    assert isinstance(out, behavior.outcome_model)
    assert out.reason != "internal_error", out.message
    if out.status != "succeeded":
        assert np.array_equal(robot.state().joints, before)


def _mutated(text: str, data: st.DataObject) -> str:
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, max(0, len(text) - 1)))
        kind = data.draw(st.sampled_from(["insert", "delete", "replace"]))
        char = data.draw(st.sampled_from(list(":-[]{}#'\"\n x1.,${}!&*|>")))
        if kind == "insert":
            text = text[:at] + char + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + 1 :]
        else:
            text = text[:at] + char + text[at + 1 :]
    return text


@SETTINGS
@given(data=st.data())
def test_sequence_file_mutations(
    registry: RobotRegistry, tmp_path_factory: Any, data: st.DataObject
) -> None:
    """Randomly damaged sequence files either validate or raise SequenceInvalid with positions."""
    source = data.draw(st.sampled_from(sorted((REPO / "sequences").glob("*.yaml"))))
    path = tmp_path_factory.mktemp("seq") / "task.yaml"
    (path.parent / "data").symlink_to(REPO / "sequences" / "data")
    path.write_text(_mutated(source.read_text(), data))
    try:
        load_and_validate(path, registry, "ur5")
    except SequenceInvalid as exc:
        assert exc.errors and all(e.line >= 1 and e.column >= 1 for e in exc.errors)


@SETTINGS
@given(data=st.data())
def test_plugins_toml_mutations(tmp_path_factory: Any, data: st.DataObject) -> None:
    """A damaged plugins.toml loads or raises ConfigError naming the file."""
    path = tmp_path_factory.mktemp("cfg") / "plugins.toml"
    path.write_text(_mutated((REPO / "plugins.toml").read_text(), data))
    try:
        load_config(path)
    except ConfigError as exc:
        assert str(path) in str(exc)


@SETTINGS
@given(data=st.data())
def test_skill_file_mutations(tmp_path_factory: Any, data: st.DataObject) -> None:
    """A damaged skill file loads (it may still be valid) or raises ConfigError."""
    t, x = demonstration()
    path = save_skill(
        Skill.fit(
            "wave",
            t[::20],
            x[::20],
            None,
            teacher="hp3jc",
        ),
        tmp_path_factory.mktemp("sk") / "wave.skill.json",
    )
    path.write_text(_mutated(path.read_text(), data))
    try:
        skill = load_skill(path)
    except ConfigError:
        return
    assert all(math.isfinite(v) for row in skill.position.weights for v in row)


clouds = st.integers(0, 60).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.sampled_from([3, 5, 6, 7]),
        st.sampled_from(["random", "one_color", "nan_depth"]),
    )
)


@SETTINGS
@given(spec=clouds, seed=st.integers(0, 1000))
def test_point_clouds(registry: RobotRegistry, spec: tuple[int, int, str], seed: int) -> None:
    """Empty, one-color, NaN-depth or wrongly shaped clouds: refused or a clean outcome."""
    n, columns, kind = spec
    rng = np.random.default_rng(seed)
    cloud = rng.uniform(0, 255, size=(n, columns))
    if kind == "one_color" and columns == 6:
        cloud[:, 3:] = [220, 10, 10]
    if kind == "nan_depth" and columns >= 3:
        cloud[:, :3] = np.nan
    robot = registry.robot("ur5")
    out = FindColoredObject().run(
        robot, None, {"cloud": cloud.tolist() if n else [], "color": "red"}
    )
    assert out.status in ("refused", "failed", "succeeded") and out.reason != "internal_error", (
        out.message
    )
    if columns != 6 and n:
        assert out.status == "refused" and "N x 6" in out.message


@SETTINGS
@given(
    seed=st.integers(0, 1000),
    kind=st.sampled_from(["noise", "one_color", "nan_depth", "all_red"]),
    shape=st.sampled_from([None, "cube", "sphere"]),
)
def test_rgbd_frames(
    registry: RobotRegistry, tmp_path_factory: Any, seed: int, kind: str, shape: Any
) -> None:
    """Recorded frames of noise, one color, no depth, or all red: a clean outcome."""
    rng = np.random.default_rng(seed)
    h, w = 48, 64
    rgb = rng.integers(0, 256, size=(h, w, 3), dtype=np.uint8)
    depth = rng.uniform(0.5, 3.0, size=(h, w)).astype(np.float32)
    if kind == "one_color":
        rgb[:] = (40, 200, 40)
    if kind == "nan_depth":
        depth[:] = np.nan
    if kind == "all_red":
        rgb[:] = (230, 10, 10)
        depth[:] = 1.0
    frame = RGBDFrame(rgb, depth, Intrinsics.from_vertical_fov(w, h, 43.0), np.eye(4))
    path = frame.save(tmp_path_factory.mktemp("fr") / "frame.npz")
    inputs: dict[str, Any] = {"frame_file": str(path), "color": "red", "min_points": 5}
    if shape:
        inputs.update(shape=shape, size=0.05)
    out = FindColoredObject().run(registry.robot("ur5"), None, inputs)
    assert out.status in ("failed", "succeeded", "refused") and out.reason != "internal_error", (
        out.message
    )


def test_a_damaged_frame_file_is_refused(registry: RobotRegistry, tmp_path: Path) -> None:
    """A frame file that is not one is refused, naming it."""
    path = tmp_path / "frame.npz"
    path.write_bytes(b"not a zip")
    out = FindColoredObject().run(
        registry.robot("ur5"), None, {"frame_file": str(path), "color": "red"}
    )
    assert out.status == "refused" and "frame_file" in out.message
    assert json.loads(json.dumps(out.model_dump(mode="json")))  # outcomes always serialise


vectors = st.lists(numbers, min_size=3, max_size=3)


@settings(
    max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    target=vectors,
    orientation=st.one_of(
        st.sampled_from(["keep", "free"]), st.lists(numbers, min_size=4, max_size=4)
    ),
    speed=numbers,
    path=st.sampled_from(["cartesian", "joint"]),
)
def test_near_valid_reach_inputs(
    registry: RobotRegistry, target: list[Any], orientation: Any, speed: Any, path: str
) -> None:
    """Well-formed reach inputs with wild numbers reach the planner: no internal error, and
    no motion unless the reach succeeded."""
    robot = registry.robot("baxter")
    if not robot.executor.connected:
        robot.connect()
    before = robot.state().joints.copy()
    out = Reach().run(
        robot,
        None,
        {"target_position": target, "orientation": orientation, "speed_scale": speed, "path": path},
    )
    assert out.reason != "internal_error", out.message
    if out.status != "succeeded":
        assert np.array_equal(robot.state().joints, before)
    else:
        assert robot.model.within_limits(robot.state().joints)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(points=st.lists(vectors, min_size=0, max_size=8), seed=st.integers(0, 100))
def test_near_valid_calibration_inputs(
    registry: RobotRegistry, points: list[Any], seed: int
) -> None:
    """Observations with wild, repeated or too few points: refused or flagged, never a crash."""
    rng = np.random.default_rng(seed)
    # Scaling a near-max float may overflow to inf: that is wanted, an inf tool position.
    with np.errstate(over="ignore"):
        observations = [
            {
                "camera_position": p,
                "tool_position": (np.asarray(p, dtype=float) * rng.uniform(0.5, 2)).tolist()
                if all(math.isfinite(float(v)) for v in p)
                else p,
            }
            for p in points
        ]
    out = Calibrate().run(registry.robot("ur5"), None, {"observations": observations})
    assert out.reason != "internal_error", out.message
    if out.status == "succeeded":
        assert out.usable and out.rms is not None and math.isfinite(out.rms)


@SETTINGS
@given(data=st.data())
def test_sweep_spec_mutations(tmp_path_factory: Any, data: st.DataObject) -> None:
    """A damaged sweep spec (bytes too: non-UTF-8) loads or raises a RobobasisError naming
    the file."""
    from robobasis.core.errors import RobobasisError
    from robobasis.core.tasks.sweep_points import load_spec

    source = data.draw(st.sampled_from(sorted((REPO / "sweeps").glob("*.yaml"))))
    path = tmp_path_factory.mktemp("spec") / "sweep.yaml"
    raw = _mutated(source.read_text(), data).encode()
    if data.draw(st.booleans()):
        at = data.draw(st.integers(0, len(raw) - 1))
        raw = raw[:at] + bytes([data.draw(st.integers(0x80, 0xFF))]) + raw[at + 1 :]
    path.write_bytes(raw)
    try:
        load_spec(path)
    except RobobasisError as exc:
        assert str(path) in str(exc)


@SETTINGS
@given(data=st.data())
def test_results_file_mutations(tmp_path_factory: Any, data: st.DataObject) -> None:
    """A damaged results file is read without an exception: every record kept is valid and
    unique, and every line left out is reported with its number."""
    from robobasis.core.tasks.sweep_results import check_results

    record = {"key": "k", "robot": "ur5", "values": {"x": 1}, "status": "succeeded"}
    text = "\n".join(json.dumps({**record, "key": f"k{i}"}) for i in range(4)) + "\n"
    path = tmp_path_factory.mktemp("res") / "r.jsonl"
    path.write_text(_mutated(text, data))
    read = check_results(path)
    keys = [r["key"] for r in read.records]
    assert len(keys) == len(set(keys)) and len(keys) + len(read.problems) >= 1
    assert all(p.startswith(f"{path}:") for p in read.problems)


def _damaged(
    argv: list[str], data: st.DataObject, tokens: list[str], edits: tuple[int, int]
) -> list[str]:
    """argv with a few tokens replaced or inserted where hypothesis chooses."""
    argv = list(argv)
    for _ in range(data.draw(st.integers(*edits))):
        at = data.draw(st.integers(0, len(argv)))
        token = data.draw(st.sampled_from(tokens))
        replace: bool = data.draw(st.booleans())
        if argv and replace:
            argv[min(at, len(argv) - 1)] = token
        else:
            argv.insert(at, token)
    return argv


def _exit_code(argv: list[str]) -> int:
    """The CLI's exit status for argv, argparse's usage errors (SystemExit) included."""
    from robobasis.cli import main

    try:
        return main(argv)
    except SystemExit as exc:
        return int(exc.code or 0)


FAST_COMMANDS = {
    "fk": ["ur5", "0", "0", "0", "0", "0", "0"],
    "ik": ["ur5", "--position", "0.4", "0.1", "0.3"],
    "robots": ["--json"],
    "validate": [str(REPO / "sequences" / "reach_and_align.yaml")],
    "schema": ["--check"],
}
TOKENS = ["-1e-3", "nan", "inf", "1e309", "--json", "--deg", "--robot", "x", "", "-", "--", "é"]


@SETTINGS
@given(data=st.data())
def test_cli_argument_mutations(
    tmp_path: Path, monkeypatch: Any, capsys: Any, data: st.DataObject
) -> None:
    """Damaged arguments of the fast subcommands: a documented exit code (0 ok, 1 failed,
    2 bad input), never a traceback, and no file written where the command runs."""

    command = data.draw(st.sampled_from(sorted(FAST_COMMANDS)))
    argv = _damaged(FAST_COMMANDS[command], data, TOKENS, edits=(1, 3))
    folder = tmp_path / "cwd"
    folder.mkdir(exist_ok=True)
    monkeypatch.chdir(folder)
    code = _exit_code([command, *argv])
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (argv, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)
    assert list(folder.iterdir()) == []


TASK = """robot: ur5
steps:
  - behavior: reach
    input: {target_position: [0.4, 0.1, 0.3], orientation: keep}
  - behavior: home
"""
SWEEP = """behavior: reach
robots: [ur5]
input: {target_position: "${point}", orientation: keep}
grid: {x: [0.3, 0.4], y: [0.1], z: [0.3]}
"""
SLOW_COMMANDS = {
    "run": ["task.yaml", "--json", "out.json"],
    "sweep": ["sweep.yaml", "--workers", "1", "--out", "res.jsonl"],
    "teach": ["ur5", "--joints", "q.csv", "--name", "wave", "--library", "lib"],
    "bench": ["ik", "--robots", "ur5", "--samples", "2", "--rounds", "1"],
    "experiments": ["--tables", "5.1", "--library", "lib"],
    "demo": ["task.yaml", "--out", "runs/one"],
}
"""Each slow subcommand with arguments that run it in seconds (bench, run, sweep, teach) or
that, once damaged, are refused before the work starts (experiments; demo, whose task file
here lacks the steps its report reads: a damaged argument list that would still run the
whole job is left out)."""
SLOW_TOKENS = [
    *("--force", "--resume", "--overwrite", "--waypoints", "--duration", "--rate", "--kernels"),
    *("1", "-1", "0", "0.5", "lib", "q.csv", "task.yaml", "sweep.yaml", "out.json", "res.jsonl"),
]
"""Values and options a user might type in the wrong place."""


def _tree(folder: Path) -> dict[str, bytes | None]:
    return {
        str(p.relative_to(folder)): p.read_bytes() if p.is_file() else None
        for p in sorted(folder.rglob("*"))
    }


def _runs_whole_job(command: str, argv: list[str]) -> bool:
    """The argument list parses and so runs the whole job (the shipped task files)."""
    from robobasis.cli import build_parser

    if command not in ("experiments", "demo"):
        return False
    try:
        args = build_parser().parse_args([command, *argv])
    except SystemExit:
        return False
    return command == "experiments" or args.task is None


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_slow_cli_argument_mutations(
    tmp_path_factory: Any, monkeypatch: Any, capsys: Any, data: st.DataObject
) -> None:
    """Damaged arguments of run, sweep, teach, bench, experiments and demo: a documented exit
    code, never a traceback, and no file changed unless the command ran (exit 0, or 1 for
    work that ran and failed: its results are its outputs)."""
    from hypothesis import assume

    command = data.draw(st.sampled_from(sorted(SLOW_COMMANDS)))
    argv = _damaged(SLOW_COMMANDS[command], data, [*TOKENS, *SLOW_TOKENS], edits=(0, 2))
    assume(not _runs_whole_job(command, argv))
    capsys.readouterr()  # the parser's own complaints while checking
    folder = tmp_path_factory.mktemp("cwd")
    (folder / "task.yaml").write_text(TASK)
    (folder / "sweep.yaml").write_text(SWEEP)
    times = np.linspace(0.0, 1.0, 11)
    joints = np.tile([0.0, -1.2, 1.2, -1.57, -1.57, 0.0], (11, 1))
    joints[:, 0] = np.linspace(0.0, 0.5, 11)
    np.savetxt(folder / "q.csv", np.column_stack([times, joints]), delimiter=",")
    before = _tree(folder)
    monkeypatch.chdir(folder)
    code = _exit_code([command, *argv])
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (command, argv, err)
    assert "Traceback" not in err and "internal error" not in err, (command, argv, err)
    if code == 2:
        assert _tree(folder) == before, (command, argv, err)
