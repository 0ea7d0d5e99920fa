"""Plugin discovery and loading, each plugin on its own.

Plugins come from the `robobasis.adapters` and `robobasis.behaviors` entry point groups
(the built-in robots and behaviors register there too) and from the modules and files named
in plugins.toml. pluggy's own
`load_setuptools_entrypoints` stops at the first plugin that fails to import; here every
plugin is imported, registered and asked for its adapters separately, and a failure is
recorded by name with the reason while the others load.

A plugin cannot take the tool down: its import runs under a deadline (a hung import is
reported and left behind in a daemon thread), `sys.exit` or KeyboardInterrupt at import is
reported instead of obeyed, and a name that robobasis itself provides (`ur5`, `kinematic`,
`reach`) stays the built-in one while the plugin's is rejected.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.metadata
import importlib.util
import sys
import threading
import traceback
from collections.abc import Callable
from functools import partial
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, NamedTuple, TypeVar

import pluggy
from robobasis.core.errors import RobobasisError
from robobasis.core.execution.executor import ExecutorFactory
from robobasis.core.framework import _builtin_executors, hookspecs
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.adapter_checks import registration_problems
from robobasis.core.framework.adapter_tables import TableAdapters, adapter_from_table
from robobasis.schemas.plugins_config import AdapterTable, PluginSources

if TYPE_CHECKING:  # imported when behaviors are collected: loading the robots needs none
    from robobasis.core.framework.behavior import Behavior

    DeferredBehaviors = Callable[[], tuple[dict[str, Behavior[Any, Any]], list["PluginFailure"]]]

ENTRY_POINT_GROUP = "robobasis.adapters"
BEHAVIOR_ENTRY_POINT_GROUP = "robobasis.behaviors"
ENTRY_POINT_GROUPS = (ENTRY_POINT_GROUP, BEHAVIOR_ENTRY_POINT_GROUP)
BUILTIN_EXECUTORS = "robobasis.core.executors"
BUILTIN_DISTRIBUTION = "robobasis"
"""Entry points of this distribution are robobasis's own plugins."""
_T = TypeVar("_T")


class PluginFailure(NamedTuple):
    """A plugin, or one of its adapters, that could not be loaded."""

    name: str
    """Plugin (entry point, module or file) or adapter name."""
    source: str
    """Where it came from, e.g. 'entry point robobasis.adapters:ur5 = pkg.mod'."""
    reason: str
    """What went wrong, with the exception's type and message."""


class LoadedPlugins(NamedTuple):
    """The outcome of loading: a plugin manager, what the plugins provide, and what failed."""

    manager: pluggy.PluginManager
    adapters: dict[str, RobotAdapter]
    behaviors: dict[str, Behavior[Any, Any]]
    executors: dict[str, ExecutorFactory]
    failures: list[PluginFailure]
    origins: dict[str, str] = {}  # noqa: RUF012 - a NamedTuple field's default, never mutated
    """Where each item came from, by "adapter:NAME", "behavior:NAME" or "executor:NAME"
    (e.g. 'plugins.toml file /work/cell/kr6.py'): plugins are Python code that robobasis
    imports, so `robobasis robots` says whose code each robot runs."""
    deferred_behaviors: DeferredBehaviors | None = None
    """Loaded with defer_behaviors: collects the behaviors (once; later calls return the
    same) and the failures that collecting them found; `behaviors` is then empty. None: they
    are in `behaviors`."""


def _describe(exc: BaseException) -> str:
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" ({Path(frame.filename).name}:{frame.lineno})" if frame else ""
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r}) at import{where}; robobasis did not exit"
    return f"{type(exc).__name__}: {exc}{where}"


class ImportDeadlineMissed(Exception):
    """A plugin's import did not finish within the deadline."""


def _within(deadline: float, load: Callable[[], _T]) -> _T:
    """load() in a daemon thread, waited for at most deadline seconds. A plugin that hangs
    at import stays behind, blocked where it is, and is never registered; anything it raises,
    SystemExit and KeyboardInterrupt included, is raised here as an ordinary error."""
    result: list[_T] = []
    error: list[BaseException] = []

    def run() -> None:
        try:
            result.append(load())
        except BaseException as exc:
            error.append(exc)

    thread = threading.Thread(target=run, name="robobasis-plugin-import", daemon=True)
    thread.start()
    thread.join(deadline)
    if thread.is_alive():
        raise ImportDeadlineMissed(
            f"the import did not finish within {deadline:g} s (is it waiting on a network, a "
            "device or a lock?); raise [plugins] import_deadline in plugins.toml if it is "
            "only slow"
        )
    if error:
        if isinstance(error[0], Exception):
            raise error[0]
        raise RuntimeError(_describe(error[0])) from error[0]
    return result[0]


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


