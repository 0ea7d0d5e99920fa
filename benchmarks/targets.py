"""`robobasis bench targets`: every speed and memory target of the performance work, measured
in one run, each beside what it is measured against, with its limit and whether it is met.

The figures come from the other suites, run here one after another with the peers: startup,
ik (all robots, with the peer libraries), kinematics, reach with a skill (transfer), sweep
(kinematic), executor and vision (frames with the OpenCV peer, then the clouds). Each row is
one target: what was measured, the reference (a peer library, the raw Pinocchio call, the
plain stepping loop, the import floor) where the target is a ratio, the limit on the ratio or
on the figure itself, and `met`. An IK row meets its target only at 100 % success (a faster
solver that misses targets is not faster), and its p95 row bounds the tail (<= 3x the
median). Where the machine or the dependencies alone stop short of a ratio target, its
row's name says how far they go. The whole run took 3 min 28 s on our 2-core VM, two thirds
of it the sweep's four runs.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, NamedTuple

from robobasis.core.framework.registry import RobotRegistry

from .ik import machine

Bound = Literal["<=", ">="]
IK_PEERS = {
    "hp3jc": "robotics-toolbox ik_LM",
    "baxter": "robotics-toolbox ik_LM",
    "ur5": "ur-analytic-ik in limits",
}
"""The peer each robot's IK median is held to (a numeric solver, or the closed form)."""
REACH_ROBOTS = ("ur5", "baxter")


class TargetRow(NamedTuple):
    """One target and its figure from this run."""

    target: str
    """What is measured and under which condition, as the issue states it."""
    measured: float
    """The figure (in `unit`)."""
    unit: str
    against: str | None
    """What the figure is divided by for a ratio target (None: the limit bounds the figure)."""
    against_value: float | None
    """The reference's figure, in the same unit (None without a reference)."""
    ratio: float | None
    """measured / against_value (None without a reference)."""
    bounds: Literal["ratio", "figure"]
    """What the limit bounds (a detection's peer is beside it for scale: its limit is on the
    figure)."""
    bound: Bound
    """How the bounded value must compare with the limit."""
    limit: float
    met: bool
    """The bound holds (and every IK target was solved, and the timed reach succeeded)."""


class TargetSizes(NamedTuple):
    """The problem sizes of one run: the defaults are the targets' own; smaller ones make a
    quick check of the report (whose figures then mean nothing)."""

    ik_samples: int = 300
    ik_rounds: int = 3
    kinematics_samples: int = 2000
    reach_repeats: int = 7
    sweep_points: int = 10_000
    executor_rounds: int = 5
    frames: int = 50
    cloud_points: int = 1_000_000
    startup_rounds: int = 5


def run(registry: RobotRegistry, sizes: TargetSizes | None = None) -> dict[str, Any]:
    """Every suite the targets need, then the targets' rows (JSON-ready); the suites' own
    reports follow under `reports`, by suite."""
    from . import dmp, executor, ik, kinematics, startup, sweep, vision

    s = sizes or TargetSizes()
    reports = {
        "startup": startup.run(rounds=s.startup_rounds),
        "ik": ik.run(
            registry, list(IK_PEERS), samples=s.ik_samples, rounds=s.ik_rounds, peers=True
        ),
        "kinematics": kinematics.run(registry, registry.names, samples=s.kinematics_samples),
        "transfer": {
            "results": [
                dmp.reach_with_skill(registry, name, repeats=s.reach_repeats)
                for name in REACH_ROBOTS
            ]
        },
        "sweep": sweep.run(kinematic_points=s.sweep_points, pybullet_points=0),
        "executor": executor.run(registry, rounds=s.executor_rounds),
        "vision": vision.run(frames=s.frames, peers=True, cloud_points=s.cloud_points),
    }
    table = rows(reports)
    return {
        "benchmark": "targets",
        "machine": machine(),
        "sizes": s._asdict(),
        "results": [row._asdict() for row in table],
        "met": sum(row.met for row in table),
        "of": len(table),
        "reports": reports,
    }


def rows(reports: Mapping[str, Mapping[str, Any]]) -> list[TargetRow]:
    """The targets' rows from the suites' reports, by suite name (see run)."""
    return [
        *_startup(reports["startup"]),
        *_ik(reports["ik"]),
        *_kinematics(reports["kinematics"]),
        *_reach(reports["transfer"]),
        *_sweep(reports["sweep"]),
        *_executor(reports["executor"]),
        *_vision(reports["vision"]),
    ]


def _ratio_row(
    target: str,
    measured: float,
    unit: str,
    against: str,
    against_value: float,
    limit: float,
    bound: Bound = "<=",
    *,
    also: bool = True,
) -> TargetRow:
    ratio = measured / against_value
    within = ratio <= limit if bound == "<=" else ratio >= limit
    return TargetRow(
        target,
        measured,
        unit,
        against,
        against_value,
        ratio,
        "ratio",
        bound,
        limit,
        within and also,
    )


def _limit_row(
    target: str, measured: float, unit: str, limit: float, *, also: bool = True
) -> TargetRow:
    met = measured <= limit and also
    return TargetRow(target, measured, unit, None, None, None, "figure", "<=", limit, met)


def _startup(report: Mapping[str, Any]) -> list[TargetRow]:
    (row,) = report["results"]
    return [
        _ratio_row(
            "robobasis fk ur5 0 0 0 0 0 0, whole process (numpy, pinocchio and plugins.toml's "
            f"pydantic models, imported alone: {row['config_models_ratio']:.2f}x)",
            row["fk_process_s"],
            "s",
            'python -c "import numpy, pinocchio"',
            row["numpy_pinocchio_import_s"],
            row["target_ratio"],
        )
    ]


