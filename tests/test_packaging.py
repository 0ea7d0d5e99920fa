"""Packaging: the user's layout maps to robobasis.<folder>, and the public API is curated."""

from __future__ import annotations

import tomllib
from pathlib import Path

import robobasis

REPO = Path(__file__).resolve().parent.parent


def test_every_package_folder_is_listed_in_pyproject() -> None:
    """Each folder with an __init__.py under the mapped folders is a listed package."""
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text())
    mapping = pyproject["tool"]["setuptools"]["package-dir"]
    listed = set(pyproject["tool"]["setuptools"]["packages"])
    for package, folder in mapping.items():
        for init in (REPO / folder).rglob("__init__.py"):
            relative = init.parent.relative_to(REPO / folder)
            name = ".".join([package, *relative.parts]) if relative.parts else package
            assert name in listed, f"{name} ({init.parent}) missing from [tool.setuptools] packages"


def test_typed_marker_is_shipped() -> None:
    """py.typed is present so that type checkers use robobasis's annotations."""
    assert (Path(robobasis.__file__).parent / "py.typed").is_file()


def test_public_api_names_exist() -> None:
    """Every name in robobasis.__all__ is importable from robobasis."""
    for name in robobasis.__all__:
        assert hasattr(robobasis, name), name
