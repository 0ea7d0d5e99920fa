"""The `robobasis` command line.

Every deliberate error (a `RobobasisError`) is one line on stderr naming what was wrong and
the valid choices. Exit status: 0 done; 1 the work ran and failed (a failed step, a failed
goal) or a failure while running; 2 bad input (command line, files, values); 3 a bug (any
other exception: one line, its traceback logged to the log file, or on stderr with --debug);
130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import gc
import inspect
import logging
import math
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np
from pydantic import TypeAdapter, ValidationError

from robobasis.core.errors import RobobasisError
from robobasis.core.fileio import strict_json
from robobasis.core.fileio.cache import cache_folder
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw, se3
from robobasis.core.tasks.errors import SequenceInvalid
from robobasis.schemas._types import UnitQuaternionXYZW

if TYPE_CHECKING:
    from robobasis.core.replay.recording import Recording

log = logging.getLogger("robobasis")
EXIT_FAILED, EXIT_BAD_INPUT, EXIT_BUG, EXIT_INTERRUPTED = 1, 2, 3, 130


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (argparse prints the usage block as well), and negative
    numbers in any notation taken as values: argparse's own rule knows -90 and -0.5 but
    reads -1e-3 as an unknown option."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


class CommandError(RobobasisError, ValueError):
    """A command-line value that parsed but makes no sense (exit status 2)."""


def _print_json(data: Any) -> None:
    """Strict JSON: a NaN or infinity is printed as null and listed under non_finite."""
    print(strict_json.dumps(data, indent=2))


def _registry(args: argparse.Namespace) -> RobotRegistry:
    return RobotRegistry.load(args.plugins, executor=getattr(args, "executor", None))


def _robot(args: argparse.Namespace) -> Robot:
    return _registry(args).robot(args.robot)


# robots ---------------------------------------------------------------------------------------


def _robot_summary(robot: Robot, origins: dict[str, str]) -> dict[str, Any]:
    lim = robot.model.limits
    return {
        "name": robot.name,
        "adapter": robot.adapter.name,
        "description": robot.adapter.description,
        "dof": robot.dof,
        "base_frame": robot.model.base_frame,
        "tool_frame": robot.model.tool_frame,
        "executor": robot.config.executor,
        "plugin": origins.get(f"adapter:{robot.adapter.name}", "registered directly"),
        "ik_solver": type(robot.ik).__name__,
        "collision_shapes": len(robot.collision_geometry.shapes),
        "links_without_collision_shapes": robot.collision_geometry.missing,
        "joints": [
            {
                "name": name,
                "lower": float(lim.lower[i]),
                "upper": float(lim.upper[i]),
                "velocity": float(lim.velocity[i]),
                "effort": float(lim.effort[i]),
            }
            for i, name in enumerate(robot.model.joint_names)
        ],
    }


def cmd_robots(args: argparse.Namespace) -> int:
    registry = _registry(args)
    robots = registry.available()
    registry.check_executors()
    failures = [f._asdict() for f in registry.failures]
    executors = {
        name: (inspect.getdoc(factory) or "").split("\n\n")[0].replace("\n", " ")
        for name, factory in sorted(registry.plugins.executors.items())
    }
    if args.json:
        origins = registry.plugins.origins
        _print_json(
            {
                "robots": [_robot_summary(r, origins) for r in robots],
                "unconfigured_adapters": registry.unconfigured,
                "executors": executors,
                "failed": failures,
            }
        )
        return 0
    for robot in robots:
        lim = robot.model.limits
        print(
            f"{robot.name}: {robot.adapter.description} ({robot.dof} DoF, "
            f"{robot.model.base_frame} -> {robot.model.tool_frame}, IK {type(robot.ik).__name__})"
        )
        for i, name in enumerate(robot.model.joint_names):
            print(
                f"  {name:<20} [{math.degrees(lim.lower[i]):8.1f}, "
                f"{math.degrees(lim.upper[i]):7.1f}] deg"
                f"  {math.degrees(lim.velocity[i]):6.1f} deg/s  {lim.effort[i]:6.1f} N m"
            )
        source = registry.plugins.origins.get(
            f"adapter:{robot.adapter.name}", "registered directly"
        )
        print(f"  plugin: {source}")
        geometry = robot.collision_geometry
        padding_mm = robot.config.collision.padding * 1e3
        print(f"  collision: {len(geometry.shapes)} shapes, padding {padding_mm:g} mm")
        if geometry.missing:
            print(
                f"  WARNING: links drawn but without collision shapes (never checked): "
                f"{', '.join(geometry.missing)}"
            )
    for name in registry.unconfigured:
        source = registry.plugins.origins.get(f"adapter:{name}", "registered directly")
        print(
            f"NOT CONFIGURED {name} (from {source}): loaded, but no [robots] table in "
            f"{registry.label} uses it; to use it, add:\n"
            f'  [robots.{name}]\n  adapter = "{name}"\n'
            "  base_pose = { position = [0.0, 0.0, 0.0] }   # where it stands in the world"
        )
    print("executors (executor = NAME in a [robots] table; options in executor_options):")
    for name, summary in executors.items():
        print(f"  {name}: {summary}")
    for failure in registry.failures:
        print(f"FAILED {failure.name} ({failure.source}): {failure.reason}")
    return 0


# fk / ik --------------------------------------------------------------------------------------


def _pose_json(pose: Any) -> dict[str, Any]:
    return {
        "position": [float(v) for v in pose.translation],
        "quaternion_xyzw": [float(v) for v in matrix_to_quaternion_xyzw(pose.rotation)],
        "rotation": [[float(v) for v in row] for row in pose.rotation],
    }


def cmd_fk(args: argparse.Namespace) -> int:
    robot = _robot(args)
    q = np.radians(args.joints) if args.deg else np.asarray(args.joints, dtype=float)
    q = robot.model.joint_vector(q)
    violations = robot.model.limit_violations(q)
    pose = robot.model.fk(q)
    out = _pose_json(pose)
    if args.json:
        _print_json({**out, "within_limits": not violations})
        return 0
    x, y, z = out["position"]
    qx, qy, qz, qw = out["quaternion_xyzw"]
    print(f"{robot.name} tool {robot.model.tool_frame} in {robot.model.base_frame}:")
    print(f"  position        {x:+.6f} {y:+.6f} {z:+.6f} m")
    print(f"  quaternion_xyzw {qx:+.6f} {qy:+.6f} {qz:+.6f} {qw:+.6f}")
    if violations:
        print(f"  note: outside the joint limits: {'; '.join(violations)}")
    return 0


def cmd_ik(args: argparse.Namespace) -> int:
    robot = _robot(args)
    seed = None if args.seed is None else robot.model.joint_vector(args.seed)
    if args.quaternion_xyzw is None:
        result = robot.ik.solve_position(args.position, seed)
    else:
        try:
            TypeAdapter(UnitQuaternionXYZW).validate_python(args.quaternion_xyzw)
            target = se3(args.position, args.quaternion_xyzw)
        except ValidationError as exc:  # the rule task files follow: refused, not normalised
            detail = exc.errors(include_url=False)[0]["msg"].removeprefix("Value error, ")
            raise CommandError(f"--quaternion-xyzw: {detail}") from exc
        except ValueError as exc:
            raise CommandError(f"--quaternion-xyzw: {exc}") from exc
        result = robot.ik.solve_pose(target, seed)
    out = {
        "success": result.success,
        "joints": [float(v) for v in result.joints],
        "position_error": float(result.position_error),
        "rotation_error": float(result.rotation_error),
        "iterations": result.iterations,
        "restarts": result.restarts,
        "reason": result.reason,
    }
    if args.json:
        _print_json(out)
    else:
        status = "solved" if result.success else "FAILED"
        print(f"{robot.name}: {status} ({result.reason})")
        for name, value in zip(robot.model.joint_names, result.joints, strict=True):
            print(f"  {name:<20} {value:+.6f} rad  {math.degrees(value):+9.3f} deg")
        print(
            f"  position error {result.position_error * 1e3:.6f} mm, "
            f"rotation error {result.rotation_error:.3e} rad"
        )
    return 0 if result.success else 1


# bench ----------------------------------------------------------------------------------------


BENCH_SUITES = (
    "ik",
    "kinematics",
    "dmp",
    "transfer",
    "vision",
    "sweep",
    "collision",
    "startup",
    "executor",
    "targets",
)
# The suites that measure peer libraries beside robobasis with --peers (targets always does).
PEER_SUITES = ("ik", "dmp", "vision")


def cmd_bench(args: argparse.Namespace) -> int:
    from robobasis.benchmarks import dmp as dmp_bench
    from robobasis.benchmarks import ik as ik_bench

    if args.peers and args.suite not in (*PEER_SUITES, "targets"):
        raise CommandError(
            f"bench {args.suite} has no peers; --peers applies to: {', '.join(PEER_SUITES)}"
        )
    registry = _registry(args)
    if args.suite == "targets":
        from robobasis.benchmarks import targets

        data = targets.run(registry)
        if args.json:
            _print_json(data)
        else:
            print(targets.format_table(data))
        return 0
    if args.suite != "ik":
        if args.suite == "kinematics":
            from robobasis.benchmarks import kinematics as kinematics_bench

            data = kinematics_bench.run(registry, args.robots or registry.names, seed=args.seed)
        elif args.suite == "executor":
            from robobasis.benchmarks import executor as executor_bench

            data = executor_bench.run(registry)
        elif args.suite == "startup":
            from robobasis.benchmarks import startup as startup_bench

            data = startup_bench.run(rounds=max(args.rounds, 5))
        elif args.suite == "collision":
            from robobasis.benchmarks import collision as collision_bench

            data = collision_bench.run(registry)
        elif args.suite == "sweep":
            from robobasis.benchmarks import sweep as sweep_bench

            data = sweep_bench.run()
        elif args.suite == "vision":
            from robobasis.benchmarks import vision as vision_bench

            data = vision_bench.run(peers=args.peers)
        else:
            data = dmp_bench.report(args.suite, registry, peers=args.peers)
        if args.json:
            _print_json(data)
        else:
            for row in data["results"]:
                print(
                    ", ".join(
                        f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                        for k, v in row.items()
                    )
                )
        return 0
    names = args.robots or registry.names
    report = ik_bench.run(
        registry, names, samples=args.samples, rounds=args.rounds, seed=args.seed, peers=args.peers
    )
    if args.json:
        _print_json(report)
    else:
        print(ik_bench.format_table(report))
    return 0


# teach ----------------------------------------------------------------------------------------


def cmd_teach(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    from robobasis.core.fileio.messages import describe_validation_error
    from robobasis.core.learning.dmp import DMPParameters
    from robobasis.core.learning.skills import SkillLibrary
    from robobasis.core.learning.teach import densify_waypoints, read_joint_file, resample, teach

    teacher = _robot(args)
    library = SkillLibrary(args.library)
    library.check_writable()
    times, joints = read_joint_file(args.joints, teacher.dof, degrees=args.deg)
    if args.waypoints:
        times, joints = densify_waypoints(teacher, joints, args.rate)
    elif times is None:
        if args.duration is None:
            raise CommandError(
                f"{args.joints} has no time column: pass --duration S or --waypoints"
            )
        times = np.linspace(0.0, args.duration, len(joints))
    times, joints = resample(times, joints, args.rate)
    try:
        params = DMPParameters(formulation=args.formulation, n_kernels=args.kernels)
    except ValidationError as exc:
        raise CommandError(describe_validation_error(exc, DMPParameters)) from exc
    skill, rms = teach(
        teacher, times, joints, args.name, parameters=params, source=str(args.joints)
    )
    path = library.save(skill, replace=args.force)
    result = {
        "skill": skill.name,
        "file": str(path),
        "teacher": teacher.name,
        "samples": len(times),
        "duration": float(times[-1]),
        "reproduction_rms_m": rms,
    }
    if args.json:
        _print_json(result)
    else:
        print(
            f"taught {skill.name} from {teacher.name}: {len(times)} samples over "
            f"{times[-1]:.2f} s, "
            f"reproduction RMS {rms * 1e3:.4f} mm -> {path}"
        )
    return 0


# sequences ------------------------------------------------------------------------------------


def cmd_validate(args: argparse.Namespace) -> int:
    from robobasis.core.tasks.validation import load_and_validate

    registry = _registry(args)
    loaded = load_and_validate(args.file, registry, args.robot)
    default = args.robot or loaded.sequence.robot
    robots = dict.fromkeys(str(step.robot or default) for step in loaded.sequence.steps)
    print(f"{args.file}: valid for {', '.join(robots)} ({len(loaded.sequence.steps)} steps)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from robobasis.core.tasks.runner import run_sequence

    registry = _registry(args)
    replay = _replay_path(args.replay)
    recording: Recording | None = None
    if replay is not None:
        from robobasis.core.fileio.folders import check_output_folder
        from robobasis.core.replay.recording import Recording

        check_output_folder(replay.parent, "replay folder")  # before anything moves
        recording = Recording()
    try:
        result = run_sequence(
            args.file, registry, args.robot, results=args.json, observer=recording
        )
    finally:  # an interrupted or failed run's replay shows how far it got
        if replay is not None and recording is not None and recording.robots:
            from robobasis.core.replay.html import write_replay

            replay.parent.mkdir(parents=True, exist_ok=True)
            print(_replay_line(write_replay(recording, replay)))
    failed = sum(1 for s in result.steps if s.status != "succeeded")
    where = f"; stopped at {result.stopped_at}: {result.reason}" if result.stopped_at else ""
    print(
        f"{result.status}: {len(result.steps) - failed}/{len(result.steps)} step runs succeeded on "
        f"{result.robot} ({result.executor}) in {result.seconds:.2f} s{where}"
    )
    if args.json:
        print(f"results: {args.json}")
    return 0 if result.status == "succeeded" else (130 if result.status == "interrupted" else 1)


def _replay_line(path: Path) -> str:
    """What the CLI says of a replay it wrote."""
    return f"replay: {path} ({path.stat().st_size / 1e6:.1f} MB; open it in a browser)"


def _replay_path(option: Path | None) -> Path | None:
    """--replay: None (no replay); the default (runs/DATE-TIME/replay.html); a path."""
    if option is None:
        return None
    if str(option) == _DEFAULT_REPLAY:
        from datetime import datetime

        return Path("runs") / datetime.now().strftime("%Y%m%d-%H%M%S") / "replay.html"
    return option


_DEFAULT_REPLAY = "<runs/DATE-TIME/replay.html>"


# view -----------------------------------------------------------------------------------------


def cmd_view(args: argparse.Namespace) -> int:
    """The live view: the scene on localhost, while a task file runs, or a robot at home."""
    import signal
    import time

    from robobasis.core.fileio.folders import check_output_folder
    from robobasis.core.replay.live import LiveView

    if args.file is None and args.robot is None:
        raise CommandError("robobasis view: give a task file to run, or --robot NAME to show")
    registry = _registry(args)
    if args.file is not None:  # bad input is refused before the server starts
        from robobasis.core.tasks.validation import load_and_validate

        load_and_validate(args.file, registry, args.robot)
    if args.replay is not None:
        check_output_folder(args.replay.parent, "replay folder")
    # a SIGTERM (a test, a service manager) ends the command through its finally, which
    # stops MeshCat's server: that runs in a session of its own and would outlive us
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    view = LiveView(speed=args.speed)
    try:
        print(f"live view: {view.url} (MeshCat; commands at {view.zmq_url})", flush=True)
        if args.wait:
            print("waiting for a browser to open it", flush=True)
            view.wait_for_browser()
        status = 0
        if args.file is None:
            view.show([registry.robot(args.robot)])
        else:
            from robobasis.core.tasks.runner import run_sequence

            result = run_sequence(args.file, registry, args.robot, observer=view)
            print(f"run: {result.status} ({len(result.steps)} step runs)", flush=True)
            status = 0 if result.status == "succeeded" else 1
        if args.replay is not None:
            from robobasis.core.replay.html import write_replay

            args.replay.parent.mkdir(parents=True, exist_ok=True)
            print(_replay_line(write_replay(view, args.replay)), flush=True)
        if args.hold is None:
            print("serving until Ctrl-C", flush=True)
            while True:
                time.sleep(3600)
        time.sleep(args.hold)
        return status
    finally:
        view.close()


# sweep ----------------------------------------------------------------------------------------


def cmd_sweep(args: argparse.Namespace) -> int:
    from robobasis.core.tasks import sweep_report
    from robobasis.core.tasks.sweep import read_results, run_sweep
    from robobasis.core.tasks.sweep_points import load_spec, points

    out = args.out or args.spec.with_suffix(".results.jsonl")
    try:
        run_sweep(
            args.spec,
            out,
            config=args.plugins,
            workers=args.workers,
            resume=args.resume,
            overwrite=args.overwrite,
            on_crash=args.on_crash,
            ray_address=args.ray,
        )
    except KeyboardInterrupt:
        kept = len(read_results(out)) if out.is_file() else 0
        sys.stderr.write(
            f"robobasis sweep: interrupted; {kept} results kept in {out}; --resume runs the rest\n"
        )
        return EXIT_INTERRUPTED
    records = read_results(out, {p.key for p in points(load_spec(args.spec))})
    print(sweep_report.format_summary(records))
    plots = sweep_report.write_plots(records, out.parent)
    print(f"results: {out} ({len(records)} points); plots: {', '.join(str(p) for p in plots)}")
    return 0 if all(r["status"] == "succeeded" for r in records) else 1


# contract -------------------------------------------------------------------------------------


class _ClauseResults:
    """pytest plugin object collecting each clause's result for the summary."""

    def __init__(self) -> None:
        self.rows: list[tuple[str, str, str]] = []

    def pytest_runtest_logreport(self, report: Any) -> None:
        if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
            clause = report.nodeid.rsplit("::", 1)[-1].removeprefix("test_").replace("_", " ")
            detail = ""
            if report.outcome == "failed":
                detail = (
                    str(report.longrepr.reprcrash.message)
                    if hasattr(report.longrepr, "reprcrash")
                    else ""
                )
            elif report.outcome == "skipped" and isinstance(report.longrepr, tuple):
                detail = str(report.longrepr[2])
            self.rows.append((report.outcome.upper(), clause, detail))


