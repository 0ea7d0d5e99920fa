"""Text that a slow, pure function makes, kept on disk for the next process: the user's cache
folder, one file per set of inputs.

An entry is named by the SHA-256 of everything its text depends on (the caller lists it: the
data, the generating code, the versions of the libraries it calls), so a changed input makes
a new entry and never reads an old one. Its first line is the SHA-256 of the rest: an entry
damaged on disk is made again. A folder that cannot be written costs only the time of making
the text, every time.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Callable, Iterable
from pathlib import Path

from robobasis.core.fileio.atomic import write_atomically

log = logging.getLogger(__name__)


def cache_folder() -> Path:
    """$XDG_CACHE_HOME/robobasis, else ~/.cache/robobasis (also where the log file is)."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "robobasis"


def cached_text(kind: str, inputs: Iterable[str], make: Callable[[], str]) -> str:
    """make()'s text, read from the cache when the same inputs made it before (kind: the
    subfolder, e.g. "dh-urdf")."""
    digest = hashlib.sha256()
    for part in inputs:
        digest.update(hashlib.sha256(part.encode()).digest())  # no two lists hash alike
    path = cache_folder() / kind / f"{digest.hexdigest()}.txt"
    try:
        header, _, text = path.read_text(encoding="utf-8").partition("\n")
        if header == _checksum(text):
            return text
        log.debug("cache entry %s is damaged: made again", path)
    except (OSError, UnicodeDecodeError):
        pass  # not made yet, or unreadable
    text = make()
    try:
        write_atomically(path, f"{_checksum(text)}\n{text}")
    except OSError as exc:
        log.debug("cache entry %s not written: %s", path, exc)
    return text


def distribution_versions(names: Iterable[str]) -> list[str]:
    """'name version' of each installed distribution ('name absent' if it is not): the part
    of a cache entry's inputs that names the libraries which made its text."""
    from importlib import metadata  # here: the CLI imports this module for every command

    versions = []
    for name in names:
        try:
            versions.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            versions.append(f"{name} absent")
    return versions


def _checksum(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


__all__ = ["cache_folder", "cached_text", "distribution_versions"]
