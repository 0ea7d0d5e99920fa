"""The registry: the robots of one configuration, built on first use, and its behaviors."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from robobasis.core.errors import PluginError, RobobasisError, UnknownNameError
from robobasis.core.execution.executor import Executor, ExecutorContext
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.config import load_config
from robobasis.core.framework.plugins import (
    LoadedPlugins,
    PluginFailure,
    adapter_check_failure,
    load_plugins,
)
from robobasis.core.framework.robot import Robot
from robobasis.schemas.plugins_config import PluginsConfig, RobotConfig

if TYPE_CHECKING:
    from robobasis.core.framework.behaviors_registry import Behaviors


class RobotRegistry:
    """The robots of one configuration, built on first use.

    Failures of plugins (import, hook, validation) and of robots (model building) are
    collected in `failures`; asking for a failed robot raises with its reason. `load` leaves
    each adapter's registration checks (which build its model: the HP3JC's from its DH table
    through a URDF) until a robot of it is first built: a command about the UR5 builds the
    UR5 only. `available()` builds every robot, so every failure is then in `failures`.
    """

    def __init__(
        self,
        config: PluginsConfig,
        plugins: LoadedPlugins,
        label: str = "plugins.toml",
        *,
        unchecked: Iterable[str] = (),
    ) -> None:
        """unchecked: adapters of plugins whose registration checks have not run yet."""
        self.config = config
        self.plugins = plugins
        self.label = label
        self._unchecked = set(unchecked)
        self.failures: list[PluginFailure] = list(plugins.failures)
        self._robots: dict[str, Robot] = {}
        self._behaviors: Behaviors | None = None
        self._robot_configs: dict[str, RobotConfig] = dict(config.robots) or {
            name: RobotConfig(adapter=name) for name in plugins.adapters
        }
        for name, cfg in self._robot_configs.items():
            if cfg.adapter not in plugins.adapters:
                self.failures.append(
                    PluginFailure(
                        name,
                        f"{label} robots.{name}",
                        str(UnknownNameError("adapter", cfg.adapter, plugins.adapters)),
                    )
                )

    @classmethod
    def load(
        cls,
        config_path: Path | None = None,
        *,
        entry_points: bool = True,
        executor: str | None = None,
    ) -> RobotRegistry:
        """Read the configuration and load the plugins it names.

        executor: run every configured robot on this executor instead (e.g. "pybullet").
        """
        config, label, base_dir = load_config(config_path)
        if executor is not None:
            robots = config.robots or {}
            config = config.model_copy(
                update={
                    "robots": {
                        name: cfg.model_copy(update={"executor": executor})
                        for name, cfg in robots.items()
                    }
                }
            )
        plugins = load_plugins(
            config.plugins,
            base_dir=base_dir,
            entry_points=entry_points,
            adapter_tables=config.adapters,
            label=label,
            check_adapters=False,
            defer_behaviors=True,
        )
        return cls(config, plugins, label, unchecked=plugins.adapters)

    @property
    def behaviors(self) -> Behaviors:
        """The registered behaviors (built-in and from plugins), collected on first use (a
        command about robots alone imports none); collecting failures are added then."""
        if self._behaviors is None:
            from robobasis.core.framework.behaviors_registry import Behaviors

            behaviors = self.plugins.behaviors
            if self.plugins.deferred_behaviors is not None:
                behaviors, failures = self.plugins.deferred_behaviors()
                self.failures.extend(failures)
            self._behaviors = Behaviors(behaviors, self.plugins.manager)
        return self._behaviors

    @property
    def unconfigured(self) -> list[str]:
        """Adapters that loaded but no [robots] table uses: invisible until one is added
        (those whose checks failed, once run, are in failures instead)."""
        used = {cfg.adapter for cfg in self._robot_configs.values()}
        checked_out = {f.name for f in self.failures if f.source == "adapter check"}
        return sorted(n for n in self.plugins.adapters if n not in used | checked_out)

    @property
    def names(self) -> list[str]:
        """Configured robot names, including those that failed to build."""
        return sorted(self._robot_configs)

    def robot(self, name: str) -> Robot:
        """The robot called name; raises UnknownNameError or PluginError with the reason."""
        if name in self._robots:
            return self._robots[name]
        cfg = self._robot_configs.get(name)
        if cfg is None:
            raise UnknownNameError("robot", name, self._robot_configs)
        self._check(cfg.adapter)
        failed = [f for f in self.failures if f.name == name or f.name == cfg.adapter]
        if failed:
            raise PluginError(f"robot '{name}' is not available: {failed[0].reason}")
        try:
            robot = Robot(
                name,
                self.plugins.adapters[cfg.adapter],
                cfg,
                self.plugins.executors,
                neighbours=lambda: self._others(name),
            )
        except RobobasisError as exc:
            self.failures.append(PluginFailure(name, f"{self.label} robots.{name}", str(exc)))
            raise PluginError(f"robot '{name}' is not available: {exc}") from exc
        except Exception as exc:  # an adapter's own bug while building its model
            reason = f"{type(exc).__name__}: {exc}"
            self.failures.append(PluginFailure(name, f"adapter {cfg.adapter}", reason))
            raise PluginError(f"robot '{name}' is not available: {reason}") from exc
        self._robots[name] = robot
        return robot

    def adapter(self, name: str) -> RobotAdapter:
        """The adapter called name, its registration checks passed (run now if they have
        not run yet); PluginError with the problems if they fail."""
        self._check(name)
        failed = [f for f in self.failures if f.name == name]
        if failed:
            raise PluginError(f"adapter '{name}' did not load: {failed[0].reason}")
        if name not in self.plugins.adapters:
            raise UnknownNameError("adapter", name, self.plugins.adapters)
        return self.plugins.adapters[name]

    def _check(self, adapter: str) -> None:
        """Run the adapter's registration checks if they are pending; a failure is added."""
        if adapter in self._unchecked:
            self._unchecked.discard(adapter)
            failure = adapter_check_failure(adapter, self.plugins.adapters[adapter])
            if failure is not None:
                self.failures.append(failure)

    def _others(self, name: str) -> list[Robot]:
        """The configured robots other than name that build: they share the world."""
        others = []
        for other in self.names:
            if other == name:
                continue
            try:
                others.append(self.robot(other))
            except PluginError:  # reported in failures; a robot that cannot build is absent
                continue
        return others

    def check_executors(self) -> None:
        """Build each registered executor once, for the first robot that builds, and add a
        failure for a factory that returns something else than an Executor (found now, not
        when a robot first uses it). A factory that needs options it is not given here is
        not judged."""
        robots = self.available()
        if not robots:
            return
        robot = robots[0]
        context = ExecutorContext(robot.world_T_base, {})
        for name, factory in self.plugins.executors.items():
            try:
                built = factory(robot.model, context)
            except Exception:
                continue
            if not isinstance(built, Executor):
                self.failures.append(
                    PluginFailure(
                        name,
                        f"executor factory {getattr(factory, '__qualname__', repr(factory))}",
                        f"returned {type(built).__name__}, not an Executor (derive from "
                        "robobasis.Executor)",
                    )
                )

    def available(self) -> list[Robot]:
        """Every robot that builds; the others are added to `failures`, and so is every
        adapter that fails its checks (configured or not) and every behavior plugin that
        fails."""
        self.behaviors  # noqa: B018 - collected for their failures
        for adapter in sorted(self._unchecked):
            self._check(adapter)
        out = []
        for name in self.names:
            try:
                out.append(self.robot(name))
            except PluginError:
                continue
        return out