def cmd_contract(args: argparse.Namespace) -> int:
    import pytest

    from robobasis.core.errors import PluginError, UnknownNameError
    from robobasis.core.framework.config import config_path

    registry = _registry(args)  # the same plugin sources as every other command
    if args.adapter not in registry.plugins.adapters:
        failed = [f for f in registry.failures if f.name == args.adapter]
        if failed:
            raise PluginError(f"adapter '{args.adapter}' did not load: {failed[0].reason}")
        unknown = str(UnknownNameError("adapter", args.adapter, registry.plugins.adapters))
        plugins = [f"{f.name} ({f.reason})" for f in registry.failures]
        raise CommandError(
            unknown + (f"; plugins that did not load: {'; '.join(plugins)}" if plugins else "")
        )
    registry.adapter(args.adapter)  # its registration checks: PluginError if they fail
    path = config_path(args.plugins)
    results = _ClauseResults()
    code = pytest.main(
        [
            "-p",
            "robobasis.testing.pytest_plugin",
            "--robobasis-adapter",
            args.adapter,
            *(["--robobasis-plugins", str(path.resolve())] if path is not None else []),
            "--pyargs",
            "robobasis.testing.suite",
            "-o",
            "python_files=suite.py",
            "-q",
            "-p",
            "no:cacheprovider",
            "--no-header",
            "-o",
            "addopts=",
        ],
        plugins=[results],
    )
    print(f"\ncontract of adapter '{args.adapter}':")
    for outcome, clause, detail in results.rows:
        line = f"  {outcome:<7} {clause}"
        print(line + (f"\n          {detail}" if detail and outcome != "PASSED" else ""))
    return int(code)


