"""The `robobasis` command line.

Every deliberate error (a `RobobasisError`) is one line on stderr naming what was wrong and
the valid choices. Exit status: 0 done; 1 the work ran and failed (a failed step, a failed
goal) or a failure while running; 2 bad input (command line, files, values); 3 a bug (any
other exception: one line, its traceback logged to the log file, or on stderr with --debug);
130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from robobasis.cli._common import EXIT_BUG, EXIT_FAILED, EXIT_INTERRUPTED, CommandError
from robobasis.cli._logging import log, log_file, report, setup_logging
from robobasis.cli._parser import build_parser
from robobasis.core.errors import RobobasisError


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command (argv: the arguments after `robobasis`, sys.argv's by default) and
    return its exit status; every error is reported, none raised."""
    parser = build_parser()
    args = parser.parse_args(argv)
    setup_logging(args.debug)
    try:
        return int(args.func(args))
    except RobobasisError as exc:
        return report(args.command, exc)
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


__all__ = ["CommandError", "build_parser", "entry", "log_file", "main"]
