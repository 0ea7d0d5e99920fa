"""pybullet, imported once with its C-level "pybullet build time" banner kept off the
terminal (it would land in the middle of robobasis's own output, or in a script's stderr).

Import it as `from robobasis.core._pybullet import p`.
"""

from __future__ import annotations

import os
import sys


def _import_quietly() -> object:
    sys.stderr.flush()
    sys.stdout.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet

        return pybullet
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


_import_quietly()
import pybullet as p  # noqa: E402 (already imported above, quietly)

__all__ = ["p"]
