"""`robobasis view`: the live 3-D view of a task file as it runs, or of a robot."""

from __future__ import annotations

import argparse
import sys

from robobasis.cli import _common
from robobasis.cli._common import CommandError


def cmd_view(args: argparse.Namespace) -> int:
    """The live view: the scene on localhost, while a task file runs, or a robot at home."""
    import signal
    import time

    from robobasis.core.fileio.folders import check_output_folder
    from robobasis.core.replay.live import LiveView

    if args.file is None and args.robot is None:
        raise CommandError("robobasis view: give a task file to run, or --robot NAME to show")
    registry = _common.registry(args)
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
            print(_common.replay_line(write_replay(view, args.replay)), flush=True)
        if args.hold is None:
            print("serving until Ctrl-C", flush=True)
            while True:
                time.sleep(3600)
        time.sleep(args.hold)
        return status
    finally:
        view.close()
