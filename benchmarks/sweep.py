"""`robobasis bench sweep`: points per second of a sweep with 1 and 2 workers.

A 1000-point kinematic sweep (the UR5 reaching a 10 x 10 x 10 grid) and a 100-point pybullet
sweep (5 x 5 x 4), each with 1 and 2 workers; scaling efficiency = (rate with 2) / (2 x rate
with 1). The times include starting the worker processes and building the robots in them.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from robobasis.core.tasks.sweep import run_sweep

from .ik import machine


def _spec(folder: Path, executor: str, n: int) -> Path:
    """n points (a cube of side n^(1/3), rounded down in z) on the UR5 in the shared workspace."""
    side = round(n ** (1 / 3))
    spec = {
        "behavior": "reach",
        "robots": ["ur5"],
        "executor": executor,
        "before_each": {"behavior": "home"},
        "input": {
            "target_position": "${point}",
            "orientation": [1.0, 0.0, 0.0, 0.0],
            "path": "joint",
        },
        "grid": {
            "x": np.linspace(0.25, 0.40, side).round(4).tolist(),
            "y": np.linspace(-0.10, 0.10, side).round(4).tolist(),
            "z": np.linspace(0.05, 0.25, max(1, n // (side * side))).round(4).tolist(),
        },
    }
    path = folder / f"{executor}.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def run(kinematic_points: int = 1000, pybullet_points: int = 100) -> dict[str, Any]:
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for executor, n in (("kinematic", kinematic_points), ("pybullet", pybullet_points)):
            spec = _spec(folder, executor, n)
            rates = {}
            for workers in (1, 2):
                t0 = time.perf_counter()
                records = run_sweep(
                    spec,
                    folder / f"{executor}-{workers}.jsonl",
                    workers=workers,
                    progress=lambda: None,
                )
                elapsed = time.perf_counter() - t0
                rates[workers] = len(records) / elapsed
                results.append(
                    {
                        "executor": executor,
                        "points": len(records),
                        "workers": workers,
                        "seconds": elapsed,
                        "points_per_second": rates[workers],
                        "succeeded": sum(r["status"] == "succeeded" for r in records),
                    }
                )
            results.append({"executor": executor, "scaling_efficiency": rates[2] / (2 * rates[1])})
    return {"benchmark": "sweep", "machine": machine(), "results": results}
