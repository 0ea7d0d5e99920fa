"""Running a validated sequence on a robot, recording every step's outcome.

Nothing runs unless the whole file validates. A failing step (on_failure: stop), or Ctrl-C,
stops the robot and the sequence there, and the results say where and why. The results file
is checked before the first motion; every finished step is appended to RESULTS.partial.jsonl
as it happens (a killed run keeps them all), and the whole result replaces RESULTS atomically
at the end, when the partial file is removed. A motion ended by
stop() or Ctrl-C (reason `stopped`) ends the sequence whatever its on_failure says: retries
and `continue` are for the task's failures, not for an operator's stop. Results are
written atomically as JSON.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Literal, TextIO

from pydantic import BaseModel, ConfigDict
from robobasis.core.errors import ConfigError
from robobasis.core.fileio import strict_json
from robobasis.core.fileio.atomic import write_atomically
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.tasks.references import resolve
from robobasis.core.tasks.sequence import LoadedSequence, file_inputs_relative_to, items_of
from robobasis.core.tasks.validation import prepare
from robobasis.schemas.outcome import BehaviorOutcome
from robobasis.schemas.sequence import Retry, Step

_log = logging.getLogger(__name__)


class StepRecord(BaseModel):
    """One run of one step (for one for_each item, one attempt)."""

    model_config = ConfigDict(frozen=True)

    index: int
    """Position of the step in the file (1-based)."""
    id: str | None
    robot: str
    """The robot the step ran on."""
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
    """The robot of the steps that name none, or the first step's when every step names its
    own (each step's record names its robot)."""
    executor: str
    started: str
    seconds: float
    status: Literal["succeeded", "failed", "interrupted"]
    stopped_at: str | None = None
    """The step where the run stopped early, if it did."""
    reason: str = ""
    steps: list[StepRecord]


OnOutcome = Callable[[StepRecord, BehaviorOutcome, Robot], None]
"""What run_sequence's on_outcome is called with: the record, the outcome, the robot."""


class RunObserver:
    """Watches a run as it goes (a replay recording, a live view); every method is a no-op
    here, and a subclass overrides those it needs."""

    def run_started(self, loaded: LoadedSequence, robots: dict[str, Robot]) -> None:
        """The file validated; its robots (unconnected, where they rest) are about to run."""

    def step_started(self, label: str, robot: Robot, inputs: dict[str, Any]) -> None:
        """A step's item is about to run on robot, with its references resolved."""

    def step_finished(self, record: StepRecord, outcome: BehaviorOutcome, robot: Robot) -> None:
        """It ran (every attempt is a record)."""

    def run_finished(self) -> None:
        """The run is over (done, stopped, failed or raising): let go of its robots."""


class _Run:
    """One run of a validated sequence: the robot, the references' context and the records."""

    def __init__(
        self,
        loaded: LoadedSequence,
        registry: RobotRegistry,
        robots: dict[str, Robot],
        default: str,
        progress: Callable[[str], None],
        extra_context: dict[str, Any] | None,
        journal: TextIO | None = None,
        on_outcome: OnOutcome | None = None,
        observer: RunObserver | None = None,
    ) -> None:
        self.loaded, self.registry, self.progress = loaded, registry, progress
        self.observer = observer or RunObserver()
        self.robots, self.default = robots, default
        """The file's robots by name; the one of steps that name none."""
        self.started: set[str] = set()
        """The robots whose first step has come: each is connected then (at home), not
        before, so that until its turn the others see it resting where it parks."""
        self.journal = journal
        """Where each step's record goes as soon as it exists (one JSON line, flushed)."""
        self.on_outcome = on_outcome
        self.world = loaded.world()
        self.context: dict[str, Any] = {
            "world": self.world.model_dump(mode="json"),
            **(extra_context or {}),
        }
        self.records: list[StepRecord] = []
        self.total = sum(len(items_of(s)) for s in loaded.sequence.steps)
        self.done = 0
        self.failed = False
        self.stopped = False
        """An operator stopped a motion (stop() or Ctrl-C)."""

    def step(self, index: int, step: Step) -> str | None:
        """Every item of one step, with its retries; why the sequence stops here, or None."""
        robot = self.robots[step.robot or self.default]
        if robot.name not in self.started:  # at its first step (once: a fault disconnects)
            self.started.add(robot.name)
            if not robot.executor.connected:
                robot.connect()
        behavior = self.registry.behaviors.for_robot(step.behavior, robot)
        for item in items_of(step):
            self.done += 1
            outcome = self._attempts(index, step, robot, behavior, item)
            if step.id:  # a for_each step's reference is its last item's outcome (with a
                # recorded trajectory, which learn_skill takes; the records leave it out)
                self.context[step.id] = outcome.model_dump(mode="json")
            if outcome.status != "succeeded":
                self.failed = True
                self.stopped = outcome.reason == "stopped"
                if step.on_failure != "continue" or self.stopped:
                    return f"{outcome.reason}: {outcome.message}"
        return None

    def _attempts(
        self, index: int, step: Step, robot: Robot, behavior: Behavior[Any, Any], item: Any
    ) -> BehaviorOutcome:
        """One item of a step, tried again as on_failure allows; the last outcome."""
        var = step.for_each.var if step.for_each else "item"
        context = {**self.context, var: item}
        attempts = 1 + (step.on_failure.retry if isinstance(step.on_failure, Retry) else 0)
        folder = self.loaded.path.parent
        for attempt in range(1, attempts + 1):
            inputs = resolve(file_inputs_relative_to(folder, step.input), context, var)
            self.observer.step_started(self.loaded.step_label(index), robot, inputs)
            outcome: BehaviorOutcome = behavior.run(robot, self.world, inputs)
            record = StepRecord(
                index=index + 1,
                id=step.id,
                robot=robot.name,
                behavior=step.behavior,
                item=item,
                attempt=attempt,
                status=outcome.status,
                reason=outcome.reason,
                message=outcome.message,
                outcome=outcome.model_dump(mode="json", exclude={"trajectory"}),
            )
            self.records.append(record)
            self.observer.step_finished(record, outcome, robot)
            if self.on_outcome is not None:
                self.on_outcome(record, outcome, robot)
            if self.journal is not None:
                line = strict_json.dumps(record.model_dump(mode="json"))
                self.journal.write(line + "\n")
                self.journal.flush()
            failed = outcome.status != "succeeded" and outcome.message
            tail = f" ({outcome.message})" if failed else ""
            on = f" on {robot.name}" if len(self.robots) > 1 else ""
            self.progress(
                f"[{self.done}/{self.total}] {self.loaded.step_label(index)}{on}: "
                f"{outcome.status} ({outcome.reason}){tail}"
            )
            if outcome.status == "succeeded" or outcome.reason == "stopped":
                break
        return outcome


def run_sequence(
    path: Path,
    registry: RobotRegistry,
    robot_name: str | None = None,
    *,
    results: Path | None = None,
    progress: Callable[[str], None] = print,
    extra_context: dict[str, Any] | None = None,
    skill_library: Path | None = None,
    on_outcome: OnOutcome | None = None,
    observer: RunObserver | None = None,
) -> RunResult:
    """Validate (SequenceInvalid before any motion), then run the file on its robots, set
    up as its robots: and simulation: say.

    extra_context: more values references may use, e.g. a sweep's {"point": {...}}.
    skill_library: the folder to use instead of the file's world.skill_library.
    on_outcome: called with every record, its whole outcome (a recorded trajectory
    included, which the records leave out) and the robot it ran on, as the file set it up.
    observer: told of the run's robots, and of every step as it starts and ends."""
    loaded, robots = prepare(path, registry, robot_name, extra_context, skill_library=skill_library)
    journal = None if results is None else _open_journal(results)
    default = robot_name or loaded.sequence.robot
    names = [step.robot or default for step in loaded.sequence.steps]
    try:
        name = default if default in robots else str(names[0])  # a robot that runs a step
        run = _Run(
            loaded, registry, robots, name, progress, extra_context, journal, on_outcome, observer
        )
        run.observer.run_started(loaded, robots)
        try:
            result = _finish(path, results, journal, robots, name, loaded, run)
        finally:
            run.observer.run_finished()
    except BaseException:  # what went wrong is raised; a robot that cannot be released, said
        for failure in _each(robots, lambda robot: _release(robot, registry)):
            _log.warning("releasing a robot after the run failed: %s", failure)
        raise
    failures = _each(robots, lambda robot: _release(robot, registry))
    if failures:
        raise failures[0]
    return result


def _release(robot: Robot, registry: RobotRegistry) -> None:
    """Disconnect the file's own copy of a robot (the registry's stay connected)."""
    if robot is not registry.robot(robot.name):
        robot.executor.disconnect()


def _each(robots: dict[str, Robot], action: Callable[[Robot], None]) -> list[Exception]:
    """action on every robot, the others still served when one fails; the failures."""
    failures = []
    for robot in robots.values():
        try:
            action(robot)
        except Exception as exc:
            failures.append(exc)
    return failures


def _stop_all(robots: dict[str, Robot]) -> str:
    """Stop every robot, even when one cannot be; '' or what failed, for the results."""
    failures = _each(robots, lambda robot: robot.executor.stop())
    return "".join(f"; stopping failed: {exc}" for exc in failures)


def _finish(
    path: Path,
    results: Path | None,
    journal: TextIO | None,
    robots: dict[str, Robot],
    name: str,
    loaded: LoadedSequence,
    run: _Run,
) -> RunResult:
    """Run every step, stop every robot where the run stops, write the results."""
    started, t0 = datetime.now(UTC).isoformat(timespec="seconds"), time.perf_counter()
    status: Literal["succeeded", "failed", "interrupted"] = "succeeded"
    stopped_at, why = None, ""
    index = 0
    try:
        for index, step in enumerate(loaded.sequence.steps):
            reason = run.step(index, step)
            if reason is not None:
                stopped_at, why = loaded.step_label(index), reason + _stop_all(robots)
                break
        if run.failed:
            status = "interrupted" if run.stopped else "failed"
    except KeyboardInterrupt:
        failed = _stop_all(robots)
        status, stopped_at = "interrupted", loaded.step_label(index)
        why = f"interrupted (Ctrl-C){failed or '; every robot stopped'}"
    result = RunResult(
        file=str(path),
        robot=name,
        executor=robots[name].executor.name,
        started=started,
        seconds=time.perf_counter() - t0,
        status=status,
        stopped_at=stopped_at,
        reason=why,
        steps=run.records,
    )
    if results is not None and journal is not None:
        text = strict_json.dumps(result.model_dump(mode="json"), indent=1)
        write_atomically(results, text + "\n")
        journal.close()
        Path(journal.name).unlink(missing_ok=True)
    return result


def partial_path(results: Path) -> Path:
    """Where a run streams its finished steps while it writes `results`."""
    return results.with_name(results.name + ".partial.jsonl")


def _open_journal(results: Path) -> TextIO:
    """Check the results path before anything moves, and open the step journal beside it."""
    if results.is_dir():
        raise ConfigError(f"{results}: a folder; give --json a file name")
    if not results.parent.is_dir():
        raise ConfigError(f"{results}: its folder {results.parent} does not exist")
    try:
        return partial_path(results).open("w", encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{results}: cannot write next to it ({exc.strerror})") from None


__all__ = ["RunObserver", "RunResult", "StepRecord", "run_sequence"]
