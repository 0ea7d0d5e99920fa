"""Task-file references typed against the schemas of the outcomes they read."""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import BaseModel
from robobasis.core.tasks.errors import UnresolvedReference
from robobasis.core.tasks.references import kinds, schema_at


class _Inner(BaseModel):
    position: tuple[float, float, float]
    label: str


class _Outcome(BaseModel):
    found: _Inner | None = None
    count: int = 0


def test_a_field_path_resolves_to_its_schema() -> None:
    """A path through an optional nested model reaches the field's schema: three numbers, a
    string, a number."""
    assert kinds(*schema_at(_Outcome, ["found", "position"])) == {"3 values"}
    assert kinds(*schema_at(_Outcome, ["found", "label"])) == {"a string"}
    assert kinds(*schema_at(_Outcome, ["count"])) == {"a number"}


def test_a_missing_field_is_named_with_the_fields_there() -> None:
    """A misspelt field is an error naming where it was looked for and what is there."""
    with pytest.raises(UnresolvedReference, match="'found' has no field 'lable'; fields: label"):
        schema_at(_Outcome, ["found", "lable"])


def test_a_models_schema_is_built_once_for_every_reference(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Many references into one model build its JSON Schema once (pydantic builds it anew
    at every call: most of a long task file's validation time)."""

    class Counted(BaseModel):
        value: float = 0.0
        name: str = ""

    built = []
    original = Counted.model_json_schema.__func__  # type: ignore[attr-defined]

    def counting(cls: type[BaseModel], *args: Any, **kwargs: Any) -> dict[str, Any]:
        built.append(cls)
        return original(cls, *args, **kwargs)  # type: ignore[no-any-return]

    monkeypatch.setattr(Counted, "model_json_schema", classmethod(counting))
    for _ in range(5):
        assert kinds(*schema_at(Counted, ["value"])) == {"a number"}
        assert kinds(*schema_at(Counted, ["name"])) == {"a string"}
    assert built == [Counted]