# schema ---------------------------------------------------------------------------------------


def cmd_schema(args: argparse.Namespace) -> int:
    from robobasis.core.tasks import schema_export

    registry = _registry(args)
    for failure in registry.plugins.failures:  # its behaviors would be missing without a word
        sys.stderr.write(
            f"robobasis schema: warning: {failure.name} ({failure.source}) did not load, so "
            f"its behaviors are not in the schemas: {failure.reason}\n"
        )
    behaviors = [registry.behaviors.get(name) for name in registry.behaviors.names]
    docs = schema_export.documents(behaviors)
    folder = args.out or schema_export.DEFAULT_FOLDER
    if args.check:
        stale = schema_export.stale(folder, docs)
        if stale:
            raise RobobasisError(
                f"JSON schemas in {folder} are out of date: {', '.join(stale)}; "
                "run `robobasis schema`"
            )
        print(f"{len(docs)} JSON schemas in {folder} are current")
        return 0
    changed = schema_export.write(folder, docs)
    print(f"wrote {len(docs)} JSON schemas to {folder} ({len(changed)} changed)")
    return 0


# experiments ----------------------------------------------------------------------------------


def cmd_experiments(args: argparse.Namespace) -> int:
    from robobasis.thesis import experiments

    registry = _registry(args)
    tables = experiments.run_all(registry, args.library, tables=tuple(args.tables))
    if args.json:
        _print_json(
            [
                {
                    "title": t.title,
                    "student": t.student,
                    "rows": [
                        {
                            "label": r.label,
                            "goal": r.goal.tolist(),
                            "reached": None if r.reached is None else r.reached.tolist(),
                            "error_mm": r.error_mm,
                            "orientation_error_rad": r.orientation_error_rad,
                            "status": r.status,
                            "reason": r.reason,
                            "thesis": None if r.thesis is None else r.thesis.model_dump(),
                        }
                        for r in t.rows
                    ],
                }
                for t in tables
            ]
        )
    else:
        for table in tables:
            print(experiments.format_table(table) + "\n")
    failed = any(r.status != "succeeded" for t in tables for r in t.rows)
    return 1 if failed else 0


