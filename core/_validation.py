"""Turning pydantic's ValidationError into messages that name the place and the fix."""

from __future__ import annotations

from typing import Any, get_args, get_origin

from pydantic import BaseModel, ValidationError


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


def format_validation_error(exc: ValidationError, source: str, model: type[BaseModel]) -> str:
    """One line per error: `source: dotted.key: what is wrong (got VALUE); fix`."""
    lines = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        key = ".".join(str(p) for p in loc) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            valid = _fields_at(model, loc[:-1])
            hint = f"; valid keys: {', '.join(valid)}" if valid else ""
            lines.append(f"{source}: {key}: unknown key{hint}")
            continue
        if err["type"] == "missing":
            lines.append(f"{source}: {key}: required key is missing")
            continue
        value = err.get("input")
        shown = f" (got {value!r})" if value is not None and not isinstance(value, dict) else ""
        lines.append(f"{source}: {key}: {msg}{shown}")
    return "\n".join(lines)
