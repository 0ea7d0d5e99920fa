"""The points of a sweep and the worker that runs them, built once per process or Ray actor.

A worker builds its robots and executors once and reuses them across points: loading a robot
into pybullet takes 0.2-1.4 s, which would dominate if done per point.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import time
from pathlib import Path
from typing import Any, NamedTuple

import yaml
from pydantic import ValidationError
from robobasis.core.bounds import MAX_SWEEP_POINTS
from robobasis.core.errors import ConfigError
from robobasis.core.fileio import yaml_safe
from robobasis.core.fileio.messages import format_validation_error
from robobasis.core.fileio.reading import read_text
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.tasks.references import resolve
from robobasis.schemas.sweep import SweepSpec


class Point(NamedTuple):
    """One run of a sweep."""

    key: str
    """Stable identity (robot and values) for resuming."""
    robot: str
    values: dict[str, Any]


def load_spec(path: Path) -> SweepSpec:
    """The sweep spec in a YAML file; ConfigError names the file and the fields."""
    try:
        data = yaml_safe.load(read_text(path))
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"{path}: cannot read the sweep spec: {exc}") from exc
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, str(path), SweepSpec)) from exc
    MAX_SWEEP_POINTS.check(point_count(spec), f"{path}: robots x grid")
    return spec


def point_count(spec: SweepSpec) -> int:
    """How many points the spec has (robots times every grid axis), without listing them."""
    return len(spec.robots) * math.prod(len(values) for values in spec.grid.values())


def points(spec: SweepSpec) -> list[Point]:
    """Every robot x grid combination, in a fixed order."""
    axes = list(spec.grid)
    out = []
    for robot in spec.robots:
        for combo in itertools.product(*spec.grid.values()):
            values = dict(zip(axes, combo, strict=True))
            out.append(Point(json.dumps([robot, values], sort_keys=True), robot, values))
    return out


class Worker:
    """What a worker process keeps between points: the registry and its connected robots."""

    def __init__(
        self, config: Path | None, executor: str | None, spec: SweepSpec, spec_dir: Path
    ) -> None:
        self.registry = RobotRegistry.load(config, executor=executor)
        self.spec = spec
        self.spec_dir = spec_dir
        self.robots: dict[str, Robot] = {}
        self.builds = 0
        """Robots built by this worker (the reuse the benchmark and a test check)."""

    def robot(self, name: str) -> Robot:
        if name not in self.robots:
            robot = self.registry.robot(name)
            if not robot.executor.connected:
                robot.connect()
            self.robots[name] = robot
            self.builds += 1
        robot = self.robots[name]
        if not robot.executor.connected:  # after a fault: start cleanly
            robot.connect()
        return robot

    def run(self, point: Point) -> dict[str, Any]:
        started = time.perf_counter()
        robot = self.robot(point.robot)
        behaviors = self.registry.behaviors
        reset = self.spec.before_each
        if reset is not None:
            behaviors.for_robot(reset.behavior, robot).run(robot, None, reset.input)
        context = {"point": point.values}
        record: dict[str, Any] = {"key": point.key, "robot": point.robot, "values": point.values}
        if self.spec.behavior is not None:
            inputs = resolve(self.spec.input, context, var="point")
            outcome = behaviors.for_robot(self.spec.behavior, robot).run(robot, None, inputs)
            data = outcome.model_dump(mode="json", exclude={"trajectory"})
            record.update(
                status=outcome.status,
                reason=outcome.reason,
                message=outcome.message,
                position_error=data.get("position_error"),
                outcome=data,
            )
        else:
            from robobasis.core.tasks.runner import run_sequence

            result = run_sequence(
                self.spec_dir / str(self.spec.sequence),
                self.registry,
                point.robot,
                progress=lambda _: None,
                extra_context=context,
            )
            last = result.steps[-1] if result.steps else None
            errors = [s.outcome.get("position_error") for s in result.steps if s.outcome]
            record.update(
                status=result.status,
                reason=result.reason,
                message=last.message if last else "",
                position_error=max((e for e in errors if e is not None), default=None),
            )
        if record["reason"] == "stopped" or record["status"] == "interrupted":
            # an operator's stop (Ctrl-C reaches every process of the sweep): end the sweep
            # here; the point is not recorded, so --resume runs it again
            raise KeyboardInterrupt(f"point {point.key} was stopped")
        record.update(
            seconds=time.perf_counter() - started, worker=os.getpid(), worker_builds=self.builds
        )
        return record


_WORKER: Worker | None = None


def init_worker(config: Path | None, executor: str | None, spec: SweepSpec, spec_dir: Path) -> None:
    global _WORKER
    _WORKER = Worker(config, executor, spec, spec_dir)


def run_point(point: Point) -> dict[str, Any]:
    assert _WORKER is not None
    return _WORKER.run(point)


def run_points(chunk: list[Point]) -> list[dict[str, Any]]:
    """The records of a chunk of points, run one after the other in this worker."""
    assert _WORKER is not None
    return [_WORKER.run(point) for point in chunk]