def _validated_adapters(provided: object) -> tuple[list[RobotAdapter], list[str]]:
    if not isinstance(provided, list | tuple):
        return [], [
            "robobasis_adapters() must return a list of RobotAdapter, got "
            f"{type(provided).__name__}"
        ]
    good, problems = [], []
    for adapter in provided:
        if not isinstance(adapter, RobotAdapter):
            problems.append(
                f"robobasis_adapters() returned {type(adapter).__name__}, not a RobotAdapter"
            )
        else:  # the API version and the rest: registration_problems, when it is checked
            good.append(adapter)
    return good, problems


def _validated_behaviors(
    provided: object,
) -> tuple[list[Behavior[Any, Any]], list[str]]:
    from robobasis.core.framework.behavior import Behavior

    if not isinstance(provided, list | tuple):
        return [], [
            f"robobasis_behaviors() must return a list of Behavior, got {type(provided).__name__}"
        ]
    good, problems = [], []
    for behavior in provided:
        if isinstance(behavior, Behavior):
            good.append(behavior)
        else:
            problems.append(
                f"robobasis_behaviors() returned {type(behavior).__name__}, not a Behavior"
            )
    return good, problems


def _validated_executors(
    provided: object,
) -> tuple[list[tuple[str, ExecutorFactory]], list[str]]:
    if not isinstance(provided, dict):
        return [], [
            "robobasis_executors() must return a dict of name -> factory, got "
            f"{type(provided).__name__}"
        ]
    good, problems = [], []
    for name, factory in provided.items():
        if isinstance(name, str) and callable(factory):
            good.append((name, factory))
        else:
            problems.append(f"robobasis_executors() entry {name!r} is not a name and a callable")
    return good, problems


def _collect(
    hook: pluggy.HookCaller,
    validate: Callable[[object], tuple[list[Any], list[str]]],
    key: Callable[[Any], str],
    kind: str,
    sources: dict[str, str],
    failures: list[PluginFailure],
    builtin: set[str],
    origins: dict[str, str],
) -> dict[str, Any]:
    """Call each implementation of a hook on its own; keep what validates, record the rest.
    The built-in plugins are asked first, so their names are never taken by another."""
    found: dict[str, Any] = {}
    origin: dict[str, str] = {}
    owner: dict[str, str] = {}
    impls = sorted(hook.get_hookimpls(), key=lambda impl: impl.plugin_name not in builtin)
    for impl in impls:  # built-ins first, then in registration order
        plugin = impl.plugin_name
        source = sources.get(plugin, plugin)
        try:
            provided = impl.function()
        except (Exception, SystemExit) as exc:  # a plugin's bug must not take down the others
            failures.append(PluginFailure(plugin, source, f"{hook.name}() raised {_describe(exc)}"))
            continue
        items, problems = validate(provided)
        failures.extend(PluginFailure(plugin, source, p) for p in problems)
        for item in items:
            name = key(item)
            if name in found:
                taken = (
                    f"is built into robobasis ({origin[name]}) and stays the built-in; rename yours"
                    if owner[name] in builtin
                    else f"is already provided by {origin[name]}, which loaded first and keeps "
                    f"it (order: {LOAD_ORDER}); this one is ignored: rename it"
                )
                failures.append(PluginFailure(plugin, source, f"{kind} name '{name}' {taken}"))
                continue
            found[name], origin[name], owner[name] = item, source, plugin
            origins[f"{kind}:{name}"] = source
    return found


def adapter_check_failure(name: str, adapter: RobotAdapter) -> PluginFailure | None:
    """The registration checks of one adapter (they build its model): None when it passes."""
    problems = registration_problems(adapter)
    return PluginFailure(name, "adapter check", "; ".join(problems)) if problems else None


