"""`robobasis bench ik`: IK success rate and time per solve on every robot.

Protocol: per robot, `samples` configurations drawn uniformly inside the joint limits
(fixed seed), targets by FK, IK seeds drawn inside the limits independently. Success means
position error < 0.1 mm, rotation error < 1e-3 rad and every joint inside its limits.
Times are wall-clock per solve, garbage collection paused, after a warm-up; the solves are
repeated `rounds` times and the percentiles are over all of them.
"""

from __future__ import annotations

import gc
import os
import platform
import time
from typing import Any

import numpy as np
from robobasis.core.framework.registry import RobotRegistry

POSITION_OK = 1e-4
ROTATION_OK = 1e-3


def machine() -> dict[str, Any]:
    """What the numbers were measured on."""
    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
    }


def run(
    registry: RobotRegistry, names: list[str], *, samples: int = 300, rounds: int = 3, seed: int = 0
) -> dict[str, Any]:
    """The benchmark report as a JSON-ready dict."""
    results = []
    for name in names:
        robot = registry.robot(name)
        model, ik = robot.model, robot.ik
        rng = np.random.default_rng(seed)
        configs = [model.random_configuration(rng) for _ in range(samples)]
        seeds = [model.random_configuration(rng) for _ in range(samples)]
        targets = [model.fk(q) for q in configs]
        for target, start in list(zip(targets, seeds, strict=True))[: min(20, samples)]:
            ik.solve_pose(target, start)  # warm-up
        times: list[float] = []
        ok = 0
        position_errors: list[float] = []
        gc_was_enabled = gc.isenabled()
        gc.disable()
        try:
            for r in range(rounds):
                for target, start in zip(targets, seeds, strict=True):
                    t0 = time.perf_counter()
                    result = ik.solve_pose(target, start)
                    times.append(time.perf_counter() - t0)
                    if r == 0:
                        good = (
                            result.success
                            and result.position_error < POSITION_OK
                            and result.rotation_error < ROTATION_OK
                            and model.within_limits(result.joints)
                        )
                        ok += good
                        position_errors.append(result.position_error)
        finally:
            if gc_was_enabled:
                gc.enable()
        us = np.array(times) * 1e6
        results.append(
            {
                "robot": name,
                "dof": model.dof,
                "solver": type(ik).__name__,
                "samples": samples,
                "rounds": rounds,
                "success_percent": 100.0 * ok / samples,
                "median_us": float(np.median(us)),
                "p95_us": float(np.percentile(us, 95)),
                "max_us": float(us.max()),
                "max_position_error_m": float(np.max(position_errors)),
            }
        )
    return {"benchmark": "ik", "machine": machine(), "results": results}


def format_table(report: dict[str, Any]) -> str:
    """The report as a fixed-width table."""
    lines = [f"{'robot':<8} {'solver':<22} {'success':>8} {'median':>10} {'p95':>10}"]
    for r in report["results"]:
        lines.append(
            f"{r['robot']:<8} {r['solver']:<22} {r['success_percent']:7.1f}% "
            f"{r['median_us']:8.0f}us {r['p95_us']:8.0f}us"
        )
    return "\n".join(lines)
