"""The IK benchmark's report (its speed targets are read from the report, not asserted)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.benchmarks import ik as ik_bench
from robobasis.core.framework.registry import RobotRegistry


def test_ik_benchmark_report_has_the_protocol_fields(registry: RobotRegistry) -> None:
    """A small run reports success %, median and p95 per robot, and the machine."""
    report = ik_bench.run(registry, ["ur5", "hp3jc"], samples=10, rounds=1)
    assert report["benchmark"] == "ik" and report["machine"]["cpus"] >= 1
    for row in report["results"]:
        assert row["success_percent"] == 100.0
        assert row["median_us"] > 0 and row["p95_us"] >= row["median_us"]
    assert "URAnalyticIK" in ik_bench.format_table(report)


def test_kinematics_benchmark_times_the_wrappers_beside_pinocchio(registry: RobotRegistry) -> None:
    """A small run gives fk and jacobian beside the raw Pinocchio calls, with their ratio."""
    from robobasis.benchmarks import kinematics

    report = kinematics.run(registry, ["ur5", "baxter"], samples=50, rounds=2)
    assert report["benchmark"] == "kinematics" and report["protocol"]["target_ratio"] == 1.5
    for row in report["results"]:
        for label in ("fk", "jacobian"):
            assert row[f"{label}_us"] > 0 and row[f"raw_{label}_us"] > 0
            assert row[f"{label}_ratio"] == row[f"{label}_us"] / row[f"raw_{label}_us"]


def test_vision_clouds_report_time_memory_and_blobs() -> None:
    """The cloud rows give seconds, the peak memory of the call (never below the resident
    set it started from) and the blobs found: one blob in the dense layouts, none of 30
    points in the sparse one."""
    from robobasis.benchmarks import vision

    rows = {r["cloud"]: r for r in vision.clouds(points=20_000)}
    assert rows["dense volume 0.3 m cube"]["blobs"] == 1
    assert rows["dense surface 1 m^2"]["blobs"] >= 1
    assert rows["sparse 5 m cube"]["blobs"] == 0
    for row in rows.values():
        assert row["seconds"] > 0 and row["peak_gb"] > 0
        assert row["peak_gb"] >= row.get("resident_before_gb", 0.0)


def test_reach_with_a_skill_is_timed_on_a_successful_reach(registry: RobotRegistry) -> None:
    """The transfer report's reach-with-skill row comes from a reach that succeeded, with
    the target's position error, on the kinematic executor."""
    from robobasis.benchmarks.dmp import reach_with_skill

    row = reach_with_skill(registry, "ur5", repeats=1)
    assert row["status"] == "succeeded" and row["position_error_m"] < 1e-6
    assert row["reach_with_skill_median_ms"] > 0 and row["target_ms"] == 10.0
    assert row["first_reach_ms"] > 0


def test_the_checked_plain_loop_holds_every_reading_against_the_bounds(
    registry: RobotRegistry,
) -> None:
    """The floor loop with checks compares each step's reading with the executor's own
    bounds: it runs through the benchmark's motion within them, and stops at the first
    reading past a bound drawn inside the motion."""
    from robobasis.benchmarks.executor import MOVE, _loop
    from robobasis.core.execution._simulation_server import joint_bounds
    from robobasis.core.execution.pybullet_world import PybulletWorld

    model = registry.robot("ur5").model
    home = registry.robot("ur5").adapter.home_configuration(model)
    desired = home + np.linspace(0.0, 1.0, 1000)[:, None] * MOVE[: model.dof]
    velocity = np.zeros_like(desired)
    bounds = joint_bounds(model)
    world = PybulletWorld(model, pin.SE3.Identity(), time_step=0.001)
    try:
        assert _loop(world, home, desired, velocity, readings=True, checks=bounds) > 0
        lowest, _, fastest = bounds[0]
        tight = [(lowest, float(home[0]) + 0.05, fastest), *bounds[1:]]
        with pytest.raises(RuntimeError, match="left the joint bounds"):
            _loop(world, home, desired, velocity, readings=True, checks=tight)
    finally:
        world.close()


def test_executor_benchmark_times_the_executor_beside_the_plain_loops(
    registry: RobotRegistry,
) -> None:
    """One round gives, on the UR5 and on Baxter, the executor's and the three plain loops' time
    per step on the same motion, and the ratios between them; the target is the UR5's."""
    from robobasis.benchmarks import executor

    rows = executor.run(registry, rounds=1)["results"]
    assert [row["robot"] for row in rows] == ["ur5", "baxter"]
    assert [row.get("target_ratio") for row in rows] == [1.3, None]
    for row in rows:
        assert row["motion_steps"] > 100
        loops = ("plain_loop", "plain_loop_with_readings", "plain_loop_with_checks")
        for key in ("executor", *loops):
            assert row[f"{key}_us_per_step"] > 0
        ratios = ("plain_loop", "loop_with_readings", "loop_with_checks")
        for loop, ratio in zip(loops, ratios, strict=True):
            assert row[f"ratio_to_{ratio}"] == (
                row["executor_us_per_step"] / row[f"{loop}_us_per_step"]
            )