# demo -----------------------------------------------------------------------------------------


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: the thesis's system end to end in pybullet, with a report."""
    from robobasis.thesis import main_job

    registry = _registry(args)
    run_dir = args.out or main_job.default_run_dir()
    job = main_job.run(registry, run_dir, task=args.task or main_job.TASK_FILE)
    print("\ncamera calibrations, against the camera's true pose:")
    for name, calibration in [
        (job.teacher, job.teacher_calibration),
        *((s.robot, s.calibration) for s in job.students),
    ]:
        print(f"  {name}: {main_job.describe(calibration)}")
    print()
    for student in job.students:
        print(main_job.format_student_table(student) + "\n")
    report = main_job.write_report(job, run_dir)
    print(f"report: {report} (with paths.png and errors.png), {job.seconds:.0f} s")
    if job.replay is not None:
        print(_replay_line(job.replay))
    failed = any(g.status != "succeeded" for s in job.students for g in s.goals)
    return 1 if failed else 0


# parser ---------------------------------------------------------------------------------------


def _number(kind: type[int] | type[float], *, positive: bool) -> Any:
    """An argparse type: a finite number of that kind (> 0 when positive), else a one-line
    usage error."""
    noun = "a whole number" if kind is int else "a finite number"
    rule = f"{noun} > 0" if positive else noun

    def parse(text: str) -> int | float:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {noun}") from None
        if not math.isfinite(value) or (positive and value <= 0):
            raise argparse.ArgumentTypeError(f"must be {rule}, got {text}")
        return value

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse


