"""The live view: `robobasis view` serves the scene on localhost while a task runs; a
browser that opens it sees the robot where the run left it, as the replay shows it."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import pytest

from robobasis.testing.browser import changed_pixels, screenshot

SEQUENCES = Path(__file__).resolve().parent.parent / "sequences"


class _View:
    """`robobasis view ...` in a child process, its output lines as they come."""

    def __init__(self, *args: str) -> None:
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "robobasis", "view", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=env,
        )
        self.lines: list[str] = []

    def wait_for(self, pattern: str, timeout: float = 120.0) -> re.Match[str]:
        deadline = time.monotonic() + timeout
        assert self.process.stdout is not None
        while time.monotonic() < deadline:
            line = self.process.stdout.readline()
            if not line:
                break
            self.lines.append(line)
            found = re.search(pattern, line)
            if found:
                return found
        raise AssertionError(f"no line matching {pattern!r}; output:\n{''.join(self.lines)}")

    def close(self) -> None:
        self.process.terminate()
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()


@pytest.fixture
def view() -> Iterator[type[_View]]:
    started: list[_View] = []

    class Started(_View):
        def __init__(self, *args: str) -> None:
            super().__init__(*args)
            started.append(self)

    yield Started
    for v in started:
        v.close()


def _get(url: str) -> str:
    with urllib.request.urlopen(url, timeout=10) as answer:
        assert answer.status == 200
        return str(answer.read().decode())


def test_the_live_view_shows_the_run_as_the_replay_does(view: type[_View], tmp_path: Path) -> None:
    """While `robobasis view FILE` serves, its URL answers with MeshCat's page; once the run
    ends, the page in Chromium shows the UR5 where the run left it: the same picture as the
    run's replay at its end (within 1 % of the pixels), and not the picture without it."""
    replay = tmp_path / "replay.html"
    live = view(str(SEQUENCES / "reach_and_align.yaml"), "--speed", "20", "--hold", "300",
                "--replay", str(replay))  # fmt: skip
    url = live.wait_for(r"live view: (http://127\.0\.0\.1:\d+/static/)").group(1)
    assert "MeshCat" in _get(url)
    live.wait_for(r"^run: succeeded")
    live.wait_for(r"^replay: ")
    shown = screenshot(url, tmp_path / "live.png")
    end = replay.as_uri() + "#t=1000&panel=0"
    replayed = screenshot(end, tmp_path / "replay_end.png")
    empty = screenshot(end + "&hide=robots", tmp_path / "replay_end_without_robots.png")
    assert changed_pixels(shown, empty) > 1000
    assert changed_pixels(shown, replayed) < 0.01 * shown.shape[0] * shown.shape[1]
    live.close()  # SIGTERM: the command ends, and MeshCat's server with it
    with pytest.raises(OSError):
        _get(url)


def test_a_robot_alone_is_served_until_the_hold_ends(view: type[_View]) -> None:
    """`robobasis view --robot baxter` serves Baxter at rest, answers, and ends after
    --hold seconds with status 0."""
    live = view("--robot", "baxter", "--hold", "5")
    url = live.wait_for(r"live view: (http://127\.0\.0\.1:\d+/static/)").group(1)
    assert "MeshCat" in _get(url)
    assert live.process.wait(120) == 0


def test_a_replay_under_a_file_is_refused_before_the_server_starts(
    view: type[_View], tmp_path: Path
) -> None:
    """`view FILE --replay` into a folder that cannot be made: one line, status 2, before
    any server or step."""
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    live = view(str(SEQUENCES / "reach_and_align.yaml"), "--replay", str(blocker / "r.html"))
    assert live.process.wait(60) == 2
    assert live.process.stdout is not None
    out = live.process.stdout.read()
    assert f"replay folder {blocker}: a file, not a folder" in out and "live view:" not in out


def test_view_without_a_file_or_a_robot_is_refused(view: type[_View]) -> None:
    """Neither a task file nor --robot: a one-line error, exit status 2, no server."""
    live = view()
    assert live.process.wait(60) == 2
    assert live.process.stdout is not None
    assert "give a task file to run, or --robot NAME to show" in live.process.stdout.read()
