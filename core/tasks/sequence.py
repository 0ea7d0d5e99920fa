"""Sequence files: loading (YAML, positions kept), validation before motion, references.

A sequence is validated whole before anything moves: its structure, every step's behavior and
input (for each for_each item), the references between steps, the robot, the skills, and the
targets the robot cannot reach where that is known beforehand. Every error is reported at
once, each with file:line:column, the step, the field and the fix.

References are whole values of the form ${...}: ${STEP.FIELD...} is a field of an earlier
step's outcome, ${world.objects.NAME.FIELD...} a field of a world object, and ${VAR...} the
current for_each item (VAR is `item` unless the step names another).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails
from robobasis.core.errors import ConfigError, PluginError, UnknownNameError
from robobasis.core.fileio.messages import _inner_model, describe_error
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import quaternion_xyzw_to_matrix
from robobasis.core.learning.skills import SkillLibrary
from robobasis.schemas.sequence import Sequence, Step
from robobasis.schemas.world import World

_REFERENCE = re.compile(r"^\$\{\s*([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*)\s*\}$")
Location = tuple[str | int, ...]


class SequenceError(NamedTuple):
    """One problem in a sequence file."""

    file: str
    line: int
    column: int
    step: str | None
    field: str
    message: str

    def __str__(self) -> str:
        step = f" step {self.step}:" if self.step else ""
        field = f" {self.field}:" if self.field else ""
        return f"{self.file}:{self.line}:{self.column}:{step}{field} {self.message}"


class SequenceInvalid(ConfigError):
    """A sequence file with errors; nothing was run."""

    def __init__(self, errors: list[SequenceError]) -> None:
        self.errors = errors
        super().__init__("\n".join(str(e) for e in errors))


class LoadedSequence(NamedTuple):
    path: Path
    sequence: Sequence
    marks: dict[Location, tuple[int, int]]
    """Line and column (1-based) of every node of the file, by its location."""

    def where(self, location: Location) -> tuple[int, int]:
        """The position of location, or of its nearest enclosing node."""
        for n in range(len(location), -1, -1):
            if location[:n] in self.marks:
                return self.marks[location[:n]]
        return (1, 1)

    def error(self, location: Location, message: str, step: str | None = None) -> SequenceError:
        line, column = self.where(location)
        field = (
            ".".join(str(p) for p in location[2:])
            if location[:1] == ("steps",)
            else ".".join(str(p) for p in location)
        )
        return SequenceError(str(self.path), line, column, step, field, message)

    def step_label(self, index: int) -> str:
        step = self.sequence.steps[index]
        return step.id or f"#{index + 1} ({step.behavior})"

    def world(self) -> World:
        """The sequence's world, its skill library resolved relative to the file."""
        world = self.sequence.world
        library = Path(world.skill_library)
        if not library.is_absolute():
            library = self.path.parent / library
        return world.model_copy(update={"skill_library": str(library)})


def file_inputs_relative_to(folder: Path, value: Any) -> Any:
    """Input fields named *_file that hold a relative path, made relative to folder (the
    sequence file's), so that a sequence runs from any working directory."""
    if isinstance(value, dict):
        out = {}
        for key, inner in value.items():
            if key.endswith("_file") and isinstance(inner, str) and not _REFERENCE.match(inner):
                path = Path(inner)
                out[key] = str(path if path.is_absolute() else folder / path)
            else:
                out[key] = file_inputs_relative_to(folder, inner)
        return out
    if isinstance(value, list):
        return [file_inputs_relative_to(folder, v) for v in value]
    return value


def _parse(text: str) -> tuple[yaml.Node | None, Any]:
    """The node tree (for line numbers) and the data it holds, from one safe parse."""
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        return node, None if node is None else loader.construct_document(node)
    finally:
        loader.dispose()


def _marks(node: yaml.Node, location: Location = ()) -> dict[Location, tuple[int, int]]:
    out = {location: (node.start_mark.line + 1, node.start_mark.column + 1)}
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            out.update(_marks(value, (*location, str(key.value))))
            out[(*location, str(key.value))] = (key.start_mark.line + 1, key.start_mark.column + 1)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            out.update(_marks(item, (*location, i)))
    return out


