"""Sweeps: many independent runs (robots x grid points), in parallel, streamed to JSON Lines.

Points run in worker processes (a local pool by default, or Ray tasks on a cluster). Each
worker builds its robots and executors once and reuses them across points: loading a robot
into pybullet takes 0.2-1.4 s, which would dominate if done per point. Results are appended
to a JSON Lines file as points finish, so an interrupted sweep loses nothing and `resume`
skips the points already there. The file is locked while a sweep writes it and never replaced
unless asked (sweep_results.py); a crashed worker costs only its point (sweep_pool.py).
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from robobasis.core.bounds import MAX_WORKERS
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.sweep_points import (
    Point,
    Worker,
    load_spec,
    points,
)
from robobasis.core.tasks.sweep_pool import OnCrash, run_in_pool
from robobasis.core.tasks.sweep_results import (
    check_output,
    check_results,
    exclusive,
    json_line,
    prepare,
)
from robobasis.schemas.sweep import SweepSpec


def done_keys(results: Path, keys: set[str] | None = None) -> set[str]:
    """Keys of the points a results file already holds (valid records only; with keys, only
    the points of this sweep)."""
    if not results.is_file():
        return set()
    return {r["key"] for r in check_results(results, keys).records}


class Progress:
    """A one-line progress bar with rate and ETA (on stderr)."""

    def __init__(self, total: int, stream: Any = None) -> None:
        # sys.stderr as it is now, not as it was at import (a test's capture may have closed it)
        self.stream = sys.stderr if stream is None else stream
        self.total, self.done, self.started = total, 0, time.perf_counter()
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
    overwrite: bool = False,
    on_crash: OnCrash = "continue",
    ray_address: str | None = None,
    progress: Callable[[], None] | None = None,
    notes: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every point not yet in results, appending each record as its point finishes.

    An existing results file needs resume (run only the missing points) or overwrite (start
    again); a second sweep on the same file fails at once (ResultsBusy). Errors a worker would
    raise (an unknown robot or behavior) are raised here, before any worker starts. notes:
    where to say what was repaired or left out (stderr by default)."""
    if workers is not None:
        MAX_WORKERS.check(workers, "the sweep's workers (--workers)")
    say = notes or (lambda text: print(text, file=sys.stderr))
    spec = load_spec(spec_path)
    every = points(spec)
    _check_spec(spec, config)
    check_output(results, resume=resume, overwrite=overwrite)
    results.parent.mkdir(parents=True, exist_ok=True)
    with exclusive(results):
        note = prepare(results, resume=resume, overwrite=overwrite)
        if note:
            say(note)
        keys = {p.key for p in every}
        read = check_results(results, keys)
        for problem in read.problems:
            say(problem)
        finished = {r["key"] for r in read.records}
        todo = [p for p in every if p.key not in finished]
        bar = Progress(len(todo))
        tick = progress or bar.advance
        args = (config, spec.executor, spec, spec_path.resolve().parent)
        out = []
        with results.open("a") as sink:
            # a worker per point at most: more would only start processes that wait for nothing
            size = min(workers or os.cpu_count() or 1, max(len(todo), 1))
            for record in _execute(todo, args, size, on_crash, ray_address):
                sink.write(json_line(record) + "\n")
                sink.flush()
                out.append(record)
                tick()
    return out


def _check_spec(spec: SweepSpec, config: Path | None) -> None:
    """What every worker would find wrong, found once here: unknown robots and behaviors."""
    registry = RobotRegistry.load(config, executor=spec.executor)
    names = [b for b in (spec.behavior, spec.before_each and spec.before_each.behavior) if b]
    for robot in spec.robots:
        built = registry.robot(robot)
        for name in names:
            registry.behaviors.for_robot(name, built)


def _execute(
    todo: list[Point],
    args: tuple[Any, ...],
    workers: int,
    on_crash: OnCrash,
    ray_address: str | None,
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
    yield from run_in_pool(todo, args, workers, on_crash)


def read_results(path: Path, keys: set[str] | None = None) -> list[dict[str, Any]]:
    """The valid records of a results file, each point once, in file order."""
    return check_results(path, keys).records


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
