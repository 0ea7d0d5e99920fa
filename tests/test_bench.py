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
