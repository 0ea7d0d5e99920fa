"""References in task files: ${STEP.FIELD...}, ${world...} and ${VAR...}, found, resolved, and
typed against the schemas they come from and go to.

A reference is a whole value (a field, or one element of a list); ${STEP.FIELD...} is a field
of an earlier step's outcome, ${world.objects.NAME.FIELD...} a field of a world object, and
${VAR...} the current for_each item (VAR is `item` unless the step names another).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterator
from typing import Any

from pydantic import BaseModel
from robobasis.core.tasks.errors import UnresolvedReference

REFERENCE = re.compile(r"^\$\{\s*([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*)\s*\}$")
Location = tuple[str | int, ...]
MALFORMED = "<malformed>"
"""The head of the path references() yields for a string with ${ that is no reference."""


def references(value: Any, location: Location = ()) -> Iterator[tuple[Location, list[str]]]:
    """(location within the value, reference path) of every ${...} in it."""
    if isinstance(value, str):
        match = REFERENCE.match(value)
        if match:
            yield location, match.group(1).split(".")
        elif "${" in value:
            yield location, [MALFORMED, value]
    elif isinstance(value, dict):
        for key, inner in value.items():
            yield from references(inner, (*location, str(key)))
    elif isinstance(value, list):
        for i, inner in enumerate(value):
            yield from references(inner, (*location, i))


def lookup(value: Any, path: list[str], what: str) -> Any:
    """The value at a dotted path (UnresolvedReference names the first missing part)."""
    for part in path:
        if isinstance(value, dict) and part in value:
            value = value[part]
        elif isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        else:
            raise UnresolvedReference(f"{what} has no '{part}'")
    return value


def resolve(value: Any, context: dict[str, Any], var: str = "item") -> Any:
    """value with every reference replaced (context: step ids -> outcome dicts, 'world' ->
    world dict, var -> the current item)."""
    if isinstance(value, str):
        match = REFERENCE.match(value)
        if not match:
            return value
        head, *rest = match.group(1).split(".")
        if head == var:
            item = context[var]
            if isinstance(item, dict) and not rest:
                return list(item.values())
            return lookup(item, rest, f"${{{var}}}")
        if head not in context:
            raise UnresolvedReference(f"no step '{head}' has run")
        return lookup(context[head], rest, f"${{{head}}}")
    if isinstance(value, dict):
        return {k: resolve(v, context, var) for k, v in value.items()}
    if isinstance(value, list):
        return [resolve(v, context, var) for v in value]
    return value


# types ----------------------------------------------------------------------------------------

ANY = "anything"


def schema_at(
    model: type[BaseModel], path: list[str | int]
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The JSON Schema (and its $defs) of the value at path in model; UnresolvedReference names the
    first part the model does not have, with the fields it has. Both are the model's own,
    shared by every call: read them, do not change them."""
    root = _serialization_schema(model)
    defs = root.get("$defs", {})
    schema: dict[str, Any] = root
    for k, part in enumerate(path):
        options = _options(schema, defs)
        found = None
        for option in options:
            found = _child(option, part)
            if found is not None:
                break
        if found is None:
            where = f"'{'.'.join(str(p) for p in path[:k])}'" if k else "the outcome"
            fields = sorted({f for o in options for f in o.get("properties", {})})
            listed = f"; fields: {', '.join(fields)}" if fields else ""
            raise UnresolvedReference(f"{where} has no field '{part}'{listed}")
        schema = found
    return schema, defs


@functools.cache
def _serialization_schema(model: type[BaseModel]) -> dict[str, Any]:
    """The model's JSON Schema (serialization mode), made once: pydantic builds it anew at
    every call, and the main job's 85 steps asked for their 114 references' in 0.41 s of a
    0.52 s validation."""
    return model.model_json_schema(mode="serialization")


def _options(schema: dict[str, Any], defs: dict[str, Any]) -> list[dict[str, Any]]:
    """The alternatives a schema allows, $refs followed, null left out."""
    if "$ref" in schema:
        return _options(defs[schema["$ref"].rsplit("/", 1)[-1]], defs)
    for key in ("anyOf", "oneOf"):
        if key in schema:
            return [o for alt in schema[key] for o in _options(alt, defs)]
    if schema.get("type") == "null":
        return []
    return [schema]


def _child(schema: dict[str, Any], part: str | int) -> dict[str, Any] | None:
    if "properties" in schema and isinstance(part, str) and part in schema["properties"]:
        return dict(schema["properties"][part])
    index = int(part) if isinstance(part, int) or str(part).isdigit() else None
    if index is None:
        if isinstance(schema.get("additionalProperties"), dict):
            return dict(schema["additionalProperties"])
        return None
    prefix = schema.get("prefixItems")
    if prefix is not None:
        return dict(prefix[index]) if index < len(prefix) else None
    if isinstance(schema.get("items"), dict):
        return dict(schema["items"])
    return None


def kinds(schema: dict[str, Any], defs: dict[str, Any]) -> set[str]:
    """What a schema's values look like, in words: 'a number', '3 values', 'a list', ..."""
    out = set()
    options = _options(schema, defs)
    if not options and schema.get("type") != "null":
        return {ANY}
    for option in options:
        kind = option.get("type")
        if kind is None and "enum" in option:
            kind = "string"
        if kind in ("number", "integer"):
            out.add("a number")
        elif kind == "string":
            out.add("a string")
        elif kind == "boolean":
            out.add("true or false")
        elif kind == "object":
            out.add("a mapping")
        elif kind == "array":
            prefix = option.get("prefixItems")
            out.add(f"{len(prefix)} values" if prefix is not None else "a list")
        else:
            out.add(ANY)
    return out


def mismatch(given: set[str], expected: set[str]) -> str | None:
    """Why a value of the given kinds cannot go where the expected kinds go, or None."""
    if ANY in given or ANY in expected:
        return None
    fits = {g for g in given if g in expected or (g.endswith(" values") and "a list" in expected)}
    if fits:
        return None
    return f"it gives {' or '.join(sorted(given))} where {' or '.join(sorted(expected))} goes"


__all__ = [
    "MALFORMED",
    "REFERENCE",
    "Location",
    "kinds",
    "lookup",
    "mismatch",
    "references",
    "resolve",
    "schema_at",
]
