"""`robobasis bench targets`: every target's row from one run of the suites it needs."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from robobasis.benchmarks import targets
from robobasis.core.fileio import strict_json
from robobasis.core.framework.registry import RobotRegistry

SMALL = targets.TargetSizes(
    ik_samples=10,
    ik_rounds=1,
    kinematics_samples=50,
    reach_repeats=1,
    sweep_points=24,
    executor_rounds=1,
    frames=3,
    cloud_points=20_000,
    startup_rounds=1,
)


@pytest.fixture(scope="module")
def report(registry: RobotRegistry) -> dict[str, Any]:
    return targets.run(registry, SMALL)


def _row(report: dict[str, Any], starts: str) -> dict[str, Any]:
    (row,) = (r for r in report["results"] if r["target"].startswith(starts))
    return dict(row)


def test_every_target_has_a_row(report: dict[str, Any]) -> None:
    """One run gives a row per target: startup, IK median and p95 per robot against its
    named peer, fk and jacobian per robot, reach with a skill on ur5 and baxter, the sweep,
    the executor, frame detection and time and memory per cloud layout."""
    names = [r["target"] for r in report["results"]]
    assert names[0].startswith("robobasis fk ur5 0 0 0 0 0 0, whole process")
    for robot, peer in targets.IK_PEERS.items():
        assert _row(report, f"IK {robot} median")["against"] == peer
        assert _row(report, f"IK {robot} p95")["limit"] == 3.0
    for robot in report["reports"]["kinematics"]["results"]:
        for call in ("fk", "jacobian"):
            assert _row(report, f"model.{call}(q) {robot['robot']}")["limit"] == 1.5
    for robot in targets.REACH_ROBOTS:
        assert _row(report, f"reach with a skill, {robot}")["unit"] == "ms"
    assert _row(report, "sweep")["bound"] == ">=" and _row(report, "sweep")["limit"] == 1.8
    assert _row(report, "pybullet executor")["limit"] == 1.3
    detection = _row(report, "colour detection")
    assert detection["bounds"] == "figure" and detection["limit"] == targets.DETECTION_MS
    assert detection["against"].startswith("OpenCV mask")
    assert sum(" points, " in n for n in names) == 2 * 4  # time and memory, four layouts
    assert report["of"] == len(names) == 1 + 2 * 3 + 2 * 3 + 2 + 1 + 1 + 1 + 8
    assert report["met"] == sum(r["met"] for r in report["results"])
    strict_json.dumps(report)  # the --json output, with no NaN in it


def test_the_ratio_rows_name_their_floors(report: dict[str, Any]) -> None:
    """The startup, sweep and executor rows say in their names how far the machine or the
    dependencies alone go: the imports of plugins.toml's models, two processes side by side,
    a plain loop that reads the joints every step, and one that checks them too."""
    (startup,) = report["reports"]["startup"]["results"]
    assert _row(report, "robobasis fk")["target"].endswith(
        f"imported alone: {startup['config_models_ratio']:.2f}x)"
    )
    ceiling = report["reports"]["sweep"]["results"][-1]["machine_ceiling_2_processes"]
    assert f"two-process ceiling {ceiling:.2f}x" in _row(report, "sweep")["target"]
    (loop,) = (r for r in report["reports"]["executor"]["results"] if r["robot"] == "ur5")
    plain = loop["plain_loop_us_per_step"]
    reading = loop["plain_loop_with_readings_us_per_step"] / plain
    checking = loop["plain_loop_with_checks_us_per_step"] / plain
    assert _row(report, "pybullet executor")["target"].endswith(
        f"every step: {reading:.2f}x; reading and checking them, as the executor must: "
        f"{checking:.2f}x)"
    )


def test_met_follows_each_rows_bound(report: dict[str, Any]) -> None:
    """A ratio row is met when its ratio is within the limit (at least it for the sweep),
    a figure row when the figure is; the ratio is the figure over its reference."""
    for r in report["results"]:
        value = r["ratio"] if r["bounds"] == "ratio" else r["measured"]
        within = value <= r["limit"] if r["bound"] == "<=" else value >= r["limit"]
        if r["target"].startswith("IK ") and " median at " in r["target"]:
            within = within and "at 100 % success" in r["target"]
        assert r["met"] == within, r["target"]
        if r["against_value"] is not None:
            assert r["ratio"] == pytest.approx(r["measured"] / r["against_value"])


def test_a_faster_ik_below_full_success_misses_its_target(report: dict[str, Any]) -> None:
    """An IK median row is met only at 100 % success: the same report with one target
    missed and the median far below the peer's is not met."""
    reports = copy.deepcopy(report["reports"])
    ours = next(
        r for r in reports["ik"]["results"] if r["robot"] == "ur5" and "ratio_to_best_peer" in r
    )
    ours["success_percent"], ours["median_us"] = 90.0, 1e-3
    row = next(r for r in targets.rows(reports) if r.target.startswith("IK ur5 median"))
    assert row.ratio is not None and row.ratio < 1.0
    assert not row.met and "at 90 % success" in row.target


def test_the_table_says_what_is_met(report: dict[str, Any]) -> None:
    """The text form gives the machine, every target with its figures and met or NOT met,
    then the count."""
    text = targets.format_table(report)
    machine = report["machine"]
    assert text.splitlines()[0].startswith(f"{machine['platform']}, ")
    assert f"{machine['cpus']} CPUs, Python {machine['python']}" in text.splitlines()[0]
    assert text.splitlines()[-1] == f"{report['met']} of {report['of']} targets met"
    assert text.count(": met") + text.count(": NOT met") == report["of"]