def _positive(kind: type[int] | type[float]) -> Any:
    return _number(kind, positive=True)


_finite = _number(float, positive=False)


def _global_options(parser: argparse.ArgumentParser, default: Any) -> None:
    """Options every command takes, before or after its name (default SUPPRESS on the
    subcommands, so that one given before the name is not reset after it)."""
    parser.add_argument(
        "--plugins",
        type=Path,
        default=default(None),
        help="plugins.toml to use (default: ./plugins.toml, else embedded defaults)",
    )
    parser.add_argument(
        "--executor",
        default=default(None),
        metavar="NAME",
        help="run every robot on this executor for this run (kinematic, pybullet)",
    )
    parser.add_argument(
        "--debug",
        action="store_true",
        default=default(False),
        help="show the traceback of an internal error on stderr",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="robobasis", description=__doc__.splitlines()[0] if __doc__ else None)
    _global_options(parser, lambda value: value)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, lambda value: argparse.SUPPRESS)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def add(name: str, help: str) -> argparse.ArgumentParser:
        return sub.add_parser(name, help=help, parents=[common])  # type: ignore[list-item]

    p = add("robots", help="list the registered robots and the plugins that failed")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_robots)

    p = add("fk", help="tool pose in the robot's base frame")
    p.add_argument("robot")
    p.add_argument("joints", nargs="+", type=float, metavar="Q")
    p.add_argument("--deg", action="store_true", help="joint values in degrees")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_fk)

    p = add("ik", help="joints that reach a pose (or a position) in the base frame")
    p.add_argument("robot")
    p.add_argument("--position", nargs=3, type=_finite, required=True, metavar=("X", "Y", "Z"))
    p.add_argument("--quaternion-xyzw", nargs=4, type=_finite, metavar=("X", "Y", "Z", "W"))
    p.add_argument("--seed", nargs="+", type=float, metavar="Q")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_ik)

    p = add("bench", help="performance benchmarks (JSON with --json)")
    p.add_argument(
        "suite",
        choices=[*BENCH_SUITES],
    )
    p.add_argument("--robots", nargs="+", metavar="ROBOT")
    p.add_argument("--samples", type=_positive(int), default=300)
    p.add_argument("--rounds", type=_positive(int), default=3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--peers",
        action="store_true",
        help=f"also run the peer libraries on the same problems ({', '.join(PEER_SUITES)}; "
        'they come with pip install "robobasis[bench]")',
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_bench)

    p = add("teach", help="learn a skill from a teacher's joint trajectory")
    p.add_argument("robot", metavar="TEACHER")
    p.add_argument("--joints", type=Path, required=True, help="CSV or NPY: [time,] q1..qn per row")
    p.add_argument("--name", required=True, help="skill name (file NAME.skill.json)")
    p.add_argument("--library", type=Path, default=Path("skills"), help="motion library folder")
    p.add_argument("--waypoints", action="store_true", help="rows are sparse pendant waypoints")
    p.add_argument("--deg", action="store_true", help="joint values in degrees")
    p.add_argument(
        "--duration", type=_positive(float), help="seconds, for a file without a time column"
    )
    p.add_argument(
        "--rate", type=_positive(float), default=500.0, help="samples per second to learn from"
    )
    p.add_argument("--kernels", type=_positive(int), default=50)
    p.add_argument("--force", action="store_true", help="replace a skill of the same name")
    p.add_argument("--formulation", choices=["hoffmann", "ijspeert"], default="hoffmann")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_teach)

    p = add("sweep", help="run a behavior over robots and a grid of values")
    p.add_argument("spec", type=Path, metavar="SPEC.yaml")
    p.add_argument(
        "--out", type=Path, default=None, help="JSON Lines results (default: SPEC.results.jsonl)"
    )
    p.add_argument(
        "--workers",
        type=_positive(int),
        default=None,
        help="worker processes (default: all cores)",
    )
    p.add_argument("--resume", action="store_true", help="run only the points not yet in --out")
    p.add_argument("--overwrite", action="store_true", help="replace the results already in --out")
    p.add_argument(
        "--on-crash",
        choices=["continue", "stop"],
        default="continue",
        help="when a worker process dies: record its point as failed and go on (default), "
        "or stop with the results kept",
    )
    p.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="run on a Ray cluster ('auto', or an address)",
    )
    p.set_defaults(func=cmd_sweep)

    p = add("contract", help="run the adapter contract suite on an installed adapter")
    p.add_argument("adapter", metavar="NAME")
    p.set_defaults(func=cmd_contract)

    p = add("validate", help="check a sequence file before running it")
    p.add_argument("file", type=Path)
    p.add_argument("--robot", help="robot to check it for (default: the file's robot:)")
    p.set_defaults(func=cmd_validate)

    p = add("run", help="run a sequence file on a robot")
    p.add_argument("file", type=Path)
    p.add_argument("--robot", help="robot to run on (default: the file's robot:)")
    p.add_argument("--json", type=Path, default=None, metavar="OUT", help="write the results here")
    p.add_argument(
        "--replay",
        type=Path,
        nargs="?",
        const=Path(_DEFAULT_REPLAY),
        default=None,
        metavar="HTML",
        help="write a 3-D replay of the run, one HTML file that opens offline in a browser "
        "(default file: runs/DATE-TIME/replay.html)",
    )
    p.set_defaults(func=cmd_run)

    p = add("schema", help="write the JSON Schema files (./schemas/json/)")
    p.add_argument(
        "--out", type=Path, default=None, help="folder (default: ./schemas/json/ under the cwd)"
    )
    p.add_argument("--check", action="store_true", help="fail if the files are out of date")
    p.set_defaults(func=cmd_schema)

    p = add("experiments", help="the thesis's experiments (sections 5.1, 5.2), from task files")
    p.add_argument("--library", type=Path, default=Path("skills"), help="where taught skills go")
    p.add_argument(
        "--tables",
        nargs="+",
        choices=("5.1", "5.2", "5.3"),
        default=["5.1", "5.2", "5.3"],
        metavar="N",
        help="the thesis's tables to reproduce: 5.1, 5.2, 5.3 (default: all), each from its "
        "task file in sequences/thesis/",
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_experiments)

    p = add("view", help="a live 3-D view on localhost: a task file as it runs, or a robot")
    p.add_argument("file", type=Path, nargs="?", default=None, metavar="TASKFILE")
    p.add_argument("--robot", help="robot to run on, or to show (default: the file's robot:)")
    p.add_argument(
        "--speed", type=_positive(float), default=1.0, help="play motions this many times faster"
    )
    p.add_argument("--wait", action="store_true", help="start the task once a browser is open")
    p.add_argument(
        "--hold",
        type=_number(float, positive=False),
        default=None,
        metavar="SECONDS",
        help="serve this long after the task (default: until Ctrl-C)",
    )
    p.add_argument("--replay", type=Path, default=None, metavar="HTML", help="also write a replay")
    p.set_defaults(func=cmd_view)

    p = add("demo", help="the main job: the thesis's system in pybullet, with a report")
    p.add_argument(
        "task",
        type=Path,
        nargs="?",
        default=None,
        metavar="FILE",
        help="the main job's task file (default: the shipped sequences/thesis/main_job.yaml; "
        "another teacher or students: a copy with the same step ids)",
    )
    p.add_argument("--out", type=Path, default=None, help="run folder (default: runs/DATE-TIME)")
    p.set_defaults(func=cmd_demo)
    return parser


