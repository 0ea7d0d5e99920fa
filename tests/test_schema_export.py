"""The committed JSON Schema files match the models (`robobasis schema` output is current)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.tasks import schema_export

FOLDER = Path(__file__).resolve().parent.parent / "schemas" / "json"


def _docs(registry: RobotRegistry) -> dict[str, dict]:  # type: ignore[type-arg]
    return schema_export.documents([registry.behaviors.get(n) for n in registry.behaviors.names])


def test_committed_schemas_are_current(registry: RobotRegistry) -> None:
    """schemas/json/ holds exactly what `robobasis schema` writes; run it if this fails."""
    assert schema_export.stale(FOLDER, _docs(registry)) == []


def test_every_behavior_has_an_input_and_an_outcome_schema(registry: RobotRegistry) -> None:
    """Each registered behavior contributes two files, plus the file formats."""
    names = set(_docs(registry))
    for behavior in registry.behaviors.names:
        assert {f"{behavior}.input.schema.json", f"{behavior}.outcome.schema.json"} <= names
    assert {"plugins.schema.json", "dh_table.schema.json", "world.schema.json"} <= names


def test_schemas_carry_field_descriptions() -> None:
    """Field docstrings become descriptions, so editors show them."""
    reach = json.loads((FOLDER / "reach.input.schema.json").read_text())
    assert reach["properties"]["target_position"]["description"].startswith("Tool position")


def test_stale_detects_changes(tmp_path: Path, registry: RobotRegistry) -> None:
    """A missing, edited or extra file is reported."""
    docs = _docs(registry)
    schema_export.write(tmp_path, docs)
    assert schema_export.stale(tmp_path, docs) == []
    (tmp_path / "reach.input.schema.json").write_text("{}")
    (tmp_path / "old.schema.json").write_text("{}")
    assert schema_export.stale(tmp_path, docs) == ["old.schema.json", "reach.input.schema.json"]


def test_the_command_writes_under_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`robobasis schema` without --out writes ./schemas/json/ where it is run, never into
    the installed package."""
    from robobasis.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["schema"]) == 0
    assert (tmp_path / "schemas" / "json" / "sequence.schema.json").is_file()
