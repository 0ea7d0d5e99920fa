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
from robobasis.core.tasks.sweep_results import ResultsBusy, ResultsExist, exclusive, json_line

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


def test_a_torn_last_line_is_cut_off_and_its_point_runs_again(tmp_path: Path) -> None:
    """A crash mid-write leaves half a line: --resume cuts it off (and says so), runs exactly
    that point again, and the file ends with all 16 points once, every line valid JSON."""
    spec, out = _spec(tmp_path), tmp_path / "results.jsonl"
    run_sweep(spec, out, workers=1, progress=lambda: None)
    whole = out.read_bytes()
    out.write_bytes(whole[:-40])
    notes: list[str] = []
    rerun = run_sweep(spec, out, workers=1, resume=True, progress=lambda: None, notes=notes.append)
    assert len(rerun) == 1 and "cut off a torn last line" in notes[0]
    lines = out.read_text().splitlines()
    assert len(lines) == 16 and len({json.loads(line)["key"] for line in lines}) == 16


def test_existing_results_need_resume_or_overwrite(tmp_path: Path) -> None:
    """A second run on the same file without a flag is refused and changes nothing; with
    --overwrite it starts again."""
    spec, out = _spec(tmp_path), tmp_path / "results.jsonl"
    run_sweep(spec, out, workers=1, progress=lambda: None)
    before = out.read_bytes()
    with pytest.raises(ResultsExist) as info:
        run_sweep(spec, out, workers=1, progress=lambda: None)
    assert str(info.value) == (
        f"{out} already holds 16 result lines; pass --resume to run only the missing points, "
        "or --overwrite to replace them"
    )
    assert out.read_bytes() == before
    again = run_sweep(spec, out, workers=1, overwrite=True, progress=lambda: None)
    assert len(again) == 16 and len(out.read_text().splitlines()) == 16


def test_a_second_sweep_on_a_locked_file_fails_at_once(tmp_path: Path) -> None:
    """While one sweep holds the file's lock, another (even with --resume) fails at once with
    the reason and writes nothing."""
    spec, out = _spec(tmp_path), tmp_path / "results.jsonl"
    busy = r"another sweep is writing it .* another --out"
    with exclusive(out), pytest.raises(ResultsBusy, match=busy):
        run_sweep(spec, out, workers=1, resume=True, progress=lambda: None)
    assert not out.exists()


def test_foreign_duplicate_and_broken_records_are_reported_never_counted(
    tmp_path: Path,
) -> None:
    """A line '42', a record without status, a record of another sweep and a duplicate are
    each reported with their line and left out; --resume runs the points they do not cover."""
    spec, out = _spec(tmp_path), tmp_path / "results.jsonl"
    run_sweep(spec, out, workers=1, progress=lambda: None)
    lines = out.read_text().splitlines()
    foreign = {**json.loads(lines[0]), "key": '["kr6", {"x": 9}]', "robot": "kr6"}
    no_status = {k: v for k, v in json.loads(lines[1]).items() if k != "status"}
    kept = [lines[0], "42", json.dumps(no_status), json.dumps(foreign), lines[0], *lines[2:]]
    out.write_text("\n".join(kept) + "\n")
    notes: list[str] = []
    rerun = run_sweep(spec, out, workers=1, resume=True, progress=lambda: None, notes=notes.append)
    assert [r["key"] for r in rerun] == [json.loads(lines[1])["key"]]
    assert notes[0].startswith(f"{out}:2: not a sweep record")
    assert f"{out}:3: not a sweep record (status: required field is missing); left out" in notes[1]
    assert f"{out}:4: not a point of this sweep" in notes[2]
    assert f"{out}:5: point " in notes[3] and "again (first on line 1); counted once" in notes[3]
    records = read_results(out, {p.key for p in points(load_spec(spec))})
    assert len(records) == 16 and summarise(records)["ur5"]["points"] == 8


def test_non_finite_numbers_are_written_as_null_with_where(tmp_path: Path) -> None:
    """A NaN in a record becomes null (strict JSON) and the record lists where it was."""
    line = json_line({"key": "k", "outcome": {"errors": [1.0, float("nan")]}, "e": float("inf")})
    assert json.loads(line) == {
        "key": "k",
        "outcome": {"errors": [1.0, None]},
        "e": None,
        "non_finite": ["outcome.errors[1]", "e"],
    }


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


def test_progress_writes_to_the_stderr_of_the_moment(monkeypatch: pytest.MonkeyPatch) -> None:
    """The bar draws on sys.stderr as it is when the sweep starts, not the stream of import
    time (which a closed capture left behind: 'I/O operation on closed file')."""
    import io

    from robobasis.core.tasks.sweep import Progress

    now = io.StringIO()
    monkeypatch.setattr("sys.stderr", now)
    bar = Progress(1)
    bar.advance()
    assert "] 1/1 " in now.getvalue() and now.getvalue().endswith("\n")