def log_file() -> Path:
    """Where internal errors are logged with their tracebacks."""
    return cache_folder() / "robobasis.log"


def _setup_logging(debug: bool) -> None:
    """Warnings and errors of robobasis on stderr as one line each (tracebacks with --debug);
    internal errors with their tracebacks in log_file()."""
    log.setLevel(logging.DEBUG if debug else logging.INFO)
    log.propagate = False
    console = logging.StreamHandler(sys.stderr)
    console.setLevel(logging.DEBUG if debug else logging.WARNING)
    console.setFormatter(_OneLine(debug))
    log.handlers = [console]
    try:
        path = log_file()
        path.parent.mkdir(parents=True, exist_ok=True)
        file = logging.FileHandler(path, encoding="utf-8")
    except OSError:  # a read-only home: the console still says what happened
        return
    file.setLevel(logging.ERROR)
    file.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
    log.addHandler(file)


class _OneLine(logging.Formatter):
    """'robobasis: LEVEL: message' without the traceback (unless debugging)."""

    def __init__(self, debug: bool) -> None:
        super().__init__("robobasis: %(levelname)s: %(message)s")
        self.debug = debug

    def format(self, record: logging.LogRecord) -> str:
        if self.debug:
            return super().format(record)
        saved = record.exc_info, record.exc_text
        record.exc_info, record.exc_text = None, None
        try:
            return super().format(record)
        finally:
            record.exc_info, record.exc_text = saved


