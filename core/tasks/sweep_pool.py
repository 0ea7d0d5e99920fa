"""The local worker pool of a sweep: points in worker processes, a crashed worker costs only
the point it was running.

concurrent.futures marks the whole pool broken when one worker dies (a segfault in native
code, the OOM killer, kill -9) and fails every pending point with BrokenProcessPool. Here at
most `workers` points are in flight, so a crash leaves a handful of suspects: each runs
again alone in a one-worker pool, which finds the point that kills its worker (recorded as
failed, reason worker_crashed) and runs the innocent ones. Then the sweep goes on in
parallel. Workers die with the sweep (Linux: PR_SET_PDEATHSIG), so a kill -9 of the sweep
leaves no orphans running points for minutes.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
from collections import deque
from collections.abc import Generator, Iterator
from concurrent.futures import ALL_COMPLETED, FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Literal

from robobasis.core.errors import RobobasisError
from robobasis.core.tasks.sweep_points import Point, init_worker, run_point

OnCrash = Literal["continue", "stop"]
PR_SET_PDEATHSIG = 1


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


def _parallel(
    queue: deque[Point], args: tuple[Any, ...], workers: int
) -> Generator[dict[str, Any], None, list[Point]]:
    """Run from the queue with at most `workers` points in flight until it is empty or a
    worker dies; returns the points in flight at the crash (none if there was none)."""
    pool = _pool(workers, args)
    in_flight: dict[Future[dict[str, Any]], Point] = {}
    suspects: list[Point] = []
    try:
        while queue or in_flight:
            broken = False
            while queue and len(in_flight) < workers:
                point = queue.popleft()
                try:
                    in_flight[pool.submit(run_point, point)] = point
                except BrokenProcessPool:  # a worker died since the last wait: no more work
                    queue.appendleft(point)
                    broken = True
                    break
            done, _ = wait(in_flight, return_when=ALL_COMPLETED if broken else FIRST_COMPLETED)
            for future in done:
                point = in_flight.pop(future)
                try:
                    record = future.result()
                except BrokenProcessPool:
                    suspects.append(point)
                    continue
                yield record
            if suspects or broken:  # (broken with no suspect: an idle worker died)
                suspects.extend(in_flight.values())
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
        max_workers=workers, initializer=_init_mortal_worker, initargs=(os.getpid(), *args)
    )


def _init_mortal_worker(parent: int, *args: Any) -> None:
    """A worker that the kernel kills when the sweep dies, then the sweep's own worker."""
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() != parent:  # the sweep died before the line above ran
            os._exit(1)
    init_worker(*args)
