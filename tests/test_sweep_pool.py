"""The sweep's worker pool: a dying worker costs only its point, errors in workers read as
with one worker, and workers die with the sweep."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from robobasis.core.errors import UnknownNameError
from robobasis.core.tasks.sweep import run_sweep
from robobasis.core.tasks.sweep_pool import CHUNK_SECONDS, MAX_CHUNK, ChunkSize, SweepCrashed

from ._signals import default_sigint

CRASHING = """
import os
import signal

from robobasis.behaviors.reach import Reach
from robobasis.core.framework.hookspecs import hookimpl


class ReachOrDie(Reach):
    \"\"\"Reach, except that at x = 0.4, z = 0.2 its process is killed (as by the OOM killer).\"\"\"

    name = "reach_or_die"

    def _run(self, robot, world, inputs):
        x, _, z = inputs.target_position
        if x > 0.39 and z > 0.15:
            os.kill(os.getpid(), signal.SIGKILL)
        return super()._run(robot, world, inputs)


@hookimpl
def robobasis_behaviors():
    return [ReachOrDie()]
"""

SPEC = """
behavior: BEHAVIOR
robots: [ur5, hp3jc]
input: {target_position: "${point}", orientation: [1.0, 0.0, 0.0, 0.0], path: joint}
grid: {x: [0.3, 0.4], y: [-0.05, 0.05], z: [0.1, 0.2]}
"""


def _setup(tmp_path: Path, behavior: str) -> tuple[Path, Path]:
    (tmp_path / "die.py").write_text(CRASHING)
    config = tmp_path / "plugins.toml"
    config.write_text(
        '[plugins]\nfiles = ["die.py"]\n\n[robots.ur5]\nadapter = "ur5"\n\n'
        '[robots.hp3jc]\nadapter = "hp3jc"\n'
    )
    spec = tmp_path / "sweep.yaml"
    spec.write_text(SPEC.replace("BEHAVIOR", behavior))
    return config, spec


def test_a_killed_worker_fails_only_its_point_and_the_sweep_goes_on(tmp_path: Path) -> None:
    """The 4 points whose worker is killed are failed/worker_crashed; the other 12 succeed,
    each recorded once."""
    config, spec = _setup(tmp_path, "reach_or_die")
    out = tmp_path / "r.jsonl"
    records = run_sweep(spec, out, config=config, workers=2, progress=lambda: None)
    by_reason: dict[str, list[dict[str, float]]] = {}
    for r in records:
        by_reason.setdefault(r["reason"], []).append(r["values"])
    assert len(records) == 16 == len({r["key"] for r in records})
    assert [(v["x"], v["z"]) for v in by_reason["worker_crashed"]] == [(0.4, 0.2)] * 4
    assert len(by_reason["reached"]) == 12
    assert len(out.read_text().splitlines()) == 16


def test_chunks_hold_about_a_quarter_second_of_points() -> None:
    """One point before anything is measured, then CHUNK_SECONDS of points at the mean
    point time so far, never more than MAX_CHUNK and never fewer than one."""
    size = ChunkSize()
    assert size.next() == 1
    for seconds in (0.02, 0.04):
        size.record(seconds)
    assert size.next() == int(CHUNK_SECONDS / 0.03)
    fast = ChunkSize()
    fast.record(1e-5)
    assert fast.next() == MAX_CHUNK
    slow = ChunkSize()
    slow.record(5.0)
    assert slow.next() == 1


def test_a_pybullet_sweep_with_two_workers_after_one_in_the_same_process(
    tmp_path: Path,
) -> None:
    """A one-worker pybullet sweep starts the forkserver in this process; the workers of a
    two-worker sweep forked after it start their own (they died with ChildProcessError)."""
    _, spec = _setup(tmp_path, "reach")
    spec.write_text(
        SPEC.replace("BEHAVIOR", "reach").replace("[ur5, hp3jc]", "[ur5]") + "executor: pybullet\n"
    )
    for workers in (1, 2):
        records = run_sweep(
            spec, tmp_path / f"r{workers}.jsonl", workers=workers, progress=lambda: None
        )
        assert [r["reason"] for r in records] == ["reached"] * 8


def test_on_crash_stop_ends_the_sweep_with_the_results_kept(tmp_path: Path) -> None:
    """--on-crash stop: the first dead worker stops the sweep with a clear error; what finished
    is in the file, and --resume runs only the rest."""
    config, spec = _setup(tmp_path, "reach_or_die")
    out = tmp_path / "r.jsonl"
    with pytest.raises(SweepCrashed, match=r"a worker process died .* --resume runs the rest"):
        run_sweep(spec, out, config=config, workers=2, on_crash="stop", progress=lambda: None)
    kept = len(out.read_text().splitlines())
    rest = run_sweep(spec, out, config=config, workers=2, resume=True, progress=lambda: None)
    assert kept + len(rest) == 16 and len(out.read_text().splitlines()) == 16


def test_an_unknown_behavior_reads_the_same_with_two_workers(tmp_path: Path) -> None:
    """With --workers 2 an unknown behavior is the same UnknownNameError as with one worker
    (it was BrokenProcessPool), raised before any worker starts; no results file is made."""
    config, spec = _setup(tmp_path, "reech")
    messages = []
    for workers in (1, 2):
        with pytest.raises(UnknownNameError) as info:
            run_sweep(spec, tmp_path / "r.jsonl", config=config, workers=workers)
        messages.append(str(info.value))
    assert messages[0] == messages[1] and messages[0].startswith("unknown behavior 'reech'")
    assert not (tmp_path / "r.jsonl").exists()


def test_workers_die_with_the_sweep(tmp_path: Path) -> None:
    """kill -9 of a running sweep: its worker processes are gone within seconds."""
    _, spec = _setup(tmp_path, "reach")
    slow = SPEC.replace("BEHAVIOR", "reach").replace("[0.1, 0.2]", "[0.1, 0.12, 0.14]")
    spec.write_text(slow + "executor: pybullet\n")  # about 24 x 0.3 s: time to kill it
    out = tmp_path / "r.jsonl"
    sweep = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "robobasis.cli",
            "sweep",
            str(spec),
            "--out",
            str(out),
            "--workers",
            "2",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    while not (out.is_file() and out.read_text().count("\n") >= 2):
        assert time.monotonic() < deadline and sweep.poll() is None
        time.sleep(0.05)
    workers = {json.loads(line)["worker"] for line in out.read_text().splitlines()}
    assert workers and sweep.pid not in workers
    sweep.send_signal(signal.SIGKILL)
    sweep.wait()
    alive = set(workers)
    deadline = time.monotonic() + 10
    while alive and time.monotonic() < deadline:
        alive = {pid for pid in alive if _running(pid)}
        time.sleep(0.05)
    assert not alive


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # a zombie is dead, only not yet reaped
        return stat.read().split()[2] != "Z"


def test_ctrl_c_ends_the_sweep_with_the_finished_results_kept(tmp_path: Path) -> None:
    """SIGINT to a one-worker sweep mid-motion: the motion stops, the sweep ends with status
    130 and one line saying how many results were kept; the stopped point is not recorded
    (--resume runs it again)."""
    _, spec = _setup(tmp_path, "reach")
    spec.write_text(SPEC.replace("BEHAVIOR", "reach") + "executor: pybullet\n")
    out = tmp_path / "r.jsonl"
    argv = ["sweep", str(spec), "--out", str(out), "--workers", "1"]
    sweep = subprocess.Popen(
        [sys.executable, "-m", "robobasis.cli", *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    while not (out.is_file() and out.read_text().count("\n") >= 2):
        assert time.monotonic() < deadline and sweep.poll() is None
        time.sleep(0.02)
    sweep.send_signal(signal.SIGINT)
    _, err = sweep.communicate(timeout=60)
    lines = out.read_text().splitlines()
    assert sweep.returncode == 130, err
    assert f"robobasis sweep: interrupted; {len(lines)} results kept in {out}; --resume" in err
    assert 2 <= len(lines) < 16
    assert all(json.loads(line)["reason"] != "stopped" for line in lines)