def _report(command: str, exc: RobobasisError) -> int:
    """One line per deliberate error; the exit status for its kind."""
    if isinstance(exc, SequenceInvalid):  # one line per problem, every problem at once
        for problem in exc.errors:
            sys.stderr.write(f"{problem}\n")
        sys.stderr.write(f"robobasis {command}: {len(exc.errors)} error(s); nothing was run\n")
        return EXIT_BAD_INPUT
    message = " | ".join(str(exc).splitlines())
    sys.stderr.write(f"robobasis {command}: error: {message}\n")
    return EXIT_BAD_INPUT if isinstance(exc, KeyError | ValueError) else EXIT_FAILED


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    _setup_logging(args.debug)
    try:
        return int(args.func(args))
    except RobobasisError as exc:
        return _report(args.command, exc)
    except KeyboardInterrupt:
        sys.stderr.write(f"robobasis {args.command}: interrupted\n")
        return EXIT_INTERRUPTED
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError) as exc:
        sys.stderr.write(f"robobasis {args.command}: error: {exc}\n")  # a path the user gave
        return EXIT_FAILED
    except BrokenPipeError:  # the reader (`| head`) went away: nothing left to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:
        log.getChild("bug").error(
            "internal error in `robobasis %s`: %s: %s (a bug; traceback in %s, or run with "
            "--debug)",
            args.command,
            type(exc).__name__,
            exc,
            log_file(),
            exc_info=exc,
        )
        return EXIT_BUG


