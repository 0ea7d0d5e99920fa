"""The command line's parser: every command, its arguments and options.

A command's code is imported only when it runs (`Command`): the parser itself needs none of
it, and `robobasis fk` loads nothing of the benchmarks, the task runner or the live view.
"""

from __future__ import annotations

import argparse
import importlib
import math
import re
import sys
from pathlib import Path
from typing import Any, NoReturn

from robobasis.cli._common import DEFAULT_REPLAY

DESCRIPTION = "The `robobasis` command line."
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
PEER_SUITES = ("ik", "dmp", "vision")
"""The suites that measure peer libraries beside robobasis with --peers (targets always does)."""


class Command:
    """A command's function, `robobasis.cli.<module>.<function>(args)`, imported when called."""

    def __init__(self, module: str, function: str) -> None:
        self.module, self.function = module, function

    def __call__(self, args: argparse.Namespace) -> int:
        module = importlib.import_module(f"robobasis.cli.{self.module}")
        return int(getattr(module, self.function)(args))

    def __repr__(self) -> str:
        return f"Command({self.module!r}, {self.function!r})"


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
    parser = _Parser(prog="robobasis", description=DESCRIPTION)
    _global_options(parser, lambda value: value)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, lambda value: argparse.SUPPRESS)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def add(name: str, help: str) -> argparse.ArgumentParser:
        return sub.add_parser(name, help=help, parents=[common])  # type: ignore[list-item]

    p = add("robots", help="list the registered robots and the plugins that failed")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=Command("robots", "cmd_robots"))

    p = add("fk", help="tool pose in the robot's base frame")
    p.add_argument("robot")
    p.add_argument("joints", nargs="+", type=float, metavar="Q")
    p.add_argument("--deg", action="store_true", help="joint values in degrees")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=Command("kinematics", "cmd_fk"))

    p = add("ik", help="joints that reach a pose (or a position) in the base frame")
    p.add_argument("robot")
    p.add_argument("--position", nargs=3, type=_finite, required=True, metavar=("X", "Y", "Z"))
    p.add_argument("--quaternion-xyzw", nargs=4, type=_finite, metavar=("X", "Y", "Z", "W"))
    p.add_argument("--seed", nargs="+", type=float, metavar="Q")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=Command("kinematics", "cmd_ik"))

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
    p.set_defaults(func=Command("bench", "cmd_bench"))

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
    p.set_defaults(func=Command("teach", "cmd_teach"))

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
    p.set_defaults(func=Command("sweep", "cmd_sweep"))

    p = add("contract", help="run the adapter contract suite on an installed adapter")
    p.add_argument("adapter", metavar="NAME")
    p.set_defaults(func=Command("contract", "cmd_contract"))

    p = add("validate", help="check a sequence file before running it")
    p.add_argument("file", type=Path)
    p.add_argument("--robot", help="robot to check it for (default: the file's robot:)")
    p.set_defaults(func=Command("tasks", "cmd_validate"))

    p = add("run", help="run a sequence file on a robot")
    p.add_argument("file", type=Path)
    p.add_argument("--robot", help="robot to run on (default: the file's robot:)")
    p.add_argument("--json", type=Path, default=None, metavar="OUT", help="write the results here")
    p.add_argument(
        "--replay",
        type=Path,
        nargs="?",
        const=Path(DEFAULT_REPLAY),
        default=None,
        metavar="HTML",
        help="write a 3-D replay of the run, one HTML file that opens offline in a browser "
        "(default file: runs/DATE-TIME/replay.html)",
    )
    p.set_defaults(func=Command("tasks", "cmd_run"))

    p = add("schema", help="write the JSON Schema files (./schemas/json/)")
    p.add_argument(
        "--out", type=Path, default=None, help="folder (default: ./schemas/json/ under the cwd)"
    )
    p.add_argument("--check", action="store_true", help="fail if the files are out of date")
    p.set_defaults(func=Command("schema", "cmd_schema"))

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
    p.set_defaults(func=Command("thesis", "cmd_experiments"))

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
    p.set_defaults(func=Command("view", "cmd_view"))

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
    p.set_defaults(func=Command("thesis", "cmd_demo"))
    return parser
