"""Running a validated sequence on a robot, recording every step's outcome.

Nothing runs unless the whole file validates. A failing step (on_failure: stop), or Ctrl-C,
stops the robot and the sequence there, and the results say where and why. Results are
written atomically as JSON.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict
from robobasis.core.fileio.atomic import write_atomically
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks.sequence import (
    LoadedSequence,
    file_inputs_relative_to,
    items_of,
    load_and_validate,
    resolve,
)
from robobasis.schemas.sequence import Retry


class StepRecord(BaseModel):
    """One run of one step (for one for_each item, one attempt)."""

    model_config = ConfigDict(frozen=True)

    index: int
    """Position of the step in the file (1-based)."""
    id: str | None
    behavior: str
    item: Any = None
    attempt: int = 1
    status: str
    reason: str
    message: str = ""
    outcome: dict[str, Any] | None = None


class RunResult(BaseModel):
    """The results file."""

    model_config = ConfigDict(frozen=True)

    file: str
    robot: str
    executor: str
    started: str
    seconds: float
    status: Literal["succeeded", "failed", "interrupted"]
    stopped_at: str | None = None
    """The step where the run stopped early, if it did."""
    reason: str = ""
    steps: list[StepRecord]


def run_sequence(
    path: Path,
    registry: RobotRegistry,
    robot_name: str | None = None,
    *,
    results: Path | None = None,
    progress: Callable[[str], None] = print,
    extra_context: dict[str, Any] | None = None,
) -> RunResult:
    """Validate (SequenceInvalid before any motion), then run the file on the robot.

    extra_context: more values references may use, e.g. a sweep's {"point": {...}}."""
    loaded = load_and_validate(path, registry, robot_name, extra_context)
    name = str(robot_name or loaded.sequence.robot)
    robot = registry.robot(name)
    if not robot.executor.connected:
        robot.connect()
    world = loaded.world()
    context: dict[str, Any] = {"world": world.model_dump(mode="json"), **(extra_context or {})}
    records: list[StepRecord] = []
    started, t0 = datetime.now(UTC).isoformat(timespec="seconds"), time.perf_counter()
    status: Literal["succeeded", "failed", "interrupted"] = "succeeded"
    stopped_at, why = None, ""
    total = sum(len(items_of(s)) for s in loaded.sequence.steps)
    done = 0
    try:
        for index, step in enumerate(loaded.sequence.steps):
            behavior = registry.behaviors.for_robot(step.behavior, robot)
            var = step.for_each.var if step.for_each else "item"
            attempts = 1 + (step.on_failure.retry if isinstance(step.on_failure, Retry) else 0)
            stop = False
            for item in items_of(step):
                done += 1
                for attempt in range(1, attempts + 1):
                    inputs = resolve(
                        file_inputs_relative_to(path.parent, step.input),
                        {**context, var: item},
                        var,
                    )
                    outcome = behavior.run(robot, world, inputs)
                    dumped = outcome.model_dump(mode="json", exclude={"trajectory"})
                    records.append(
                        StepRecord(
                            index=index + 1,
                            id=step.id,
                            behavior=step.behavior,
                            item=item,
                            attempt=attempt,
                            status=outcome.status,
                            reason=outcome.reason,
                            message=outcome.message,
                            outcome=dumped,
                        )
                    )
                    label = loaded.step_label(index)
                    tail = (
                        f" ({outcome.message})"
                        if outcome.status != "succeeded" and outcome.message
                        else ""
                    )
                    progress(f"[{done}/{total}] {label}: {outcome.status} ({outcome.reason}){tail}")
                    if outcome.status == "succeeded":
                        break
                if step.id:
                    context[step.id] = dumped  # a for_each step's reference is its last item's
                if outcome.status != "succeeded":
                    status = "failed"
                    if step.on_failure != "continue":
                        stopped_at, why = (
                            loaded.step_label(index),
                            f"{outcome.reason}: {outcome.message}",
                        )
                        robot.executor.stop()
                        stop = True
                        break
            if stop:
                break
    except KeyboardInterrupt:
        robot.executor.stop()
        status, stopped_at, why = (
            "interrupted",
            loaded.step_label(index),
            "interrupted (Ctrl-C); robot stopped",
        )
    result = RunResult(
        file=str(path),
        robot=name,
        executor=robot.executor.name,
        started=started,
        seconds=time.perf_counter() - t0,
        status=status,
        stopped_at=stopped_at,
        reason=why,
        steps=records,
    )
    if results is not None:
        write_atomically(results, json.dumps(result.model_dump(mode="json"), indent=1) + "\n")
    return result


__all__ = ["LoadedSequence", "RunResult", "StepRecord", "run_sequence"]
