"""How the CLI reports: deliberate errors as one line each, internal errors with their
tracebacks in a log file (and on stderr with --debug)."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

from robobasis.cli._common import EXIT_BAD_INPUT, EXIT_FAILED
from robobasis.core.errors import RobobasisError
from robobasis.core.fileio.cache import cache_folder
from robobasis.core.tasks.errors import SequenceInvalid

log = logging.getLogger("robobasis")


def log_file() -> Path:
    """Where internal errors are logged with their tracebacks."""
    return cache_folder() / "robobasis.log"


def setup_logging(debug: bool) -> None:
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


def report(command: str, exc: RobobasisError) -> int:
    """One line per deliberate error; the exit status for its kind."""
    if isinstance(exc, SequenceInvalid):  # one line per problem, every problem at once
        for problem in exc.errors:
            sys.stderr.write(f"{problem}\n")
        sys.stderr.write(f"robobasis {command}: {len(exc.errors)} error(s); nothing was run\n")
        return EXIT_BAD_INPUT
    message = " | ".join(str(exc).splitlines())
    sys.stderr.write(f"robobasis {command}: error: {message}\n")
    return EXIT_BAD_INPUT if isinstance(exc, KeyError | ValueError) else EXIT_FAILED
