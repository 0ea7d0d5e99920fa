"""Validating a task file against the robot, the behaviors and the world, before any motion.

Every problem is reported at once, each with file:line:column, the step, the field and the fix:
the structure (in `sequence.load`), each step's behavior and its input for every for_each item,
the references between steps (to earlier steps only, to fields their outcomes have, of a type
the input can take), and whatever each behavior's own `check` finds on this robot and world
(an unknown configuration or object, a missing file, a target out of reach).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

from pydantic import BaseModel, ValidationError
from robobasis.core.errors import PluginError, RobobasisError, UnknownNameError
from robobasis.core.fileio.messages import readable_errors
from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.tasks.errors import SequenceInvalid, SequenceProblem, UnresolvedReference
from robobasis.core.tasks.references import (
    MALFORMED,
    Location,
    kinds,
    lookup,
    mismatch,
    references,
    resolve,
    schema_at,
)
from robobasis.core.tasks.robots import file_robot
from robobasis.core.tasks.sequence import (
    LoadedSequence,
    file_inputs_relative_to,
    items_of,
    load,
    pydantic_problem,
)
from robobasis.schemas.sequence import Step


class _Validator:
    """The state of one validation: the robot, the world, and the steps seen so far."""

    def __init__(
        self,
        loaded: LoadedSequence,
        registry: RobotRegistry,
        robot_name: str | None,
        extra: dict[str, Any] | None,
    ) -> None:
        self.loaded = loaded
        self.registry = registry
        self.problems: list[SequenceProblem] = []
        self.world = loaded.world()
        self.world_dict = self.world.model_dump(mode="json")
        self.extra = dict(extra or {})
        self.earlier: dict[str, int] = {}
        self.later = {s.id: i for i, s in enumerate(loaded.sequence.steps) if s.id}
        self.default_robot = robot_name or loaded.sequence.robot
        self._robots: dict[tuple[str | None, Location], Robot | None] = {}
        self.robots: dict[str, Robot] = {}
        """The robots the steps run on, set up as the file says (what the runner uses)."""
        self._failed_setups: set[str] = set()
        self._setups()

    def _robot(self, name: str | None, at: Location, label: str | None = None) -> Robot | None:
        """The robot called name (None: the file's default), each problem reported once, at
        the step's robot: key or the file's."""
        key = (name, at)
        if key in self._robots:
            return self._robots[key]
        robot = None
        if name is None:
            self.problems.append(
                self.loaded.problem(
                    at,
                    "no robot: give robot: in the file (or in this step) or --robot NAME; "
                    f"available: {', '.join(self.registry.names)}",
                    label,
                )
            )
        elif name in self.robots or name in self._failed_setups:
            robot = self.robots.get(name)
        else:
            try:
                self.registry.robot(name)
            except (UnknownNameError, PluginError) as exc:
                self.problems.append(self.loaded.problem(at, str(exc), label))
            else:
                robot = self._set_up(name)
        self._robots[key] = robot
        return robot

    def _setups(self) -> None:
        """Every robots: entry names a robot (set up when a step uses it)."""
        for name in self.loaded.sequence.robots:
            try:
                self.registry.robot(name)
            except (UnknownNameError, PluginError) as exc:
                self.problems.append(self.loaded.problem(("robots", name), str(exc)))

    def _set_up(self, name: str) -> Robot | None:
        """The robot as the file sets it up; a setup that fails is reported at its entry."""
        try:
            robot = file_robot(self.loaded.sequence, self.registry, name, self.robots)
        except RobobasisError as exc:
            field = "executor" if getattr(exc, "kind", None) == "executor" else None
            at: Location = ("robots", name, field) if field else ("robots", name)
            self.problems.append(self.loaded.problem(at, f"robot '{name}': {exc}"))
            self._failed_setups.add(name)
            return None
        self.robots[name] = robot
        return robot

    def step_robot(self, index: int, step: Step, label: str) -> Robot | None:
        """The step's own robot, or the file's default."""
        if step.robot is not None:
            return self._robot(step.robot, ("steps", index, "robot"), label)
        return self._robot(self.default_robot, ("robot",))

    def step(self, index: int, step: Step) -> None:
        label = self.loaded.step_label(index)
        at: Location = ("steps", index)
        if step.id in self.earlier:
            self.problems.append(
                self.loaded.problem(
                    (*at, "id"),
                    f"id '{step.id}' is already step #{self.earlier[step.id] + 1}'s; "
                    "ids must be unique",
                    label,
                )
            )
        try:
            behavior: Behavior[Any, Any] | None = self.registry.behaviors.get(step.behavior)
        except UnknownNameError as exc:
            self.problems.append(self.loaded.problem((*at, "behavior"), str(exc), label))
            behavior = None
        robot = self.step_robot(index, step, label)
        runtime_fields = self._references(index, step, label, behavior)
        if step.id:
            self.earlier[step.id] = index
        if behavior is not None:
            self._inputs(index, step, label, behavior, runtime_fields, robot)

    # references -------------------------------------------------------------------------------

    def _references(
        self, index: int, step: Step, label: str, behavior: Behavior[Any, Any] | None
    ) -> set[str]:
        """Check every reference of the step's input; the top-level input fields that take a
        value only known at run time (an earlier step's outcome)."""
        runtime: set[str] = set()
        var = step.for_each.var if step.for_each else None
        axes = list(step.for_each.grid) if step.for_each and step.for_each.grid else None
        for location, path in references(step.input):
            where = ("steps", index, "input", *location)
            problem = self._reference(path, var, axes, location, behavior)
            if problem is not None:
                self.problems.append(self.loaded.problem(where, problem, label))
            if path[0] in self.earlier:
                runtime.add(str(location[0]))
        return runtime

    def _reference(
        self,
        path: list[str],
        var: str | None,
        axes: list[str] | None,
        location: Location,
        behavior: Behavior[Any, Any] | None,
    ) -> str | None:
        """What is wrong with one reference, or None."""
        head, text = path[0], "${" + ".".join(path) + "}"
        if head == MALFORMED:
            return f"{path[1]!r} is not a reference: write ${{step.field}}"
        if var is not None and head == var:
            if axes is not None and len(path) > 1 and path[1] not in axes:
                return f"the grid has no axis '{path[1]}'; axes: {', '.join(axes)}"
            return None
        if head in self.extra:
            return self._found(self.extra[head], path[1:], f"${{{head}}}")
        if head == "world":
            problem = self._found(self.world_dict, path[1:], "world")
            objects = ", ".join(self.world.objects) or "(none)"
            return None if problem is None else f"{problem} (objects: {objects})"
        if head in self.earlier:
            return self._typed(text, path, location, behavior)
        if head in self.later:
            return (
                f"{text} refers to step '{head}', which runs later (#{self.later[head] + 1}); "
                "a step can only use earlier outcomes"
            )
        known = ", ".join(self.earlier) or "(none yet)"
        hint = f", the for_each variable {var}" if var else ""
        return f"{text}: no earlier step '{head}' (earlier step ids: {known}; or world{hint})"

    @staticmethod
    def _found(value: Any, path: list[str], what: str) -> str | None:
        try:
            lookup(value, path, what)
        except UnresolvedReference as exc:
            return str(exc)
        return None

    def _typed(
        self,
        text: str,
        path: list[str],
        location: Location,
        behavior: Behavior[Any, Any] | None,
    ) -> str | None:
        """An earlier step's outcome field: it exists, and its type fits where it goes."""
        step = self.loaded.sequence.steps[self.earlier[path[0]]]
        try:
            source = self.registry.behaviors.get(step.behavior)
        except UnknownNameError:  # reported at that step already
            return None
        try:
            given = kinds(*schema_at(source.outcome_model, list(path[1:])))
        except UnresolvedReference as exc:
            return f"{text}: step '{path[0]}': {exc}"
        if behavior is None:
            return None
        try:
            expected = kinds(*schema_at(behavior.input_model, list(location)))
        except UnresolvedReference as exc:
            return f"{exc}".replace("the outcome", "the input")
        problem = mismatch(given, expected)
        return None if problem is None else f"{text} cannot go here: {problem}"

    # inputs -----------------------------------------------------------------------------------

    def _inputs(
        self,
        index: int,
        step: Step,
        label: str,
        behavior: Behavior[Any, Any],
        runtime_fields: set[str],
        robot: Robot | None,
    ) -> None:
        """The input of every for_each item validated, and checked by the behavior on the
        step's robot."""
        seen: set[str] = set()
        var = step.for_each.var if step.for_each else "item"
        model: type[BaseModel] = behavior.input_model
        for n, item in enumerate(items_of(step)):
            suffix = f" (for_each item {n + 1}: {item!r})" if step.for_each else ""
            data = {k: v for k, v in step.input.items() if k not in runtime_fields}
            data = file_inputs_relative_to(self.loaded.path.parent, data)
            try:
                data = resolve(data, {"world": self.world_dict, **self.extra, var: item}, var)
                inputs = model.model_validate(data)
            except UnresolvedReference as exc:
                # the static reference check has said it already, with the reference's place
                if not any(p.step == label and "${" in p.message for p in self.problems):
                    self.problems.append(
                        self.loaded.problem(("steps", index, "input"), str(exc), label)
                    )
                return
            except ValidationError as exc:
                for err in readable_errors(exc):
                    loc = tuple(err["loc"])
                    if err["type"] == "missing" and loc and str(loc[0]) in runtime_fields:
                        continue
                    p = pydantic_problem(
                        self.loaded, ("steps", index, "input", *loc), err, None, label, model
                    )
                    if f"{p.field}:{p.message}" not in seen:
                        seen.add(f"{p.field}:{p.message}")
                        self.problems.append(p._replace(message=p.message + suffix))
                continue
            for problem in behavior.check(robot, self.world, inputs):
                if problem.field and str(problem.field[0]) in runtime_fields:
                    continue  # the value checked is the literal one validate saw, not the run's
                p = self.loaded.problem(
                    ("steps", index, "input", *problem.field), problem.message + suffix, label
                )
                if f"{p.field}:{p.message}" not in seen:
                    seen.add(f"{p.field}:{p.message}")
                    self.problems.append(p)


def validate(
    loaded: LoadedSequence,
    registry: RobotRegistry,
    robot_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> list[SequenceProblem]:
    """Every problem of the sequence on the chosen robot (empty: it may run).

    extra: more names references may use (a sweep's ${point...}), with their values."""
    return _validated(loaded, registry, robot_name, extra).problems


def _validated(
    loaded: LoadedSequence,
    registry: RobotRegistry,
    robot_name: str | None,
    extra: dict[str, Any] | None,
) -> _Validator:
    """Every step checked, in order: the validator with its problems and robots."""
    validator = _Validator(loaded, registry, robot_name, extra)
    for index, step in enumerate(loaded.sequence.steps):
        validator.step(index, step)
    return validator


class Validated(NamedTuple):
    """A task file that may run, and its robots as it sets them up (not connected)."""

    loaded: LoadedSequence
    robots: dict[str, Robot]


def prepare(
    path: Path,
    registry: RobotRegistry,
    robot_name: str | None = None,
    extra: dict[str, Any] | None = None,
    *,
    skill_library: Path | None = None,
) -> Validated:
    """load + validate, with the robots the steps run on; SequenceInvalid with every
    problem when there is any. skill_library: the folder to use instead of the file's."""
    loaded = load(path)
    if skill_library is not None:
        loaded = loaded.with_skill_library(skill_library)
    validator = _validated(loaded, registry, robot_name, extra)
    if validator.problems:
        raise SequenceInvalid(validator.problems)
    return Validated(loaded, validator.robots)


def load_and_validate(
    path: Path,
    registry: RobotRegistry,
    robot_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> LoadedSequence:
    """load + validate; SequenceInvalid with every problem when there is any."""
    return prepare(path, registry, robot_name, extra).loaded


__all__ = ["Validated", "load_and_validate", "prepare", "validate"]
