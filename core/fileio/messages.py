"""Turning pydantic's ValidationError into messages that name the place and the fix."""

from __future__ import annotations

import re
from typing import Any, get_args, get_origin

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails


def _fields_at(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str] | None:
    """Field names of the model reached by following loc (None if it cannot be followed)."""
    annotation: Any = model
    skip_key = False
    for part in loc:
        if skip_key or isinstance(part, int):  # a dict key or a list index
            skip_key = False
            continue
        current = _inner_model(annotation)
        field = current.model_fields.get(str(part)) if current is not None else None
        if field is None:
            return None
        annotation = field.annotation
        skip_key = _is_dict(annotation)
    current = _inner_model(annotation)
    return list(current.model_fields) if current is not None else None


def _is_dict(annotation: Any) -> bool:
    if get_origin(annotation) is dict:
        return True
    return any(get_origin(arg) is dict for arg in get_args(annotation))


def _inner_model(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        inner = _inner_model(arg)
        if inner is not None:
            return inner
    return None


_WORDS = {
    "_unit_quaternion": "a unit quaternion [x, y, z, w]",
    "_unit_vector": "a unit vector [x, y, z]",
    "_finite": "a finite number",
}
_TYPE_WORDS = {
    "str": "a text",
    "int": "a whole number",
    "float": "a number",
    "bool": "true or false",
    "none": "null",
    "list": "a list",
    "tuple": "a list",
    "dict": "a mapping",
}
_PYDANTIC_PREFIX = re.compile(r"^(Value error|Assertion failed), ")
"""What pydantic puts before a validator's own message."""
_MODEL = re.compile(r"^[A-Z][A-Za-z0-9]*$")
"""A union member that is a model: pydantic tags it with the class name ('Retry'); taken
as a tag only next to another member's tag, so a key like 'Cube' stays a key."""
_TAG = re.compile(r"^(literal|function-\w+|tuple|list|dict|set|str|int|float|bool|none)(\[.*\])?$")


def _tag_words(tag: str) -> str:
    """A union member's tag (pydantic's 'literal[...]', 'function-after[_unit_quaternion(),
    ...]') in words."""
    if tag.startswith("literal["):
        return "one of: " + ", ".join(re.findall(r"'([^']*)'", tag))
    for function, words in _WORDS.items():
        if tag.startswith("function-") and f"[{function}(" in tag:
            return words
    if _MODEL.match(tag):
        return f"a {tag} mapping"
    return _TYPE_WORDS.get(tag.split("[", 1)[0], tag)


def _is_tag(part: Any) -> bool:
    return isinstance(part, str) and _TAG.match(part) is not None


def _inner_reason(err: ErrorDetails, depth: int) -> str:
    """A member's error in words, as describe_error says any error: 'retry: Input should be
    ... (got 0)' for one inside a model member, the validator's own message for a value
    error."""
    inside = ".".join(str(p) for p in err["loc"][depth:])
    words = describe_error(err, BaseModel, noun="field", echo_lists=False)
    return f"{inside}: {words}" if inside else words


def readable_errors(exc: ValidationError) -> list[ErrorDetails]:
    """exc's errors with each union's per-member errors merged into one, in words: 'expected
    a unit quaternion [x, y, z, w] or one of: keep, free', and the most telling member's
    reason (a validator's, rather than a type mismatch). Other errors are unchanged."""
    merged: list[ErrorDetails] = []
    unions: dict[tuple[Any, ...], list[tuple[str, ErrorDetails]]] = {}
    errors = exc.errors(include_url=False)
    tagged = {tuple(e["loc"][:i]) for e in errors for i, p in enumerate(e["loc"]) if _is_tag(p)}
    for err in errors:
        loc = tuple(err["loc"])
        at = next(
            (
                i
                for i, p in enumerate(loc)
                if _is_tag(p) or (isinstance(p, str) and _MODEL.match(p) and loc[:i] in tagged)
            ),
            None,
        )
        if at is None:
            merged.append(err)
            continue
        prefix = loc[:at]
        if prefix not in unions:
            unions[prefix] = []
            merged.append({**err, "loc": prefix, "type": "union"})  # filled in below
        unions[prefix].append((str(loc[at]), err))
    for i, err in enumerate(merged):
        if err["type"] != "union" or tuple(err["loc"]) not in unions:
            continue
        members = unions.pop(tuple(err["loc"]))
        words = list(dict.fromkeys(_tag_words(tag) for tag, _ in members))
        words.sort(key=lambda w: w.startswith("one of"))  # the named choices read best last
        depth = len(err["loc"]) + 1  # an error inside a member (a model's field) tells most
        reasons = [e for _, e in members if e["type"] == "value_error"] or [
            e for _, e in members if len(e["loc"]) > depth
        ]
        reason = _inner_reason(reasons[0], depth) if reasons else ""
        message = "expected " + " or ".join(words) + (f": {reason}" if reason else "")
        merged[i] = {**err, "msg": message, "input": None if reasons else err.get("input")}
    return merged


def _shown(value: Any) -> str:
    """A value for a message: long numbers to 9 significant digits."""
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, int) and abs(value) >= 10**12:
        return f"{value:.9g}"
    if isinstance(value, str) and len(value) > 80:
        return repr(value[:77] + "...")
    return repr(value)


def describe_error(
    err: ErrorDetails, model: type[BaseModel], noun: str = "key", echo_lists: bool = True
) -> str:
    """What is wrong at the error's place and the fix: the valid {noun}s, or the value given.

    noun is what the file calls its entries (TOML keys, sequence fields); echo_lists=False
    keeps long list values (inline point clouds, grids) out of the message.
    """
    if err["type"] == "extra_forbidden":
        valid = _fields_at(model, tuple(err["loc"])[:-1])
        return f"unknown {noun}" + (f"; valid {noun}s: {', '.join(valid)}" if valid else "")
    if err["type"] == "missing":
        return f"required {noun} is missing"
    value = err.get("input")
    hidden = (dict,) if echo_lists else (dict, list)
    message = _PYDANTIC_PREFIX.sub("", err["msg"])
    if value is None or "got " in message:  # a validator's message that says it already
        shown = ""
    elif isinstance(value, hidden) and err["type"] == "value_error":
        shown = ""  # a validator of the whole value said what is wrong with it
    elif isinstance(value, hidden):  # too long to echo: say what it was
        shown = f" (got a mapping of {len(value)})" if isinstance(value, dict) else ""
        shown = shown or f" (got a list of {len(value)})"
    else:
        shown = f" (got {_shown(value)})"
    return f"{message}{shown}"


def describe_validation_error(exc: ValidationError, model: type[BaseModel]) -> str:
    """The errors of one input as 'field: what is wrong' items joined by '; '."""
    return "; ".join(
        f"{'.'.join(str(p) for p in err['loc']) or '(input)'}: "
        + describe_error(err, model, noun="field", echo_lists=False)
        for err in readable_errors(exc)
    )


def format_validation_error(exc: ValidationError, source: str, model: type[BaseModel]) -> str:
    """One line per error: `source: dotted.key: what is wrong (got VALUE); fix`."""
    lines = []
    for err in readable_errors(exc):
        key = ".".join(str(p) for p in err["loc"]) or "(top level)"
        lines.append(f"{source}: {key}: {describe_error(err, model)}")
    return "\n".join(lines)
