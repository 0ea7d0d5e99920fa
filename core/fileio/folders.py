"""Output folders checked before the work that fills them, so that a run is never lost to
a path that turns out to be a file, or a folder nobody may write, after it has run."""

from __future__ import annotations

import os
from pathlib import Path

from robobasis.core.errors import ConfigError


def check_output_folder(path: Path, what: str) -> None:
    """ConfigError in one line, naming what the folder is for, if path cannot be a folder
    robobasis writes into: it is a file, a file stands where one of its parents should be,
    or the nearest existing folder is not writable. Creates nothing."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{what} {path}: a file, not a folder; give a folder (or a new name)")
    existing = path
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        raise ConfigError(
            f"{what} {path}: {existing} is a file, so the folder cannot be made; give a folder"
        )
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ConfigError(f"{what} {path}: {existing} is not writable (permission denied)")
