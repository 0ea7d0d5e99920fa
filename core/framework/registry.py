"""The registry: the robots of one configuration, built on first use, and its behaviors."""

from __future__ import annotations

from pathlib import Path

from robobasis.core.errors import PluginError, RobobasisError, UnknownNameError
from robobasis.core.execution.executor import Executor, ExecutorContext
from robobasis.core.framework.behaviors_registry import Behaviors
from robobasis.core.framework.config import load_config
from robobasis.core.framework.plugins import LoadedPlugins, PluginFailure, load_plugins
from robobasis.core.framework.robot import Robot
from robobasis.schemas.plugins_config import PluginsConfig, RobotConfig


class RobotRegistry:
    """The robots of one configuration, built on first use.

    Failures of plugins (import, hook, validation) and of robots (model building) are
    collected in `failures`; asking for a failed robot raises with its reason.
    """

    def __init__(
        self, config: PluginsConfig, plugins: LoadedPlugins, label: str = "plugins.toml"
    ) -> None:
        self.config = config
        self.plugins = plugins
        self.label = label
        self.failures: list[PluginFailure] = list(plugins.failures)
        self._robots: dict[str, Robot] = {}
        self.behaviors = Behaviors(plugins.behaviors, plugins.manager)
        """The registered behaviors (built-in and from plugins)."""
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
        )
        return cls(config, plugins, label)

    @property
    def unconfigured(self) -> list[str]:
        """Adapters that loaded but no [robots] table uses: invisible until one is added."""
        used = {cfg.adapter for cfg in self._robot_configs.values()}
        return sorted(name for name in self.plugins.adapters if name not in used)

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
        """Every robot that builds; the others are added to `failures`."""
        out = []
        for name in self.names:
            try:
                out.append(self.robot(name))
            except PluginError:
                continue
        return out
