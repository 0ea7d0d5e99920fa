"""A sweep's results file (JSON Lines): one writer at a time, never replaced by accident,
repaired before a resume, validated when read.

The file is the only copy of hours of work, so: a sweep refuses to start on an existing file
unless told to resume or to overwrite it; an exclusive lock (filelock, next to the file)
makes a second sweep on the same file fail at once instead of interleaving or writing to a
deleted inode; a torn last line (a crash mid-write) is cut off before a resume appends, so
the next record does not glue onto it; and a record that is not a point of this spec, or a
point seen before, is reported and never counted.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NamedTuple

from filelock import FileLock, Timeout
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from robobasis.core.errors import ConfigError
from robobasis.core.fileio import strict_json
from robobasis.core.fileio.messages import describe_validation_error
from robobasis.core.fileio.reading import read_text


class ResultsBusy(ConfigError):
    """Another sweep holds the results file's lock."""


class ResultsExist(ConfigError):
    """The results file holds records and the sweep was told neither to resume nor to
    overwrite."""


class SweepRecord(BaseModel):
    """The fields every results line must have; the outcome's other fields ride along."""

    model_config = ConfigDict(extra="allow", frozen=True)

    key: str = Field(min_length=1)
    """The point's identity (robot and values, as JSON)."""
    robot: str = Field(min_length=1)
    values: dict[str, Any]
    status: str = Field(min_length=1)
    reason: str = ""
    position_error: float | None = None
    """Final position error (m), when the point has one."""


class ResultsRead(NamedTuple):
    """The usable records of a results file and what was wrong with the rest."""

    records: list[dict[str, Any]]
    """Valid records, each point once (its first record), in file order."""
    problems: list[str]
    """One line per record left out: 'FILE:LINE: why'."""


@contextlib.contextmanager
def exclusive(path: Path) -> Iterator[None]:
    """Hold the results file's lock (PATH.lock) for the duration; ResultsBusy if another
    sweep holds it."""
    lock = FileLock(f"{path}.lock")
    try:
        lock.acquire(timeout=0)
    except Timeout:
        raise ResultsBusy(
            f"{path}: another sweep is writing it (its lock {path}.lock is held); wait for "
            "that sweep to finish, or give this one another --out"
        ) from None
    try:
        yield
    finally:
        lock.release()


def check_output(path: Path, *, resume: bool, overwrite: bool) -> None:
    """Refuse, before the lock file is made, an output that is a folder, or that holds
    results when neither resume nor overwrite says what to do with them."""
    if resume and overwrite:
        raise ConfigError("--resume and --overwrite exclude each other: choose one")
    if path.is_dir():
        raise ConfigError(f"{path}: a folder, not a results file; give --out a file name")
    if resume or overwrite or not path.exists() or path.stat().st_size == 0:
        return
    lines = sum(1 for line in read_text(path).splitlines() if line.strip())
    raise ResultsExist(
        f"{path} already holds {lines} result lines; pass --resume to run only the "
        "missing points, or --overwrite to replace them"
    )


def prepare(path: Path, *, resume: bool, overwrite: bool) -> str | None:
    """Make the file ready to append to, under the lock: check_output again (another sweep
    may have written it meanwhile); before a resume, cut off a torn last line. Returns a
    note for the user about what was repaired, or None."""
    check_output(path, resume=resume, overwrite=overwrite)
    if not path.exists() or path.stat().st_size == 0:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.touch()
        return None
    if overwrite:
        path.write_text("")
        return None
    data = path.read_bytes()
    if data.endswith(b"\n"):
        return None
    keep = data.rfind(b"\n") + 1
    with path.open("r+b") as handle:
        handle.truncate(keep)
    return (
        f"{path}: cut off a torn last line ({len(data) - keep} bytes, a write that did not "
        "finish); its point runs again"
    )


def check_results(path: Path, keys: set[str] | None = None) -> ResultsRead:
    """Validated records; with keys, a record of another point is foreign, and left out."""
    records: list[dict[str, Any]] = []
    problems: list[str] = []
    first_line: dict[str, int] = {}
    for number, line in enumerate(read_text(path).splitlines(), start=1):
        if not line.strip():
            continue
        where = f"{path}:{number}"
        try:
            data = json.loads(line)
            record = SweepRecord.model_validate(data)
        except json.JSONDecodeError as exc:
            problems.append(f"{where}: not JSON ({exc.msg}); left out")
            continue
        except ValidationError as exc:
            why = describe_validation_error(exc, SweepRecord)
            problems.append(f"{where}: not a sweep record ({why}); left out")
            continue
        if keys is not None and record.key not in keys:
            problems.append(f"{where}: not a point of this sweep ({record.key}); left out")
            continue
        if record.key in first_line:
            problems.append(
                f"{where}: point {record.key} again (first on line {first_line[record.key]}); "
                "counted once"
            )
            continue
        first_line[record.key] = number
        records.append(data)
    return ResultsRead(records, problems)


def json_line(record: dict[str, Any]) -> str:
    """The record as one line of strict JSON (a NaN or infinity becomes null, listed under
    `non_finite`)."""
    return strict_json.dumps(record, sort_keys=True)
