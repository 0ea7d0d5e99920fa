"""The local worker pool of a sweep: points in worker processes, a crashed worker costs only
the point it was running.

Points go to the workers in chunks of about a quarter second of work (one task per point
cost more than the points on a kinematic sweep: 2 workers ran slower than one), two chunks
per worker in flight. concurrent.futures marks the whole pool broken when one worker dies (a
segfault in native code, the OOM killer, kill -9) and fails every pending chunk with
BrokenProcessPool. The points of the chunks in flight are the suspects: each runs again
alone in a one-worker pool, which finds the point that kills its worker (recorded as
failed, reason worker_crashed) and runs the innocent ones. Then the sweep goes on in
parallel. Workers die with the sweep (Linux: PR_SET_PDEATHSIG), so a kill -9 of the sweep
leaves no orphans running points for minutes.
"""

from __future__ import annotations

import ctypes
import functools
import os
import signal
import sys
from collections import deque
from collections.abc import Generator, Iterator
from concurrent.futures import ALL_COMPLETED, FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Literal

from robobasis.core.errors import RobobasisError
from robobasis.core.tasks.sweep_points import Point, init_worker, run_point, run_points

OnCrash = Literal["continue", "stop"]
PR_SET_PDEATHSIG = 1
CHUNK_SECONDS = 0.25
"""Work handed to a worker at once: per-task overhead (pickling, two process switches, the
pool's threads) stays small beside it, and a crash re-runs at most a few seconds of points."""
MAX_CHUNK = 64


class SweepCrashed(RobobasisError, RuntimeError):
    """A worker died and the sweep was told to stop (--on-crash stop); results are kept."""


def crashed_record(point: Point) -> dict[str, Any]:
    """The record of a point whose worker died while running it."""
    return {
        "key": point.key,
        "robot": point.robot,
        "values": point.values,
        "status": "failed",
        "reason": "worker_crashed",
        "message": "the worker process died while running this point (killed, out of memory, "
        "or a crash in native code); the sweep went on",
        "position_error": None,
    }


def run_in_pool(
    todo: list[Point], args: tuple[Any, ...], workers: int, on_crash: OnCrash
) -> Iterator[dict[str, Any]]:
    """Records of every point, as they finish (crashed points included)."""
    queue = deque(todo)
    while queue:
        suspects = yield from _parallel(queue, args, workers)
        if suspects:
            if on_crash == "stop":
                raise SweepCrashed(
                    f"a worker process died while running one of {len(suspects)} points "
                    f"(first {suspects[0].key}); the sweep stopped, the finished results are "
                    "kept: --resume runs the rest"
                )
            yield from _isolated(suspects, args)


class ChunkSize:
    """How many points to hand a worker at once: about CHUNK_SECONDS of work, from the
    seconds the finished points took. One point at first (nothing is known yet); at most
    MAX_CHUNK, so that a crash leaves few suspects and results keep streaming."""

    def __init__(self) -> None:
        self._seconds, self._points = 0.0, 0

    def record(self, seconds: float) -> None:
        self._seconds += seconds
        self._points += 1

    def next(self) -> int:
        if not self._points:
            return 1
        per_point = self._seconds / self._points
        return max(1, min(MAX_CHUNK, int(CHUNK_SECONDS / max(per_point, 1e-6))))


def _parallel(
    queue: deque[Point], args: tuple[Any, ...], workers: int
) -> Generator[dict[str, Any], None, list[Point]]:
    """Run from the queue in chunks, two per worker in flight (one running, one waiting, so
    no worker idles while the sweep writes), until the queue is empty or a worker dies;
    returns the points in flight at the crash (none if there was none)."""
    pool = _pool(workers, args)
    in_flight: dict[Future[list[dict[str, Any]]], list[Point]] = {}
    suspects: list[Point] = []
    size = ChunkSize()
    try:
        while queue or in_flight:
            broken = False
            while queue and len(in_flight) < 2 * workers:
                chunk = [queue.popleft() for _ in range(min(size.next(), len(queue)))]
                try:
                    in_flight[pool.submit(run_points, chunk)] = chunk
                except BrokenProcessPool:  # a worker died since the last wait: no more work
                    queue.extendleft(reversed(chunk))
                    broken = True
                    break
            done, _ = wait(in_flight, return_when=ALL_COMPLETED if broken else FIRST_COMPLETED)
            for future in done:
                chunk = in_flight.pop(future)
                try:
                    records = future.result()
                except BrokenProcessPool:
                    suspects.extend(chunk)
                    continue
                for record in records:
                    size.record(float(record.get("seconds", 0.0)))
                    yield record
            if suspects or broken:  # (broken with no suspect: an idle worker died)
                for chunk in in_flight.values():
                    suspects.extend(chunk)
                return suspects
        return suspects
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _isolated(suspects: list[Point], args: tuple[Any, ...]) -> Iterator[dict[str, Any]]:
    """Each suspect alone in a one-worker pool, a fresh pool after each crash."""
    pool: ProcessPoolExecutor | None = None
    try:
        for point in suspects:
            pool = pool or _pool(1, args)
            try:
                yield pool.submit(run_point, point).result()
            except BrokenProcessPool:
                pool.shutdown(wait=True, cancel_futures=True)
                pool = None
                yield crashed_record(point)
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


def _pool(workers: int, args: tuple[Any, ...]) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(
        max_workers=workers, initializer=functools.partial(_init_mortal_worker, os.getpid(), *args)
    )


def _init_mortal_worker(parent: int, *args: Any) -> None:
    """A worker that the kernel kills when the sweep dies, then the sweep's own worker."""
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() != parent:  # the sweep died before the line above ran
            os._exit(1)
    init_worker(*args)
