"""pybullet, imported once with its C-level "pybullet build time" banner kept off the
terminal (it would land in the middle of robobasis's own output, or in a script's stderr).

Import it as `from robobasis.core._pybullet import p`; wrap loads in `silenced()`.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def silenced() -> Iterator[None]:
    """Bullet's C-level prints (its build banner, b3Warning lines while it loads a URDF) go
    to /dev/null instead of robobasis's output, for the duration."""
    sys.stderr.flush()
    sys.stdout.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


with silenced():
    import pybullet as p

__all__ = ["p", "silenced"]
