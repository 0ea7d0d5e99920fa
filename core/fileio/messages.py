"""Turning pydantic's ValidationError into messages that name the place and the fix."""

from __future__ import annotations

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
    shown = f" (got {value!r})" if value is not None and not isinstance(value, hidden) else ""
    return f"{err['msg']}{shown}"


def describe_validation_error(exc: ValidationError, model: type[BaseModel]) -> str:
    """The errors of one input as 'field: what is wrong' items joined by '; '."""
    return "; ".join(
        f"{'.'.join(str(p) for p in err['loc']) or '(input)'}: "
        + describe_error(err, model, noun="field", echo_lists=False)
        for err in exc.errors(include_url=False)
    )


def format_validation_error(exc: ValidationError, source: str, model: type[BaseModel]) -> str:
    """One line per error: `source: dotted.key: what is wrong (got VALUE); fix`."""
    lines = []
    for err in exc.errors(include_url=False):
        key = ".".join(str(p) for p in err["loc"]) or "(top level)"
        lines.append(f"{source}: {key}: {describe_error(err, model)}")
    return "\n".join(lines)