def load(path: Path) -> LoadedSequence:
    """Parse and validate the file's structure; SequenceInvalid lists every error."""
    label = str(path)
    if not path.is_file():
        raise SequenceInvalid([SequenceError(label, 1, 1, None, "", "no such file")])
    text = path.read_text()
    try:
        node, data = _parse(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise SequenceInvalid(
            [SequenceError(label, line, column, None, "", f"not valid YAML: {exc}")]
        ) from exc
    if not isinstance(data, dict):
        raise SequenceInvalid(
            [SequenceError(label, 1, 1, None, "", "a sequence file is a mapping with steps:")]
        )
    marks = _marks(node) if node is not None else {}
    try:
        sequence = Sequence.model_validate(data)
    except ValidationError as exc:
        partial = LoadedSequence(path, Sequence.model_construct(steps=[]), marks)
        raise SequenceInvalid(
            [
                _pydantic_error(partial, tuple(err["loc"]), err, data)
                for err in exc.errors(include_url=False)
            ]
        ) from exc
    return LoadedSequence(path, sequence, marks)


def _pydantic_error(
    loaded: LoadedSequence,
    loc: Location,
    err: ErrorDetails,
    data: Any,
    step: str | None = None,
    model: type[BaseModel] = Sequence,
) -> SequenceError:
    message = describe_error(err, model, noun="field", echo_lists=False)
    if step is None and len(loc) >= 2 and loc[0] == "steps" and isinstance(loc[1], int):
        steps = data.get("steps") if isinstance(data, dict) else None
        if isinstance(steps, list) and loc[1] < len(steps) and isinstance(steps[loc[1]], dict):
            step = str(steps[loc[1]].get("id") or f"#{loc[1] + 1}")
    return loaded.error(loc, message, step)


# references -----------------------------------------------------------------------------------


def references(value: Any, location: Location = ()) -> Iterator[tuple[Location, list[str]]]:
    """(location within the input, reference path) of every ${...} value."""
    if isinstance(value, str):
        match = _REFERENCE.match(value)
        if match:
            yield location, match.group(1).split(".")
        elif "${" in value:
            yield location, ["<malformed>", value]
    elif isinstance(value, dict):
        for key, inner in value.items():
            yield from references(inner, (*location, str(key)))
    elif isinstance(value, list):
        for i, inner in enumerate(value):
            yield from references(inner, (*location, i))


def items_of(step: Step) -> list[Any]:
    """The for_each items of a step ([None] without for_each)."""
    if step.for_each is None:
        return [None]
    if step.for_each.values is not None:
        return list(step.for_each.values)
    grid = step.for_each.grid or {}
    return [dict(zip(grid, combo, strict=True)) for combo in itertools.product(*grid.values())]


def _lookup(value: Any, path: list[str], what: str) -> Any:
    for part in path:
        if isinstance(value, dict) and part in value:
            value = value[part]
        elif isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        else:
            raise KeyError(f"{what} has no '{part}'")
    return value


def resolve(value: Any, context: dict[str, Any], var: str = "item") -> Any:
    """value with every reference replaced (context: step ids -> outcome dicts, 'world' ->
    world dict, var -> the current item)."""
    if isinstance(value, str):
        match = _REFERENCE.match(value)
        if not match:
            return value
        head, *rest = match.group(1).split(".")
        if head == var:
            item = context[var]
            if isinstance(item, dict) and not rest:
                return list(item.values())
            return _lookup(item, rest, f"${{{var}}}")
        if head not in context:
            raise KeyError(f"no step '{head}' has run")
        return _lookup(context[head], rest, f"${{{head}}}")
    if isinstance(value, dict):
        return {k: resolve(v, context, var) for k, v in value.items()}
    if isinstance(value, list):
        return [resolve(v, context, var) for v in value]
    return value


def _model_has(model: type[BaseModel], path: list[str]) -> str | None:
    """None if the dotted path exists in the model's fields, else the reason."""
    current: Any = model
    for k, part in enumerate(path):
        inner = _inner_model(current)
        if inner is None:
            if part.isdigit():
                continue
            return f"'{'.'.join(path[:k])}' has no field '{part}'"
        if part not in inner.model_fields:
            where = f"'{'.'.join(path[:k])}'" if k else "the outcome"
            return f"{where} has no field '{part}'; fields: {', '.join(inner.model_fields)}"
        current = inner.model_fields[part].annotation
    return None


# validation -----------------------------------------------------------------------------------


def validate(
    loaded: LoadedSequence,
    registry: RobotRegistry,
    robot_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> list[SequenceError]:
    """Every error of the sequence on the chosen robot (empty: it may run).

    extra: more names references may use (a sweep's ${point...}), with their values."""
    seq = loaded.sequence
    errors: list[SequenceError] = []
    robot: Robot | None = None
    name = robot_name or seq.robot
    if name is None:
        errors.append(
            loaded.error(
                ("robot",),
                f"no robot: give robot: in the file or --robot NAME; "
                f"available: {', '.join(registry.names)}",
            )
        )
    else:
        try:
            robot = registry.robot(name)
        except (UnknownNameError, PluginError) as exc:
            errors.append(loaded.error(("robot",), str(exc)))
    world = loaded.world()
    world_dict = {**world.model_dump(mode="json")}
    extra = dict(extra or {})
    library = SkillLibrary(world.skill_library)
    earlier: dict[str, int] = {}
    later = {s.id: i for i, s in enumerate(seq.steps) if s.id}
    for index, step in enumerate(seq.steps):
        label = loaded.step_label(index)
        at: Location = ("steps", index)
        if step.id in earlier:
            errors.append(
                loaded.error(
                    (*at, "id"),
                    f"id '{step.id}' is already step #{earlier[step.id] + 1}'s; ids must be unique",
                    label,
                )
            )
        try:
            behavior = registry.behaviors.get(step.behavior)
        except UnknownNameError as exc:
            errors.append(loaded.error((*at, "behavior"), str(exc), label))
            behavior = None
        var = step.for_each.var if step.for_each else None
        grid_axes = list(step.for_each.grid) if step.for_each and step.for_each.grid else None
        runtime_fields: set[str] = set()
        for location, path in references(step.input):
            where = (*at, "input", *location)
            head = path[0]
            if head == "<malformed>":
                errors.append(
                    loaded.error(
                        where, f"{path[1]!r} is not a reference: write ${{step.field}}", label
                    )
                )
            elif var is not None and head == var:
                if grid_axes is not None and len(path) > 1 and path[1] not in grid_axes:
                    errors.append(
                        loaded.error(
                            where,
                            f"the grid has no axis '{path[1]}'; axes: {', '.join(grid_axes)}",
                            label,
                        )
                    )
            elif head in extra:
                try:
                    _lookup(extra[head], path[1:], f"${{{head}}}")
                except KeyError as exc:
                    errors.append(loaded.error(where, str(exc.args[0]), label))
            elif head == "world":
                try:
                    _lookup(world_dict, path[1:], "world")
                except KeyError as exc:
                    objects = ", ".join(world.objects) or "(none)"
                    errors.append(loaded.error(where, f"{exc.args[0]} (objects: {objects})", label))
            elif head in earlier:
                try:
                    referenced = registry.behaviors.get(seq.steps[earlier[head]].behavior)
                    problem = _model_has(referenced.outcome_model, path[1:])
                except UnknownNameError:  # reported at that step already
                    problem = None
                if problem:
                    errors.append(
                        loaded.error(
                            where, f"${{{'.'.join(path)}}}: step '{head}': {problem}", label
                        )
                    )
                runtime_fields.add(str(location[0]))
            elif head in later:
                errors.append(
                    loaded.error(
                        where,
                        f"${{{'.'.join(path)}}} refers to step '{head}', which "
                        f"runs later (#{later[head] + 1}); a step can only use earlier "
                        "outcomes",
                        label,
                    )
                )
            else:
                known = ", ".join(earlier) or "(none yet)"
                hint = f", the for_each variable {var}" if var else ""
                errors.append(
                    loaded.error(
                        where,
                        f"${{{'.'.join(path)}}}: no earlier step '{head}' "
                        f"(earlier step ids: {known}; or world{hint})",
                        label,
                    )
                )
        if step.id:
            earlier[step.id] = index
        if behavior is None:
            continue
        errors.extend(
            _validate_inputs(
                loaded,
                index,
                label,
                step,
                behavior.input_model,
                world_dict,
                runtime_fields,
                library,
                robot,
                world,
                extra,
            )
        )
    return errors


def _validate_inputs(
    loaded: LoadedSequence,
    index: int,
    label: str,
    step: Step,
    model: type[BaseModel],
    world_dict: dict[str, Any],
    runtime_fields: set[str],
    library: SkillLibrary,
    robot: Robot | None,
    world: World,
    extra_context: dict[str, Any],
) -> list[SequenceError]:
    errors: list[SequenceError] = []
    seen: set[str] = set()
    var = step.for_each.var if step.for_each else "item"
    for n, item in enumerate(items_of(step)):
        context = {"world": world_dict, **extra_context, var: item}
        data = {k: v for k, v in step.input.items() if k not in runtime_fields}
        data = file_inputs_relative_to(loaded.path.parent, data)
        try:
            data = resolve(data, context, var)
        except KeyError as exc:
            errors.append(loaded.error(("steps", index, "input"), str(exc.args[0]), label))
            break
        suffix = f" (for_each item {n + 1}: {item!r})" if step.for_each else ""
        try:
            inputs = model.model_validate(data)
        except ValidationError as exc:
            for err in exc.errors(include_url=False):
                loc = tuple(err["loc"])
                if err["type"] == "missing" and loc and str(loc[0]) in runtime_fields:
                    continue
                e = _pydantic_error(
                    loaded, ("steps", index, "input", *loc), err, None, label, model
                )
                key = f"{e.field}:{e.message}"
                if key not in seen:
                    seen.add(key)
                    errors.append(e._replace(message=e.message + suffix))
            continue
        skill = getattr(inputs, "skill", None)
        if skill is not None and "skill" not in runtime_fields:
            try:
                library.load(skill)
            except (UnknownNameError, ConfigError) as exc:
                errors.append(loaded.error(("steps", index, "input", "skill"), str(exc), label))
        if (
            robot is not None
            and step.behavior == "reach"
            and "target_position" not in runtime_fields
        ):
            problem = _unreachable(robot, inputs)
            if problem:
                errors.append(
                    loaded.error(
                        ("steps", index, "input", "target_position"), problem + suffix, label
                    )
                )
    return errors


def _unreachable(robot: Robot, inputs: Any) -> str | None:
    """Why a literal reach target is out of the robot's reach, or None."""
    position = np.asarray(inputs.target_position, dtype=float) + np.asarray(inputs.target_offset)
    if isinstance(inputs.orientation, str):
        result = robot.ik.solve_position(robot.world_T_base.actInv(position), robot.home)
    else:
        target = pin.SE3(quaternion_xyzw_to_matrix(inputs.orientation), position)
        result = robot.ik.solve_pose(robot.to_base(target), robot.home)
    if result.success:
        return None
    x, y, z = position
    return (
        f"target ({x:+.4f}, {y:+.4f}, {z:+.4f}) m (world) is out of {robot.name}'s reach within "
        f"its joint limits; move it or choose another robot"
    )


def load_and_validate(
    path: Path,
    registry: RobotRegistry,
    robot_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> LoadedSequence:
    """load + validate; SequenceInvalid with every error when there is any."""
    loaded = load(path)
    errors = validate(loaded, registry, robot_name, extra)
    if errors:
        raise SequenceInvalid(errors)
    return loaded


__all__ = [
    "LoadedSequence",
    "SequenceError",
    "SequenceInvalid",
    "file_inputs_relative_to",
    "items_of",
    "load",
    "load_and_validate",
    "references",
    "resolve",
    "validate",
]
