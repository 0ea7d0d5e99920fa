"""Sequence files (task files): parsing the YAML with every node's line and column, the
structure checked against the schema, and the helpers the validator and the runner share.

Validation against the robot and the behaviors is in `robobasis.core.tasks.validation`.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any, NamedTuple

import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails
from robobasis.core.errors import RobobasisError
from robobasis.core.fileio import yaml_safe
from robobasis.core.fileio.messages import describe_error, readable_errors
from robobasis.core.fileio.reading import read_text
from robobasis.core.tasks.errors import SequenceInvalid, SequenceProblem
from robobasis.core.tasks.references import REFERENCE, Location
from robobasis.schemas.sequence import SequenceFile, Step
from robobasis.schemas.world import World


class LoadedSequence(NamedTuple):
    """A parsed sequence file, with the place of every node for messages."""

    path: Path
    sequence: SequenceFile
    marks: dict[Location, tuple[int, int]]
    """Line and column (1-based) of every node of the file, by its location."""

    def where(self, location: Location) -> tuple[int, int]:
        """The position of location, or of its nearest enclosing node."""
        for n in range(len(location), -1, -1):
            if location[:n] in self.marks:
                return self.marks[location[:n]]
        return (1, 1)

    def problem(self, location: Location, message: str, step: str | None = None) -> SequenceProblem:
        line, column = self.where(location)
        field = (
            ".".join(str(p) for p in location[2:])
            if location[:1] == ("steps",)
            else ".".join(str(p) for p in location)
        )
        return SequenceProblem(str(self.path), line, column, step, field, message)

    def step_label(self, index: int) -> str:
        step = self.sequence.steps[index]
        return step.id or f"#{index + 1} ({step.behavior})"

    def with_skill_library(self, folder: Path) -> LoadedSequence:
        """The same file with its world's skill library in folder (absolute)."""
        world = self.sequence.world.model_copy(update={"skill_library": str(folder.absolute())})
        return self._replace(sequence=self.sequence.model_copy(update={"world": world}))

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
            is_file = isinstance(key, str) and key.endswith("_file")  # YAML keys may be bools
            if is_file and isinstance(inner, str) and not REFERENCE.match(inner):
                path = Path(inner)
                out[key] = str(path if path.is_absolute() else folder / path)
            else:
                out[key] = file_inputs_relative_to(folder, inner)
        return out
    if isinstance(value, list):
        return [file_inputs_relative_to(folder, v) for v in value]
    return value


def _parse(text: str) -> tuple[yaml.Node | None, Any]:
    """The node tree (for line numbers) and the data it holds, from one safe, bounded parse
    that refuses duplicate keys."""
    return yaml_safe.parse(text)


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
    try:
        text = read_text(path)
    except RobobasisError as exc:  # missing, a folder, unreadable, not UTF-8, too large
        why = str(exc).removeprefix(f"{path}: ")
        raise SequenceInvalid([SequenceProblem(label, 1, 1, None, "", why)]) from None
    try:
        node, data = _parse(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = getattr(exc, "problem", None) or str(exc)
        raise SequenceInvalid(
            [SequenceProblem(label, line, column, None, "", f"not valid YAML: {problem}")]
        ) from exc
    if not isinstance(data, dict):
        raise SequenceInvalid(
            [SequenceProblem(label, 1, 1, None, "", "a sequence file is a mapping with steps:")]
        )
    marks = _marks(node) if node is not None else {}
    try:
        sequence = SequenceFile.model_validate(data)
    except ValidationError as exc:
        partial = LoadedSequence(path, SequenceFile.model_construct(steps=[]), marks)
        raise SequenceInvalid(
            [
                pydantic_problem(partial, tuple(err["loc"]), err, data)
                for err in readable_errors(exc)
            ]
        ) from exc
    return LoadedSequence(path, sequence, marks)


def pydantic_problem(
    loaded: LoadedSequence,
    loc: Location,
    err: ErrorDetails,
    data: Any,
    step: str | None = None,
    model: type[BaseModel] = SequenceFile,
) -> SequenceProblem:
    """A pydantic error at loc as a problem with its line, column and step."""
    message = describe_error(err, model, noun="field", echo_lists=False)
    if step is None and len(loc) >= 2 and loc[0] == "steps" and isinstance(loc[1], int):
        steps = data.get("steps") if isinstance(data, dict) else None
        if isinstance(steps, list) and loc[1] < len(steps) and isinstance(steps[loc[1]], dict):
            step = str(steps[loc[1]].get("id") or f"#{loc[1] + 1}")
    return loaded.problem(loc, message, step)


def items_of(step: Step) -> list[Any]:
    """The for_each items of a step ([None] without for_each)."""
    if step.for_each is None:
        return [None]
    if step.for_each.values is not None:
        return list(step.for_each.values)
    grid = step.for_each.grid or {}
    return [dict(zip(grid, combo, strict=True)) for combo in itertools.product(*grid.values())]


__all__ = ["LoadedSequence", "file_inputs_relative_to", "items_of", "load", "pydantic_problem"]
