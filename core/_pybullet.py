"""pybullet, imported on first use with its C-level "pybullet build time" banner kept off
the terminal (it would land in the middle of robobasis's own output, or in a script's
stderr).

Import it as `from robobasis.core._pybullet import p`; wrap loads in `silenced()`. Importing
pybullet costs 0.2 s, which a command that never simulates (`robobasis fk`) does not pay.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any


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


class _Pybullet:
    """Stands for the pybullet module; the first attribute asked for imports it."""

    def __getattr__(self, name: str) -> Any:
        with silenced():
            import pybullet
        value = getattr(pybullet, name)
        setattr(self, name, value)  # later lookups are plain attribute reads
        return value


p: Any = _Pybullet()

__all__ = ["p", "silenced"]