def _checked(
    adapters: dict[str, RobotAdapter], failures: list[PluginFailure]
) -> dict[str, RobotAdapter]:
    """Adapters that pass the registration-time checks; the others become failures."""
    kept = {}
    for name, adapter in adapters.items():
        failure = adapter_check_failure(name, adapter)
        if failure is not None:
            failures.append(failure)
        else:
            kept[name] = adapter
    return kept


LOAD_ORDER = "entry points, then plugins.toml modules, files and [adapters] tables"
"""Which plugin keeps a name two of them provide: the one loaded first, in this order."""


def _hook_name_problems(plugin: object) -> list[str]:
    """Functions that look like robobasis hooks but will never be called: a name with the
    hooks' prefix that is no hook (a misspelling), or a hook without @hookimpl."""
    hooks = sorted(n for n in dir(hookspecs) if n.startswith(f"{hookspecs.PROJECT}_"))
    problems = []
    for attribute in sorted(dir(plugin)):
        if not attribute.startswith(f"{hookspecs.PROJECT}_"):
            continue
        function = getattr(plugin, attribute, None)
        if not callable(function):
            continue
        if attribute not in hooks:
            close = difflib.get_close_matches(attribute, hooks, n=1)
            hint = f"did you mean {close[0]}? " if close else ""
            problems.append(
                f"{attribute} is not a robobasis hook, so it is never called ({hint}hooks: "
                f"{', '.join(hooks)})"
            )
        elif not hasattr(function, f"{hookspecs.PROJECT}_impl"):
            problems.append(
                f"{attribute} is not marked @hookimpl (from robobasis import hookimpl), so it "
                "is never called"
            )
    return problems


class _Loader:
    """Registers plugins from each kind of source, each on its own: a failure is recorded by
    name with the reason, and the others still load."""

    def __init__(self) -> None:
        self.manager = new_plugin_manager()
        self.failures: list[PluginFailure] = []
        self.sources: dict[str, str] = {}
        """Plugin name -> where it came from, for messages."""
        self.builtin: set[str] = set()
        """Names of robobasis's own plugins."""
        self.origins: dict[str, str] = {}
        self.deadline = PluginSources().import_deadline
        self._behaviors: tuple[dict[str, Behavior[Any, Any]], list[PluginFailure]] | None = None

    def register(self, plugin: object, name: str, source: str) -> None:
        if name not in self.builtin:
            for problem in _hook_name_problems(plugin):
                self.fail(name, source, problem)
        try:
            self.manager.register(plugin, name=name)
            self.sources[name] = source
        except Exception as exc:
            self.fail(name, source, f"registration failed: {_describe(exc)}")

    def fail(self, name: str, source: str, reason: str) -> None:
        self.failures.append(PluginFailure(name, source, reason))

    def entry_points(self, disabled: list[str]) -> None:
        found = importlib.metadata.entry_points()  # one scan of the installed distributions
        names: dict[int, str] = {}  # by distribution: reading a name parses its metadata
        for group in ENTRY_POINT_GROUPS:
            for ep in found.select(group=group):
                if ep.name in disabled or self.manager.has_plugin(ep.name):
                    continue
                source = f"entry point {group}:{ep.name} = {ep.value}"
                try:
                    plugin = _within(self.deadline, ep.load)
                except Exception as exc:
                    self.fail(ep.name, source, f"import failed: {_describe(exc)}")
                    continue
                if ep.dist is not None:
                    if id(ep.dist) not in names:  # not setdefault: it would parse every time
                        names[id(ep.dist)] = ep.dist.name
                    if names[id(ep.dist)] == BUILTIN_DISTRIBUTION:
                        self.builtin.add(ep.name)
                self.register(plugin, ep.name, source)

    def modules(self, names: list[str], base_dir: Path | None) -> None:
        """Import each module; a module next to plugins.toml is found first (its folder goes
        to the front of sys.path, as pytest does with a test's rootdir)."""
        if names and base_dir is not None and str(base_dir) not in sys.path:
            sys.path.insert(0, str(base_dir))
        for module_name in names:
            source = f"plugins.toml module {module_name}"
            try:
                module = _within(self.deadline, partial(importlib.import_module, module_name))
            except Exception as exc:
                self.fail(module_name, source, f"import failed: {_describe(exc)}")
                continue
            self.register(module, module_name, source)

    def files(self, files: list[str], base_dir: Path) -> None:
        for file in files:
            path = base_dir / file
            source = f"plugins.toml file {path}"
            if not path.is_file():
                self.fail(file, source, f"file not found: {path}")
                continue
            try:
                module = _within(self.deadline, partial(_import_file, path))
            except Exception as exc:
                self.fail(file, source, f"import failed: {_describe(exc)}")
                continue
            self.register(module, f"file:{path}", source)

    def tables(self, tables: dict[str, AdapterTable], base_dir: Path, label: str) -> None:
        """The [adapters] tables, as one plugin; a table that cannot build fails by name."""
        adapters = []
        for name, table in tables.items():
            try:
                adapters.append(adapter_from_table(name, table, base_dir))
            except RobobasisError as exc:
                self.fail(name, f"{label} [adapters.{name}]", str(exc))
        if adapters:
            self.register(TableAdapters(adapters), "adapters", f"{label} [adapters]")

    def behaviors(self) -> tuple[dict[str, Behavior[Any, Any]], list[PluginFailure]]:
        """The behaviors the plugins provide, collected on the first call, and the failures
        collecting them added to `failures`."""
        if self._behaviors is None:
            before = len(self.failures)
            behaviors = _collect(
                self.manager.hook.robobasis_behaviors,
                _validated_behaviors,
                lambda b: b.name,
                "behavior",
                self.sources,
                self.failures,
                self.builtin,
                self.origins,
            )
            self._behaviors = behaviors, self.failures[before:]
        return self._behaviors

    def provided(self, check_adapters: bool = True, defer_behaviors: bool = False) -> LoadedPlugins:
        """What the registered plugins provide, each hook implementation called on its own;
        without check_adapters the adapters are returned unchecked (their models unbuilt),
        with defer_behaviors the behaviors are left to `deferred_behaviors`."""
        hook = self.manager.hook
        found = _collect(
            hook.robobasis_adapters,
            _validated_adapters,
            lambda a: a.name,
            "adapter",
            self.sources,
            self.failures,
            self.builtin,
            self.origins,
        )
        adapters = _checked(found, self.failures) if check_adapters else found
        behaviors: dict[str, Behavior[Any, Any]] = {} if defer_behaviors else self.behaviors()[0]
        executors = _collect(
            hook.robobasis_executors,
            _validated_executors,
            lambda e: e[0],
            "executor",
            self.sources,
            self.failures,
            self.builtin,
            self.origins,
        )
        return LoadedPlugins(
            self.manager,
            adapters,
            behaviors,
            dict(executors.values()),
            self.failures,
            self.origins,
            self.behaviors if defer_behaviors else None,
        )


