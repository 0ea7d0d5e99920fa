"""`robobasis bench ik [--peers]`: IK success rate and time per solve on every robot.

Protocol: per robot, `samples` configurations drawn uniformly inside the joint limits
(fixed seed), targets by FK, IK seeds drawn inside the limits independently. Success means
position error < 0.1 mm, rotation error < 1e-3 rad and every joint inside its limits,
measured on a Pinocchio model built separately from the URDF text (not the solver's own
model). Times are wall-clock per solve, garbage collection paused, after a warm-up; the
solves are repeated `rounds` times and the percentiles are over all of them. With peers
(benchmarks/peers.py) every peer solves the same targets from the same seeds in the same
process, the solvers taking turns round by round, and each robobasis row gives its ratio to
the fastest peer at 100 % success (or to the fastest peer at all when none reaches 100 %).
"""

from __future__ import annotations

import gc
import os
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.frames import FloatArray, pose_errors
from robobasis.core.kinematics.model import RobotModel

POSITION_OK = 1e-4
ROTATION_OK = 1e-3
WARM_UP = 20

Solve = Callable[[pin.SE3, FloatArray], FloatArray | None]


def machine() -> dict[str, Any]:
    """What the numbers were measured on."""
    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
    }


class IndependentFK:
    """Tool pose in the base frame from a Pinocchio model of its own, built from the URDF
    text: the full robot (Baxter's other arm and head held at the locked values), joints
    placed by name. It shares no code path with RobotModel past the URDF parser."""

    def __init__(self, model: RobotModel) -> None:
        self._model = pin.buildModelFromXML(model.urdf_xml)
        self._data = self._model.createData()
        self._q = pin.neutral(self._model)
        for name, value in model.locked_joints.items():
            self._q[self._model.joints[self._model.getJointId(name)].idx_q] = value
        self._slots = [
            self._model.joints[self._model.getJointId(name)].idx_q for name in model.joint_names
        ]
        self._base = self._model.getFrameId(model.base_frame)
        self._tool = self._model.getFrameId(model.tool_frame)
        self._lower, self._upper = model.limits.lower, model.limits.upper

    def pose(self, joints: FloatArray) -> pin.SE3:
        """The tool's pose in the base frame at these chain joints."""
        q = self._q.copy()
        q[self._slots] = joints
        pin.framesForwardKinematics(self._model, self._data, q)
        return self._data.oMf[self._base].actInv(self._data.oMf[self._tool])

    def solved(self, joints: FloatArray | None, target: pin.SE3) -> tuple[bool, float]:
        """(meets the benchmark's criterion, position error in m)."""
        if joints is None:
            return False, float("inf")
        q = np.asarray(joints, dtype=float)
        if q.shape != self._lower.shape or not np.isfinite(q).all():
            return False, float("inf")
        position_error, rotation_error = pose_errors(self.pose(q), target)
        inside = bool(((q >= self._lower) & (q <= self._upper)).all())
        return inside and position_error < POSITION_OK and rotation_error < ROTATION_OK, float(
            position_error
        )


def measure(
    solvers: dict[str, Solve],
    targets: list[pin.SE3],
    seeds: list[FloatArray],
    check: IndependentFK,
    rounds: int,
) -> dict[str, dict[str, Any]]:
    """Success (first round) and time per solve (all rounds) of each solver, by name.

    The solvers take turns round by round, so that a drift of the machine's speed (this
    project's VM changes by up to 1.6x within a minute) weighs on each alike: measured one
    solver after the other, the same code's ratio to a peer ranged over 1.4-1.8x."""
    problems = list(zip(targets, seeds, strict=True))
    for solve in solvers.values():
        for target, start in problems[:WARM_UP]:
            solve(target, start)
    times: dict[str, list[float]] = {name: [] for name in solvers}
    ok = dict.fromkeys(solvers, 0)
    position_errors: dict[str, list[float]] = {name: [] for name in solvers}
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for r in range(rounds):
            for name, solve in solvers.items():
                for target, start in problems:
                    t0 = time.perf_counter()
                    joints = solve(target, start)
                    times[name].append(time.perf_counter() - t0)
                    if r == 0:
                        good, error = check.solved(joints, target)
                        ok[name] += good
                        position_errors[name].append(error if good else np.nan)
    finally:
        if gc_was_enabled:
            gc.enable()
    return {name: _summary(times[name], ok[name], position_errors[name]) for name in solvers}


def _summary(times: list[float], ok: int, position_errors: list[float]) -> dict[str, Any]:
    us = np.array(times) * 1e6
    solved = np.array(position_errors)
    return {
        "success_percent": 100.0 * ok / len(position_errors),
        "median_us": float(np.median(us)),
        "p95_us": float(np.percentile(us, 95)),
        "max_us": float(us.max()),
        "max_position_error_m": float(np.nanmax(solved)) if ok else None,
    }


def run(
    registry: RobotRegistry,
    names: list[str],
    *,
    samples: int = 300,
    rounds: int = 3,
    seed: int = 0,
    peers: bool = False,
) -> dict[str, Any]:
    """The benchmark report as a JSON-ready dict."""
    if peers:
        from .peers import ik_peers  # the bench extra; PeerMissing says how to install it
    results = []
    for name in names:
        robot = registry.robot(name)
        model, ik = robot.model, robot.ik
        rng = np.random.default_rng(seed)
        configs = [model.random_configuration(rng) for _ in range(samples)]
        seeds = [model.random_configuration(rng) for _ in range(samples)]
        targets = [model.fk(q) for q in configs]
        check = IndependentFK(model)

        def ours(target: pin.SE3, start: FloatArray, solver: Any = ik) -> FloatArray | None:
            result = solver.solve_pose(target, start)
            return result.joints if result.success else None

        solvers: dict[str, Solve] = {type(ik).__name__: ours}
        if peers:
            solvers |= {peer.name: peer.solve for peer in ik_peers(model)}
        measured = measure(solvers, targets, seeds, check, rounds)
        row, *peer_rows = (
            {"robot": name, "dof": model.dof, "solver": solver, "samples": samples}
            | {"rounds": rounds}
            | figures
            for solver, figures in measured.items()
        )
        if peers:
            row |= _against(row, peer_rows)
        results += [row, *peer_rows]
    return {"benchmark": "ik", "machine": machine(), "peers": peers, "results": results}


def _against(ours: dict[str, Any], peer_rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The fastest peer at full success (else the fastest at all) and our ratio to it."""
    full = [r for r in peer_rows if r["success_percent"] == 100.0]
    best = min(full or peer_rows, key=lambda r: r["median_us"])
    return {
        "best_peer": best["solver"],
        "best_peer_success_percent": best["success_percent"],
        "ratio_to_best_peer": ours["median_us"] / best["median_us"],
    }


def format_table(report: dict[str, Any]) -> str:
    """The report as a fixed-width table."""
    lines = [
        f"{'robot':<8} {'solver':<26} {'success':>8} {'median':>10} {'p95':>10} {'vs peer':>8}"
    ]
    for r in report["results"]:
        ratio = f"{r['ratio_to_best_peer']:7.2f}x" if "ratio_to_best_peer" in r else ""
        lines.append(
            f"{r['robot']:<8} {r['solver']:<26} {r['success_percent']:7.1f}% "
            f"{r['median_us']:8.0f}us {r['p95_us']:8.0f}us {ratio:>8}"
        )
    return "\n".join(lines)
