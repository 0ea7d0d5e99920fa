"""Plugin discovery and loading, each plugin on its own.

Plugins come from the `robobasis.adapters` entry point group (the built-in robots register
there too) and from the modules and files named in plugins.toml. pluggy's own
`load_setuptools_entrypoints` stops at the first plugin that fails to import; here every
plugin is imported, registered and asked for its adapters separately, and a failure is
recorded by name with the reason while the others load.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import sys
import traceback
from pathlib import Path
from types import ModuleType
from typing import NamedTuple

import pluggy
from robobasis.schemas.plugins_config import PluginSources

from . import hookspecs
from .adapter import ADAPTER_API_VERSION, RobotAdapter

ENTRY_POINT_GROUP = "robobasis.adapters"


class PluginFailure(NamedTuple):
    """A plugin, or one of its adapters, that could not be loaded."""

    name: str
    """Plugin (entry point, module or file) or adapter name."""
    source: str
    """Where it came from, e.g. 'entry point robobasis.adapters:ur5 = pkg.mod'."""
    reason: str
    """What went wrong, with the exception's type and message."""


class LoadedPlugins(NamedTuple):
    """The outcome of loading: a plugin manager, the adapters, and what failed."""

    manager: pluggy.PluginManager
    adapters: dict[str, RobotAdapter]
    failures: list[PluginFailure]


def _describe(exc: BaseException) -> str:
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" ({Path(frame.filename).name}:{frame.lineno})" if frame else ""
    return f"{type(exc).__name__}: {exc}{where}"


def _import_file(path: Path) -> ModuleType:
    module_name = f"robobasis_plugin_{path.stem}"
    spec = importlib.util.spec_from_file_location(module_name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot import {path} as a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[module_name]
        raise
    return module


def new_plugin_manager() -> pluggy.PluginManager:
    """A plugin manager with robobasis's hook specifications."""
    manager = pluggy.PluginManager(hookspecs.PROJECT)
    manager.add_hookspecs(hookspecs)
    return manager


def _collect_adapters(
    manager: pluggy.PluginManager, sources: dict[str, str], failures: list[PluginFailure]
) -> dict[str, RobotAdapter]:
    adapters: dict[str, RobotAdapter] = {}
    origin: dict[str, str] = {}
    for impl in manager.hook.robobasis_adapters.get_hookimpls():  # in registration order
        plugin = impl.plugin_name
        source = sources.get(plugin, plugin)
        try:
            provided = impl.function()
        except Exception as exc:  # a plugin's bug must not take down the others
            failures.append(
                PluginFailure(plugin, source, f"robobasis_adapters() raised {_describe(exc)}")
            )
            continue
        if not isinstance(provided, list | tuple):
            failures.append(
                PluginFailure(
                    plugin,
                    source,
                    f"robobasis_adapters() must return a list of "
                    f"RobotAdapter, got {type(provided).__name__}",
                )
            )
            continue
        for adapter in provided:
            if not isinstance(adapter, RobotAdapter):
                failures.append(
                    PluginFailure(
                        plugin,
                        source,
                        f"robobasis_adapters() returned "
                        f"{type(adapter).__name__}, not a RobotAdapter",
                    )
                )
            elif adapter.api_version != ADAPTER_API_VERSION:
                failures.append(
                    PluginFailure(
                        adapter.name,
                        source,
                        f"adapter API version "
                        f"{adapter.api_version}; this robobasis supports "
                        f"{ADAPTER_API_VERSION}",
                    )
                )
            elif adapter.name in adapters:
                failures.append(
                    PluginFailure(
                        adapter.name,
                        source,
                        f"adapter name '{adapter.name}' is "
                        f"already provided by {origin[adapter.name]}; rename one",
                    )
                )
            else:
                adapters[adapter.name] = adapter
                origin[adapter.name] = source
    return adapters


def load_plugins(
    sources: PluginSources | None = None,
    *,
    base_dir: Path | None = None,
    entry_points: bool = True,
    extra: list[object] | None = None,
) -> LoadedPlugins:
    """Load every plugin; failures are collected, never raised.

    sources: the [plugins] table of plugins.toml; files are relative to base_dir.
    extra: plugin objects (modules, instances) to register directly, e.g. in tests.
    """
    sources = sources or PluginSources()
    manager = new_plugin_manager()
    failures: list[PluginFailure] = []
    where: dict[str, str] = {}

    def register(plugin: object, name: str, source: str) -> None:
        try:
            manager.register(plugin, name=name)
            where[name] = source
        except Exception as exc:
            failures.append(PluginFailure(name, source, f"registration failed: {_describe(exc)}"))

    if entry_points:
        for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
            if ep.name in sources.disable or manager.has_plugin(ep.name):
                continue
            source = f"entry point {ENTRY_POINT_GROUP}:{ep.name} = {ep.value}"
            try:
                plugin = ep.load()
            except Exception as exc:
                failures.append(PluginFailure(ep.name, source, f"import failed: {_describe(exc)}"))
                continue
            register(plugin, ep.name, source)
    for module_name in sources.modules:
        source = f"plugins.toml module {module_name}"
        try:
            module = importlib.import_module(module_name)
        except Exception as exc:
            failures.append(PluginFailure(module_name, source, f"import failed: {_describe(exc)}"))
            continue
        register(module, module_name, source)
    for file in sources.files:
        path = (base_dir or Path.cwd()) / file
        source = f"plugins.toml file {path}"
        if not path.is_file():
            failures.append(PluginFailure(file, source, f"file not found: {path}"))
            continue
        try:
            module = _import_file(path)
        except Exception as exc:
            failures.append(PluginFailure(file, source, f"import failed: {_describe(exc)}"))
            continue
        register(module, f"file:{path}", source)
    for i, plugin in enumerate(extra or []):
        register(plugin, getattr(plugin, "__name__", f"extra_{i}"), "registered directly")
    adapters = _collect_adapters(manager, where, failures)
    return LoadedPlugins(manager, adapters, failures)