def load_plugins(
    sources: PluginSources | None = None,
    *,
    base_dir: Path | None = None,
    entry_points: bool = True,
    extra: list[object] | None = None,
    adapter_tables: dict[str, AdapterTable] | None = None,
    label: str = "plugins.toml",
    check_adapters: bool = True,
    defer_behaviors: bool = False,
) -> LoadedPlugins:
    """Load every plugin; failures are collected, never raised.

    sources: the [plugins] table of plugins.toml; files (and modules first) are found
    relative to base_dir. adapter_tables: its [adapters] tables. extra: plugin objects
    (modules, instances) to register directly, e.g. in tests. When two plugins provide one
    name, the first loaded keeps it (LOAD_ORDER). check_adapters=False leaves the
    registration checks (which build every adapter's model) to the caller: RobotRegistry
    runs them for the robots a command uses, so that a question about one robot does not
    build the others. defer_behaviors=True leaves collecting the behaviors (which imports
    them) to `deferred_behaviors()`, for the same reason.
    """
    sources = sources or PluginSources()
    loader = _Loader()
    loader.deadline = sources.import_deadline
    loader.register(_builtin_executors, BUILTIN_EXECUTORS, "robobasis (built in)")
    loader.builtin.add(BUILTIN_EXECUTORS)
    if entry_points:
        loader.entry_points(sources.disable)
    loader.modules(sources.modules, base_dir)
    loader.files(sources.files, base_dir or Path.cwd())
    loader.tables(adapter_tables or {}, base_dir or Path.cwd(), label)
    for i, plugin in enumerate(extra or []):
        loader.register(plugin, getattr(plugin, "__name__", f"extra_{i}"), "registered directly")
    return loader.provided(check_adapters, defer_behaviors)
