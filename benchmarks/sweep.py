"""`robobasis bench sweep`: points per second of a sweep with 1 and 2 workers.

The kinematic sweep is sweeps/reach_grid.yaml (reach with the tool down, home before each
point, the three built-in robots) on a finer grid of the same box: `kinematic_points` points
(10,125 by default, a 15 x 15 x 15 grid per robot). The pybullet sweep is the UR5 on a
5 x 5 x 4 grid. Each runs four times, with 1, 2, 2 and 1 workers, and a rate is the points
of its two runs over their seconds; speedup = (rate with 2) / (rate with 1). The order
cancels a drift of the machine's speed that is steady over the four runs: run once each,
one after the other, a sweep read 2.33x beside a ceiling of 1.22x. The times include
starting the worker processes, building the robots in them and the plots.

The machine's own ceiling is measured beside it: the same CPU-bound work (UR5 IK solves) in
one process, then in two at once. On a VM whose two vCPUs share a core's resources the two
run slower each, and no sweep can scale past that.
"""

from __future__ import annotations

import math
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import yaml
from robobasis.core.tasks.sweep import run_sweep
from robobasis.core.tasks.sweep_report import write_plots

from .ik import machine

REACH_GRID_ROBOTS = ["hp3jc", "ur5", "baxter"]
ORDER = (1, 2, 2, 1)
"""Workers of the runs of each sweep, in turn."""
REACH_GRID_BOX = {"x": (0.25, 0.41), "y": (-0.10, 0.10), "z": (0.05, 0.26)}


class _Run(NamedTuple):
    """One run of a sweep."""

    points: int
    seconds: float
    """The whole run, plots included."""
    plots_seconds: float
    succeeded: int


def _spec(folder: Path, executor: str, robots: list[str], side: int, z_side: int) -> Path:
    spec = {
        "behavior": "reach",
        "robots": robots,
        "executor": executor,
        "before_each": {"behavior": "home"},
        "input": {
            "target_position": "${point}",
            "orientation": [1.0, 0.0, 0.0, 0.0],
            "path": "joint",
        },
        "grid": {
            axis: np.linspace(low, high, z_side if axis == "z" else side).round(4).tolist()
            for axis, (low, high) in REACH_GRID_BOX.items()
        },
    }
    path = folder / f"{executor}.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def run(kinematic_points: int = 10_000, pybullet_points: int = 100) -> dict[str, Any]:
    """The report: per sweep, seconds and rate with 1 and 2 workers, the speedup, the plots'
    seconds, and the machine's ceiling. pybullet_points=0 leaves the pybullet sweep out."""
    side = max(1, round((kinematic_points / len(REACH_GRID_ROBOTS)) ** (1 / 3)))
    sweeps = [("kinematic", REACH_GRID_ROBOTS, side, side)]
    if pybullet_points > 0:
        sweeps.append(("pybullet", ["ur5"], max(1, round((pybullet_points / 4) ** 0.5)), 4))
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for executor, robots, grid_side, z_side in sweeps:
            spec = _spec(folder, executor, robots, grid_side, z_side)
            runs: dict[int, list[_Run]] = {1: [], 2: []}
            for k, workers in enumerate(ORDER):
                t0 = time.perf_counter()
                records = run_sweep(
                    spec,
                    folder / f"{executor}-{k}.jsonl",
                    workers=workers,
                    progress=lambda: None,
                    notes=lambda _: None,
                )
                t1 = time.perf_counter()
                write_plots(records, folder / f"{executor}-{k}-plots")
                elapsed = time.perf_counter() - t0
                succeeded = sum(r["status"] == "succeeded" for r in records)
                runs[workers].append(_Run(len(records), elapsed, elapsed - (t1 - t0), succeeded))
            rates = {}
            for workers, done in runs.items():
                rates[workers] = sum(r.points for r in done) / sum(r.seconds for r in done)
                results.append(
                    {
                        "executor": executor,
                        "points": done[0].points,
                        "workers": workers,
                        "runs": len(done),
                        "seconds": [r.seconds for r in done],
                        "plots_seconds": [r.plots_seconds for r in done],
                        "points_per_second": rates[workers],
                        "succeeded": min(r.succeeded for r in done),
                    }
                )
            results.append(
                {"executor": executor, "speedup_2_workers": rates[2] / rates[1], "target": 1.8}
            )
    results.append({"machine_ceiling_2_processes": machine_ceiling()})
    return {"benchmark": "sweep", "machine": machine(), "results": results}


def machine_ceiling(solves: int = 1000, rounds: int = 3) -> float:
    """Throughput of two processes at once over one, on the same CPU-bound work: the best
    time of each over `rounds`, one and two taking turns (measured once, a slow minute
    under one of them read a ceiling of 1.02x beside a sweep that scaled 2.09x)."""
    one, two = math.inf, math.inf
    with ProcessPoolExecutor(max_workers=2, initializer=_make_solver) as pool:
        list(pool.map(_busy, [10, 10]))  # both workers started
        for _ in range(rounds):
            t0 = time.perf_counter()
            pool.submit(_busy, solves).result()
            one = min(one, time.perf_counter() - t0)
            t0 = time.perf_counter()
            list(pool.map(_busy, [solves, solves]))
            two = min(two, time.perf_counter() - t0)
    return 2 * one / two


_SOLVER: Any = None


def _make_solver() -> None:
    global _SOLVER
    from robobasis.core.framework.registry import RobotRegistry
    from robobasis.core.kinematics.ik import LevenbergMarquardtIK

    _SOLVER = LevenbergMarquardtIK(RobotRegistry.load(None).robot("ur5").model)


def _busy(solves: int) -> None:
    """UR5 numeric IK solves: the Python + Pinocchio mix of a kinematic sweep point."""
    model = _SOLVER.model
    rng = np.random.default_rng(0)
    for _ in range(max(1, solves // 10)):
        target = model.fk(model.random_configuration(rng))
        for _ in range(10):
            _SOLVER.solve_pose(target, model.random_configuration(rng))
