"""JSON Schema files of every input, outcome and file format, for editors and other tools.

`robobasis schema` writes them to schemas/json/; `robobasis schema --check` (and a test)
fails when the committed files differ from what the models give.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import BaseModel
from robobasis.core.framework.behavior import Behavior
from robobasis.core.tasks.typed_schema import typed, without_null_defaults
from robobasis.schemas.dh import DHTable
from robobasis.schemas.plugins_config import PluginsConfig
from robobasis.schemas.sequence import SequenceFile
from robobasis.schemas.skill import SkillFile
from robobasis.schemas.sweep import SweepSpec
from robobasis.schemas.world import World

DEFAULT_FOLDER = Path("schemas") / "json"
"""Where `robobasis schema` writes without --out: relative to the working directory (in the
repository root, the committed schemas), never into the installed package."""


def documents(behaviors: Iterable[Behavior[Any, Any]]) -> dict[str, dict[str, Any]]:
    """File name -> JSON Schema, for the file formats and each behavior's input and outcome;
    the sequence and sweep files' steps typed per behavior (typed_schema)."""
    behaviors = list(behaviors)
    models: dict[str, tuple[type[BaseModel], str]] = {
        "plugins.schema.json": (PluginsConfig, "validation"),
        "dh_table.schema.json": (DHTable, "validation"),
        "world.schema.json": (World, "validation"),
        "skill.schema.json": (SkillFile, "validation"),
        "sequence.schema.json": (SequenceFile, "validation"),
        "sweep.schema.json": (SweepSpec, "validation"),
    }
    resolved = (
        " This is the input as the behavior receives it, references resolved: task files and "
        "sweeps are checked with sequence.schema.json and sweep.schema.json, whose steps take "
        "this input with references allowed."
    )
    for behavior in behaviors:
        models[f"{behavior.name}.input.schema.json"] = (behavior.input_model, "validation")
        models[f"{behavior.name}.outcome.schema.json"] = (behavior.outcome_model, "serialization")
    typed_calls = {"sequence.schema.json": ["Step"], "sweep.schema.json": ["", "BehaviorCall"]}
    out = {}
    for name, (model, mode) in sorted(models.items()):
        schema = model.model_json_schema(mode=mode)  # type: ignore[arg-type]
        if name in typed_calls:
            schema = typed(schema, behaviors, typed_calls[name])
        schema = without_null_defaults(schema)
        if name.endswith(".input.schema.json"):
            schema["description"] = schema.get("description", "") + resolved
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema["$id"] = f"https://robobasis.dev/schemas/{name}"
        out[name] = schema
    return out


def render(schema: dict[str, Any]) -> str:
    """Stable text of one schema (sorted keys, trailing newline)."""
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


def stale(folder: Path, docs: dict[str, dict[str, Any]]) -> list[str]:
    """File names that are missing, different, or no longer produced."""
    out = [
        name
        for name, schema in docs.items()
        if not (folder / name).is_file() or (folder / name).read_text() != render(schema)
    ]
    if folder.is_dir():
        out += [p.name for p in folder.glob("*.schema.json") if p.name not in docs]
    return sorted(out)


def write(folder: Path, docs: dict[str, dict[str, Any]]) -> list[str]:
    """Write every schema, remove ones no longer produced; returns the names changed."""
    changed = stale(folder, docs)
    folder.mkdir(parents=True, exist_ok=True)
    for name, schema in docs.items():
        (folder / name).write_text(render(schema))
    for path in folder.glob("*.schema.json"):
        if path.name not in docs:
            path.unlink()
    return changed
