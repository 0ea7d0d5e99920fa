"""plugins.toml: reading it from a path, from ./plugins.toml, or the embedded defaults."""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from pydantic import ValidationError
from robobasis.core.errors import ConfigError
from robobasis.core.fileio.messages import format_validation_error
from robobasis.core.fileio.reading import read_text
from robobasis.schemas.plugins_config import PluginsConfig

DEFAULT_CONFIG_NAME = "plugins.toml"


def _parse_config(text: str, label: str) -> PluginsConfig:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{label}: not valid TOML: {exc}") from exc
    try:
        return PluginsConfig.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, label, PluginsConfig)) from exc


def load_embedded_config() -> PluginsConfig:
    """The defaults shipped in the package (robobasis/default_plugins.toml)."""
    text = resources.files("robobasis").joinpath("default_plugins.toml").read_text()
    return _parse_config(text, "embedded default plugins.toml")


def config_path(path: Path | None) -> Path | None:
    """The plugins.toml a command reads: path, else ./plugins.toml if present, else None
    (the embedded defaults)."""
    if path is None and Path(DEFAULT_CONFIG_NAME).is_file():
        return Path(DEFAULT_CONFIG_NAME)
    return path


def load_config(path: Path | None) -> tuple[PluginsConfig, str, Path]:
    """plugins.toml at path; None means ./plugins.toml if present, else the embedded defaults.

    Returns the config, a label for messages, and the folder plugin files are relative to.
    """
    path = config_path(path)
    if path is None:
        return load_embedded_config(), "embedded default plugins.toml", Path.cwd()
    if not path.is_file():
        raise ConfigError(f"{path}: no such file (pass an existing plugins.toml)")
    return _parse_config(read_text(path), str(path)), str(path), path.resolve().parent
