"""Recorded runs for the replay's tests: a task file run with a Recording watching."""

from __future__ import annotations

import base64
import re
from pathlib import Path

from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.replay.recording import Recording
from robobasis.core.tasks.runner import RunResult, run_sequence

SEQUENCES = Path(__file__).resolve().parent.parent / "sequences"
REACH_AND_ALIGN = SEQUENCES / "reach_and_align.yaml"


def record_run(
    registry: RobotRegistry, robot: str | None, task: Path = REACH_AND_ALIGN
) -> tuple[Recording, RunResult]:
    """Run the task file (quietly) with a recording; both."""
    recording = Recording()
    result = run_sequence(task, registry, robot, observer=recording, progress=lambda _: None)
    return recording, result


def payload(page: str) -> bytes:
    """The packed document of a replay page (what its script unpacks)."""
    found = re.search(r'id="replay-data" type="application/octet-stream">([^<]*)<', page)
    assert found is not None
    return base64.b64decode(found.group(1))
