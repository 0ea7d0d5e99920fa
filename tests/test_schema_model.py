"""StrictModel: frozen, unknown keys refused, attribute docstrings as descriptions (the same
as pydantic's own `use_attribute_docstrings`), the validator built on first use."""

from __future__ import annotations

import importlib.util
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from pydantic import BaseModel, ValidationError
from robobasis.schemas._model import StrictModel, attribute_docstrings
from robobasis.schemas.pose import Pose

MODULE = '''
from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from robobasis.schemas._model import StrictModel


def body_of(base):
    """Not a model: a function between the classes, with its own annotated names."""
    inner: int = 1
    """not a field's docstring"""
    return inner


class Joint(StrictModel):
    """A joint."""

    name: str
    """The joint's name,
        indented on its second line."""
    lower: float = -1.0
    upper: float = 1.0
    """Upper limit (rad)."""
    speed: float = Field(2.0, description="given explicitly")
    """The docstring loses to an explicit description."""

    class Inner(StrictModel):
        depth: int = 0
        """Nested class's field."""


class Chain(Joint):
    """Inherits every Joint field, adds one."""

    model_config = ConfigDict(title="A chain", defer_build=False)

    links: list[Joint] = []
    """The links, in order."""


class Twin(BaseModel):
    """A joint."""

    model_config = ConfigDict(frozen=True, extra="forbid", use_attribute_docstrings=True)

    name: str
    """The joint's name,
        indented on its second line."""
    lower: float = -1.0
    upper: float = 1.0
    """Upper limit (rad)."""
    speed: float = Field(2.0, description="given explicitly")
    """The docstring loses to an explicit description."""
'''


@pytest.fixture(scope="module")
def module(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ModuleType]:
    path = Path(tmp_path_factory.mktemp("models")) / "strict_models.py"
    path.write_text(textwrap.dedent(MODULE))
    spec = importlib.util.spec_from_file_location("strict_models", path)
    assert spec is not None and spec.loader is not None
    loaded = importlib.util.module_from_spec(spec)
    sys.modules["strict_models"] = loaded
    spec.loader.exec_module(loaded)
    yield loaded
    del sys.modules["strict_models"]


def _properties(model: type[BaseModel]) -> dict[str, Any]:
    return dict(model.model_json_schema()["properties"])


def test_descriptions_equal_pydantics_attribute_docstrings(module: ModuleType) -> None:
    """Each field's description is what pydantic's use_attribute_docstrings gives the twin."""
    assert _properties(module.Joint) == _properties(module.Twin)
    assert module.Joint.model_fields["name"].description == (
        "The joint's name,\nindented on its second line."
    )
    assert module.Joint.model_fields["lower"].description is None


def test_an_explicit_description_wins(module: ModuleType) -> None:
    """Field(description=...) is kept over the docstring under it."""
    assert module.Joint.model_fields["speed"].description == "given explicitly"


def test_nested_and_inherited_fields_are_described(module: ModuleType) -> None:
    """A nested class reads its own body; a subclass keeps its parent's descriptions."""
    assert module.Joint.Inner.model_fields["depth"].description == "Nested class's field."
    chain = _properties(module.Chain)
    assert chain["upper"]["description"] == "Upper limit (rad)."
    assert chain["links"]["description"] == "The links, in order."


def test_a_model_built_at_once_is_described_too(module: ModuleType) -> None:
    """A subclass that turns defer_build off is rebuilt with its descriptions."""
    assert module.Chain.__pydantic_complete__
    assert module.Chain.model_json_schema()["title"] == "A chain"
    assert "links" in attribute_docstrings(module.Chain)


def test_a_function_s_names_are_not_docstrings(module: ModuleType) -> None:
    """Annotated names inside functions are no class's attributes."""
    assert "inner" not in attribute_docstrings(module.Joint)


def test_the_validator_is_built_on_first_use(module: ModuleType) -> None:
    """Importing a model does not build it; the first validation does."""
    fresh: type[StrictModel] = type("Fresh", (module.Joint,), {"__module__": module.__name__})
    assert not fresh.__pydantic_complete__
    assert fresh.model_validate({"name": "a"}).model_dump()["upper"] == 1.0
    assert fresh.__pydantic_complete__


def test_models_are_frozen_and_refuse_unknown_keys() -> None:
    """An unknown key is an error naming it; assigning a field is refused."""
    with pytest.raises(ValidationError, match="positon"):
        Pose.model_validate({"positon": [0, 0, 0]})
    pose = Pose()
    with pytest.raises(ValidationError, match="frozen"):
        pose.position = (1.0, 0.0, 0.0)  # type: ignore[misc]


def test_a_class_made_in_a_function_has_no_docstrings() -> None:
    """Without a module-level source there is nothing to read, and no error."""

    class Local(StrictModel):
        x: int = 0
        """Not readable from the module's source."""

    assert attribute_docstrings(Local) == {}
    assert Local(x=2).x == 2


def test_every_schema_model_is_a_strict_model() -> None:
    """Every model in robobasis.schemas derives from StrictModel (frozen, extra keys
    refused, described, built on first use)."""
    import importlib
    import inspect
    import pkgutil

    import robobasis.schemas as schemas

    models = [
        obj
        for info in pkgutil.iter_modules(schemas.__path__)
        for obj in vars(importlib.import_module(f"robobasis.schemas.{info.name}")).values()
        if inspect.isclass(obj)
        and issubclass(obj, BaseModel)
        and obj.__module__.startswith("robobasis.schemas.")
    ]
    assert len(models) > 40
    assert [m.__qualname__ for m in models if not issubclass(m, StrictModel)] == []
    assert all(
        m.model_config.get("frozen") and m.model_config.get("extra") == "forbid" for m in models
    )
