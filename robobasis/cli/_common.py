"""What the commands share: the exit statuses, the registry and robot a command names, JSON
output, and the error for values that parse but make no sense."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robobasis.core.errors import RobobasisError
from robobasis.core.fileio import strict_json

if TYPE_CHECKING:
    from robobasis.core.framework.registry import RobotRegistry
    from robobasis.core.framework.robot import Robot

EXIT_FAILED, EXIT_BAD_INPUT, EXIT_BUG, EXIT_INTERRUPTED = 1, 2, 3, 130
DEFAULT_REPLAY = "<runs/DATE-TIME/replay.html>"
"""The value --replay takes when given without a file: `run` makes runs/DATE-TIME/replay.html."""


class CommandError(RobobasisError, ValueError):
    """A command-line value that parsed but makes no sense (exit status 2)."""


def print_json(data: Any) -> None:
    """Strict JSON: a NaN or infinity is printed as null and listed under non_finite."""
    print(strict_json.dumps(data, indent=2))


def registry(args: argparse.Namespace) -> RobotRegistry:
    """The robots of the command's plugins.toml (--plugins), on its --executor if given."""
    from robobasis.core.framework.registry import RobotRegistry  # here: `--help` needs none

    return RobotRegistry.load(args.plugins, executor=getattr(args, "executor", None))


def robot(args: argparse.Namespace) -> Robot:
    """The robot the command names (args.robot)."""
    return registry(args).robot(args.robot)


def replay_line(path: Path) -> str:
    """What the CLI says of a replay it wrote."""
    return f"replay: {path} ({path.stat().st_size / 1e6:.1f} MB; open it in a browser)"
