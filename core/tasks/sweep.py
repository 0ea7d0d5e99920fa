"""Sweeps: many independent runs (robots x grid points), in parallel, streamed to JSON Lines.

Points run in worker processes (a local pool by default, or Ray tasks on a cluster). Each
worker builds its robots and executors once and reuses them across points: loading a robot
into pybullet takes 0.2-1.4 s, which would dominate if done per point. Results are appended
to a JSON Lines file as points finish, so an interrupted sweep loses nothing and `resume`
skips the points already there.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from robobasis.core.bounds import MAX_WORKERS
from robobasis.core.tasks.sweep_points import (
    Point,
    Worker,
    init_worker,
    load_spec,
    points,
    run_point,
)


def done_keys(results: Path) -> set[str]:
    """Keys of the points a results file already holds (a torn last line is ignored)."""
    if not results.is_file():
        return set()
    keys = set()
    for line in results.read_text().splitlines():
        try:
            keys.add(json.loads(line)["key"])
        except (json.JSONDecodeError, KeyError, TypeError):
            continue
    return keys


class Progress:
    """A one-line progress bar with rate and ETA (on stderr)."""

    def __init__(self, total: int, stream: Any = sys.stderr) -> None:
        self.total, self.done, self.started, self.stream = total, 0, time.perf_counter(), stream
        self._drawn = 0.0

    def advance(self) -> None:
        self.done += 1
        now = time.perf_counter()
        if now - self._drawn < 0.1 and self.done < self.total:  # at most ten redraws a second
            return
        self._drawn = now
        elapsed = now - self.started
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        width = 30
        filled = int(width * self.done / max(self.total, 1))
        self.stream.write(
            f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
            f"{rate:.1f} points/s, ETA {eta:.0f} s "
        )
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def run_sweep(
    spec_path: Path,
    results: Path,
    *,
    config: Path | None = None,
    workers: int | None = None,
    resume: bool = False,
    ray_address: str | None = None,
    progress: Callable[[], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every point not yet in results (all of them unless resume), appending as they finish."""
    if workers is not None:
        MAX_WORKERS.check(workers, "the sweep's workers (--workers)")
    spec = load_spec(spec_path)
    todo = points(spec)
    if resume:
        finished = done_keys(results)
        todo = [p for p in todo if p.key not in finished]
    elif results.exists():
        results.unlink()
    results.parent.mkdir(parents=True, exist_ok=True)
    bar = Progress(len(todo))
    tick = progress or bar.advance
    args = (config, spec.executor, spec, spec_path.resolve().parent)
    out = []
    with results.open("a") as sink:
        # a worker per point at most: more would only start processes that wait for nothing
        size = min(workers or os.cpu_count() or 1, max(len(todo), 1))
        for record in _execute(todo, args, size, ray_address):
            sink.write(json.dumps(record, sort_keys=True) + "\n")
            sink.flush()
            out.append(record)
            tick()
    return out


def _execute(
    todo: list[Point], args: tuple[Any, ...], workers: int, ray_address: str | None
) -> Iterator[dict[str, Any]]:
    if not todo:
        return
    if ray_address is not None:
        from robobasis.core.tasks import sweep_ray

        yield from sweep_ray.execute(todo, args, workers, ray_address)
        return
    if workers == 1:  # in-process: no pool to start
        worker = Worker(*args)
        for point in todo:
            yield worker.run(point)
        return
    with ProcessPoolExecutor(max_workers=workers, initializer=init_worker, initargs=args) as pool:
        futures = [pool.submit(run_point, point) for point in todo]
        for future in as_completed(futures):
            yield future.result()


def read_results(path: Path) -> list[dict[str, Any]]:
    """The records of a results file, in file order (torn lines skipped)."""
    records = []
    for line in path.read_text().splitlines():
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return records


def summarise(records: Iterable[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per robot: points, success rate, position error percentiles (mm)."""
    by_robot: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        by_robot.setdefault(r["robot"], []).append(r)
    summary = {}
    for robot, rows in sorted(by_robot.items()):
        ok = [r for r in rows if r["status"] == "succeeded"]
        errors = sorted(
            r["position_error"] * 1e3 for r in ok if r.get("position_error") is not None
        )

        def pct(q: float, e: list[float] = errors) -> float | None:
            return e[min(len(e) - 1, int(q * (len(e) - 1) + 0.5))] if e else None

        summary[robot] = {
            "points": len(rows),
            "succeeded": len(ok),
            "success_rate": len(ok) / len(rows),
            "error_p50_mm": pct(0.5),
            "error_p95_mm": pct(0.95),
            "error_max_mm": pct(1.0),
        }
    return summary
