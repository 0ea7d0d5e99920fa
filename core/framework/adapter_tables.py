"""Adapters declared in plugins.toml's [adapters.NAME] tables: a robot from a URDF or a DH
table file, without writing Python. They register like a plugin's adapters, and pass the
same checks."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Callable
from pathlib import Path

from pydantic import ValidationError
from robobasis.core.errors import ConfigError
from robobasis.core.fileio.messages import format_validation_error
from robobasis.core.fileio.reading import read_text
from robobasis.core.framework.adapter import DHAdapter, RobotAdapter, UrdfAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.kinematics.robot_data import example_robot_urdf
from robobasis.schemas.dh import DHTable
from robobasis.schemas.plugins_config import ROBOT_DATA_PREFIX, AdapterTable


def adapter_from_table(name: str, table: AdapterTable, base_dir: Path) -> RobotAdapter:
    """The adapter a table declares; ConfigError naming the table for a DH file that does not
    read or validate (a URDF is read when the model is first built, and reported then)."""
    description = table.description or f"declared in plugins.toml [adapters.{name}]"
    if table.dh_table is not None:
        return DHAdapter(
            name,
            _read_dh_table(base_dir / table.dh_table),
            home=table.home,
            description=description,
        )
    urdf = table.urdf or ""
    assert table.base_frame is not None and table.tool_frame is not None  # the table's rule
    return UrdfAdapter(
        name,
        _urdf_locator(urdf, base_dir),
        table.base_frame,
        table.tool_frame,
        joints=table.joints,
        locked_values=table.locked_values,
        home=table.home,
        description=description,
        allowed_collisions=table.allowed_collisions,
        tool_offset=table.tool_offset,
        package_dirs=[base_dir / d for d in table.package_dirs] or None,
    )


def _urdf_locator(urdf: str, base_dir: Path) -> Path | Callable[[], Path]:
    if urdf.startswith(ROBOT_DATA_PREFIX):
        relative = urdf[len(ROBOT_DATA_PREFIX) :]
        return lambda: example_robot_urdf(relative)
    return base_dir / urdf


def _read_dh_table(path: Path) -> DHTable:
    import yaml  # here: a DH table file is rare, and PyYAML costs 15 ms to import
    from robobasis.core.fileio import yaml_safe

    text = read_text(path)
    try:
        if path.suffix == ".toml":
            data = tomllib.loads(text)
        elif path.suffix == ".json":
            data = json.loads(text)
        else:
            data = yaml_safe.load(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, yaml.YAMLError) as exc:
        raise ConfigError(f"{path}: not valid {path.suffix[1:].upper()}: {exc}") from exc
    try:
        return DHTable.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, str(path), DHTable)) from exc


class TableAdapters:
    """The [adapters] tables as a plugin: its robobasis_adapters hook returns them."""

    def __init__(self, adapters: list[RobotAdapter]) -> None:
        self.adapters = adapters

    @hookimpl
    def robobasis_adapters(self) -> list[RobotAdapter]:
        return list(self.adapters)
