"""The base of every input, outcome and file format: frozen, unknown keys rejected, each
attribute's docstring its field's description, and the validator built on first use.

Why not pydantic's own `use_attribute_docstrings` and eager build: on Python < 3.13 pydantic
finds a class's source by walking the call stack and asking `inspect.getmodule` of every
frame, which resolves the path of every loaded module; with eager builds as well, importing
the schemas cost a CLI command 60-90 ms (a third of `robobasis fk`'s own time). Here each
module's source is parsed once, and a command validates only the models it uses.
"""

from __future__ import annotations

import ast
import functools
import inspect
import itertools
import sys
from typing import Any

from pydantic import BaseModel, ConfigDict


class StrictModel(BaseModel):
    """Frozen, `extra="forbid"`, attribute docstrings as descriptions, deferred build.

    A subclass adds its own settings with `model_config = ConfigDict(...)` (pydantic merges
    it with these)."""

    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        docs = attribute_docstrings(cls)
        described = False
        for name, field in cls.__pydantic_fields__.items():
            if field.description is None and name in docs:
                field.description = docs[name]
                described = True
        if described and cls.__pydantic_complete__:  # built already (defer_build turned off)
            cls.model_rebuild(force=True)


def attribute_docstrings(cls: type) -> dict[str, str]:
    """The string literal under each annotated attribute of cls's body, cleaned like a
    docstring, by attribute name (as pydantic's `use_attribute_docstrings` reads them).
    Empty for a class whose source is not a module's file (one made inside a function)."""
    module = sys.modules.get(cls.__module__)
    filename = getattr(module, "__file__", None)
    if not filename or "<locals>" in cls.__qualname__:
        return {}
    return _module_docstrings(filename).get(cls.__qualname__, {})


@functools.cache
def _module_docstrings(filename: str) -> dict[str, dict[str, str]]:
    """Each class of the module's source (by qualified name): its attribute docstrings."""
    try:
        with open(filename, encoding="utf-8") as source:
            tree = ast.parse(source.read(), filename)
    except (OSError, SyntaxError, UnicodeDecodeError):
        return {}
    found: dict[str, dict[str, str]] = {}

    def visit(body: list[ast.stmt], prefix: str) -> None:
        for node in body:
            if isinstance(node, ast.ClassDef):
                found[prefix + node.name] = _class_docstrings(node.body)
                visit(node.body, f"{prefix}{node.name}.")

    visit(tree.body, "")
    return found


def _class_docstrings(body: list[ast.stmt]) -> dict[str, str]:
    docs = {}
    for attribute, after in itertools.pairwise(body):
        if (
            isinstance(attribute, ast.AnnAssign)
            and isinstance(attribute.target, ast.Name)
            and isinstance(after, ast.Expr)
            and isinstance(after.value, ast.Constant)
            and isinstance(after.value.value, str)
        ):
            docs[attribute.target.id] = inspect.cleandoc(after.value.value)
    return docs


__all__ = ["StrictModel", "attribute_docstrings"]
