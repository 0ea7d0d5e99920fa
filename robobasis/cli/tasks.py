"""`robobasis validate` and `robobasis run`: task files, checked, then run (with a replay)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from robobasis.cli import _common

if TYPE_CHECKING:
    from robobasis.core.replay.recording import Recording


def cmd_validate(args: argparse.Namespace) -> int:
    from robobasis.core.tasks.validation import load_and_validate

    registry = _common.registry(args)
    loaded = load_and_validate(args.file, registry, args.robot)
    default = args.robot or loaded.sequence.robot
    robots = dict.fromkeys(str(step.robot or default) for step in loaded.sequence.steps)
    print(f"{args.file}: valid for {', '.join(robots)} ({len(loaded.sequence.steps)} steps)")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from robobasis.core.tasks.runner import run_sequence

    registry = _common.registry(args)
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
            print(_common.replay_line(write_replay(recording, replay)))
    failed = sum(1 for s in result.steps if s.status != "succeeded")
    where = f"; stopped at {result.stopped_at}: {result.reason}" if result.stopped_at else ""
    print(
        f"{result.status}: {len(result.steps) - failed}/{len(result.steps)} step runs succeeded on "
        f"{result.robot} ({result.executor}) in {result.seconds:.2f} s{where}"
    )
    if args.json:
        print(f"results: {args.json}")
    return 0 if result.status == "succeeded" else (130 if result.status == "interrupted" else 1)


def _replay_path(option: Path | None) -> Path | None:
    """--replay: None (no replay); the default (runs/DATE-TIME/replay.html); a path."""
    if option is None:
        return None
    if str(option) == _common.DEFAULT_REPLAY:
        from datetime import datetime

        return Path("runs") / datetime.now().strftime("%Y%m%d-%H%M%S") / "replay.html"
    return option