def entry() -> NoReturn:
    """The console script and `python -m robobasis`: main(), then an exit without the
    interpreter's last garbage collections over what the command leaves alive.

    CPython collects every tracked object twice or more while it tears the modules down; with
    Pinocchio, pydantic and the schemas loaded (~40,000 objects) that took 40-100 ms of a
    0.5 s `robobasis fk` here, more than the command's own work. `gc.freeze()` takes the
    objects alive at the end out of those collections; the rest of the exit is unchanged:
    atexit handlers, threads joined, buffers flushed, objects freed by their reference
    counts. Only reference cycles among them are left to the operating system, and young
    garbage is collected first. Not after a command that loaded a nanobind extension (OMPL's,
    for planning): nanobind lists every object of its types alive at its teardown as leaked
    on stderr, and those cycles (its types) are what the freeze keeps. (Not in main(): a
    process that calls main() goes on, and would never free the frozen objects.)"""
    status = main()
    if not _nanobind_loaded():
        gc.collect(1)
        gc.freeze()
    raise SystemExit(status)


def _nanobind_loaded() -> bool:
    """Whether an extension module built with nanobind is loaded (its types' metaclass
    comes from nanobind); ~1 ms over the modules a command loads."""
    for module in list(sys.modules.values()):
        # modules' own dictionaries only: sys.modules may hold other objects, and a lazy
        # module's __getattr__ would import (or raise) at this late hour
        if not isinstance(module, ModuleType):
            continue
        namespace = vars(module)
        file = namespace.get("__file__")
        if isinstance(file, str) and not file.endswith((".so", ".pyd")):
            continue  # Python source: its types are not nanobind's
        for value in list(namespace.values()):
            if isinstance(value, type) and type(value).__module__ == "nanobind":
                return True
    return False


if __name__ == "__main__":
    entry()
