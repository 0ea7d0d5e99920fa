"""Sweeps: points, streaming and resume, worker reuse, local and Ray giving the same results."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from robobasis.core.errors import ConfigError
from robobasis.core.tasks.sweep import (
    done_keys,
    read_results,
    run_sweep,
    summarise,
)
from robobasis.core.tasks.sweep_points import load_spec, points

SPEC = """
behavior: reach
robots: [ur5, baxter]
before_each: {behavior: home}
input: {target_position: "${point}", orientation: [1.0, 0.0, 0.0, 0.0], path: joint}
grid: {x: [0.3, 0.4], y: [-0.05, 0.05], z: [0.1, 0.2]}
"""


def _spec(tmp_path: Path, text: str = SPEC) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(text)
    return path


def test_points_are_every_robot_and_grid_combination(tmp_path: Path) -> None:
    """2 robots x 2 x 2 x 2 grid = 16 points with stable, distinct keys."""
    spec = load_spec(_spec(tmp_path))
    pts = points(spec)
    assert len(pts) == 16 and len({p.key for p in pts}) == 16
    assert points(spec) == pts and pts[0].values == {"x": 0.3, "y": -0.05, "z": 0.1}


def test_a_bad_spec_names_the_field(tmp_path: Path) -> None:
    """A spec with neither behavior nor sequence is refused with the reason."""
    with pytest.raises(ConfigError, match="give exactly one of behavior or sequence"):
        load_spec(_spec(tmp_path, "robots: [ur5]\ngrid: {x: [1]}\n"))


def test_results_stream_and_resume_loses_nothing(tmp_path: Path) -> None:
    """Interrupted after 5 points, the file holds those 5; --resume runs only the other 11 and
    the file then holds all 16 exactly once."""
    spec, out = _spec(tmp_path), tmp_path / "results.jsonl"
    seen = {"n": 0}

    def interrupt_after_five() -> None:
        seen["n"] += 1
        if seen["n"] == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, workers=1, progress=interrupt_after_five)
    assert len(done_keys(out)) == 5
    rest = run_sweep(spec, out, workers=1, resume=True, progress=lambda: None)
    assert len(rest) == 11
    records = read_results(out)
    assert len(records) == 16 and len({r["key"] for r in records}) == 16
    assert all(r["status"] == "succeeded" for r in records)


def test_a_torn_last_line_is_ignored_on_resume(tmp_path: Path) -> None:
    """A half-written last line (a crash mid-write) does not count as done."""
    out = tmp_path / "results.jsonl"
    out.write_text(json.dumps({"key": "a"}) + "\n" + '{"key": "b", "sta')
    assert done_keys(out) == {"a"}


def test_workers_build_each_robot_once(tmp_path: Path) -> None:
    """With 2 worker processes, no worker builds a robot more than once across its points."""
    records = run_sweep(_spec(tmp_path), tmp_path / "r.jsonl", workers=2, progress=lambda: None)
    assert len(records) == 16
    by_worker: dict[int, int] = {}
    for r in records:
        by_worker[r["worker"]] = max(by_worker.get(r["worker"], 0), r["worker_builds"])
    assert all(builds <= 2 for builds in by_worker.values())  # two robots in the spec
    assert sum(r["worker_builds"] for r in records) > len(by_worker)  # counts held across points


def test_ray_gives_the_local_results(tmp_path: Path) -> None:
    """The same spec on a local Ray instance (loopback) gives the local run's outcomes."""
    pytest.importorskip("ray")
    spec = _spec(tmp_path)
    local = {
        r["key"]: r
        for r in run_sweep(spec, tmp_path / "local.jsonl", workers=2, progress=lambda: None)
    }
    remote = {
        r["key"]: r
        for r in run_sweep(
            spec, tmp_path / "ray.jsonl", workers=2, ray_address="local", progress=lambda: None
        )
    }
    assert set(local) == set(remote)
    for key, record in local.items():
        other = remote[key]
        assert (record["status"], record["reason"]) == (other["status"], other["reason"])
        assert record["outcome"]["final_joints"] == other["outcome"]["final_joints"]


def test_a_sequence_sweep_uses_the_point(tmp_path: Path) -> None:
    """A sweep over a sequence whose reach uses ${point.z}."""
    (tmp_path / "task.yaml").write_text(
        "robot: ur5\nsteps:\n  - behavior: reach\n    input: "
        '{target_position: [0.35, 0.0, "${point.z}"], '
        "orientation: [1, 0, 0, 0]}\n"
    )
    spec = _spec(tmp_path, "sequence: task.yaml\nrobots: [ur5, hp3jc]\ngrid: {z: [0.1, 0.2]}\n")
    records = run_sweep(spec, tmp_path / "r.jsonl", workers=1, progress=lambda: None)
    assert [r["status"] for r in records] == ["succeeded"] * 4
    summary = summarise(records)
    assert summary["ur5"]["success_rate"] == 1.0 and summary["hp3jc"]["points"] == 2