def _ik(report: Mapping[str, Any]) -> list[TargetRow]:
    by_solver = {(r["robot"], r["solver"]): r for r in report["results"]}
    out = []
    for robot, peer_name in IK_PEERS.items():
        ours = next(
            r for r in report["results"] if r["robot"] == robot and "ratio_to_best_peer" in r
        )
        peer = by_solver[(robot, peer_name)]
        full = ours["success_percent"] == 100.0
        out.append(
            _ratio_row(
                f"IK {robot} median at {ours['success_percent']:g} % success "
                f"(peer {peer['success_percent']:g} %)",
                ours["median_us"],
                "us",
                peer_name,
                peer["median_us"],
                1.0,
                also=full,
            )
        )
        out.append(
            _ratio_row(
                f"IK {robot} p95 against its median",
                ours["p95_us"],
                "us",
                "its own median",
                ours["median_us"],
                3.0,
            )
        )
    return out


def _kinematics(report: Mapping[str, Any]) -> list[TargetRow]:
    limit = report["protocol"]["target_ratio"]
    return [
        _ratio_row(
            f"model.{call}(q) {row['robot']}",
            row[f"{call}_us"],
            "us",
            f"raw Pinocchio {call}",
            row[f"raw_{call}_us"],
            limit,
        )
        for row in report["results"]
        for call in ("fk", "jacobian")
    ]


def _reach(report: Mapping[str, Any]) -> list[TargetRow]:
    return [
        _limit_row(
            f"reach with a skill, {row['robot']} (kinematic executor, {row['status']})",
            row["reach_with_skill_median_ms"],
            "ms",
            row["target_ms"],
            also=row["status"] == "succeeded",
        )
        for row in report["results"]
    ]


def _sweep(report: Mapping[str, Any]) -> list[TargetRow]:
    kinematic = [r for r in report["results"] if r.get("executor") == "kinematic"]
    one, two = (next(r for r in kinematic if r.get("workers") == n) for n in (1, 2))
    target = next(r["target"] for r in kinematic if "speedup_2_workers" in r)
    ceiling = next(
        r["machine_ceiling_2_processes"]
        for r in report["results"]
        if "machine_ceiling_2_processes" in r
    )
    return [
        _ratio_row(
            f"sweep, {two['points']} kinematic points: rate with 2 workers (the machine's "
            f"own two-process ceiling {ceiling:.2f}x)",
            two["points_per_second"],
            "points/s",
            "rate with 1 worker",
            one["points_per_second"],
            target,
            ">=",
        )
    ]


def _executor(report: Mapping[str, Any]) -> list[TargetRow]:
    (row,) = (r for r in report["results"] if "target_ratio" in r)
    plain = row["plain_loop_us_per_step"]
    reading = row["plain_loop_with_readings_us_per_step"] / plain
    checking = row["plain_loop_with_checks_us_per_step"] / plain
    return [
        _ratio_row(
            f"pybullet executor on {row['robot']}, per simulated step (the plain loop reading "
            f"the joints every step: {reading:.2f}x; reading and checking them, as the "
            f"executor must: {checking:.2f}x)",
            row["executor_us_per_step"],
            "us",
            "plain pybullet stepping loop",
            row["plain_loop_us_per_step"],
            row["target_ratio"],
        )
    ]


DETECTION_MS = 2.0
"""The frame target: detection with the cube fit per 640 x 480 frame (ms)."""


def _vision(report: Mapping[str, Any]) -> list[TargetRow]:
    results = report["results"]
    frames = next(r for r in results if "frames" in r and "peer" not in r)
    peer = next((r for r in results if "peer" in r), None)
    detection = _limit_row(
        f"colour detection with the cube fit, {frames['image']} frame (centre error mean "
        f"{frames['centre_error_mean_mm']:.3f} mm, max {frames['centre_error_max_mm']:.3f} mm)",
        frames["detect_median_ms"],
        "ms",
        DETECTION_MS,
    )
    if peer is not None:
        detection = detection._replace(
            against=f"{peer['peer']} (centre error mean {peer['centre_error_mean_mm']:.3f} mm)",
            against_value=peer["detect_median_ms"],
            ratio=frames["detect_median_ms"] / peer["detect_median_ms"],
        )
    out = [detection]
    for cloud in (r for r in results if "cloud" in r):
        name = f"find_colored_object, {cloud['points']:.0e} points, {cloud['cloud']}"
        out.append(_limit_row(f"{name}: time", cloud["seconds"], "s", cloud["target_seconds"]))
        out.append(_limit_row(f"{name}: peak memory", cloud["peak_gb"], "GB", cloud["target_gb"]))
    return out


def format_table(report: Mapping[str, Any]) -> str:
    """The machine, then each target on a line and its figures on the next, then how many
    targets are met."""
    m = report["machine"]
    lines = [f"{m['platform']}, {m['processor']}, {m['cpus']} CPUs, Python {m['python']}"]
    for r in report["results"]:
        unit = r["unit"]
        figures = f"{r['measured']:.4g} {unit}"
        if r["against"] is not None:
            figures += f"; {r['against']}: {r['against_value']:.4g} {unit}, {r['ratio']:.2f}x"
        limit = f"{r['limit']:g}x" if r["bounds"] == "ratio" else f"{r['limit']:g} {unit}"
        lines.append(r["target"])
        verdict = "met" if r["met"] else "NOT met"
        lines.append(f"    {figures}; target {r['bound']} {limit}: {verdict}")
    lines.append(f"{report['met']} of {report['of']} targets met")
    return "\n".join(lines)
