"""The IK benchmark's report (its speed targets are read from the report, not asserted)."""

from __future__ import annotations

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


def test_executor_benchmark_times_the_executor_beside_the_plain_loops(
    registry: RobotRegistry,
) -> None:
    """One round gives, on the UR5 and on Baxter, the executor's and both plain loops' time
    per step on the same motion, and the ratios between them; the target is the UR5's."""
    from robobasis.benchmarks import executor

    rows = executor.run(registry, rounds=1)["results"]
    assert [row["robot"] for row in rows] == ["ur5", "baxter"]
    assert [row.get("target_ratio") for row in rows] == [1.3, None]
    for row in rows:
        assert row["motion_steps"] > 100
        for key in ("executor", "plain_loop", "plain_loop_with_readings"):
            assert row[f"{key}_us_per_step"] > 0
        assert row["ratio_to_plain_loop"] == (
            row["executor_us_per_step"] / row["plain_loop_us_per_step"]
        )
        assert row["ratio_to_loop_with_readings"] == (
            row["executor_us_per_step"] / row["plain_loop_with_readings_us_per_step"]
        )
