"""Configured robots: an adapter placed in the world, and the registry that builds them.

A `Robot` is what behaviors receive: its model (with the configured tool frame), its IK
solver, its base pose in the world and its home configuration, all checked when it is built.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from pydantic import ValidationError
from robobasis.core.errors import (
    ConfigError,
    ModelError,
    PluginError,
    RobobasisError,
    UnknownNameError,
)
from robobasis.core.execution.executor import Executor, KinematicExecutor, TrajectoryRefused
from robobasis.core.fileio.messages import format_validation_error
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.framework.behavior import Behaviors
from robobasis.core.framework.plugins import (
    ExecutorFactory,
    LoadedPlugins,
    PluginFailure,
    load_plugins,
)
from robobasis.core.kinematics.frames import FloatArray, se3
from robobasis.core.kinematics.ik import IKSolver
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.state import RobotState
from robobasis.schemas.plugins_config import PluginsConfig, RobotConfig

DEFAULT_CONFIG_NAME = "plugins.toml"


class Robot:
    """One configured robot. Built by `RobotRegistry.robot`; immutable."""

    def __init__(
        self,
        name: str,
        adapter: RobotAdapter,
        config: RobotConfig,
        executors: Mapping[str, ExecutorFactory] | None = None,
    ) -> None:
        self.name = name
        self.adapter = adapter
        self.config = config
        base_model = adapter.model()
        self.model: RobotModel = (
            base_model.with_tool_frame(config.tool_frame) if config.tool_frame else base_model
        )
        self.ik: IKSolver = adapter.make_ik_solver(self.model)
        factories: dict[str, ExecutorFactory] = (
            dict(executors) if executors is not None else {"kinematic": KinematicExecutor}
        )
        factories.update(adapter.executor_factories())
        self._executor_factories = factories
        if config.executor not in factories:
            raise UnknownNameError("executor", config.executor, factories)
        self.executor: Executor = factories[config.executor](self.model)
        """Runs this robot's trajectories; connect it with `connect`."""
        if hasattr(self.executor, "world_T_base"):  # a simulator places the robot in its world
            self.executor.world_T_base = se3(
                config.base_pose.position, config.base_pose.quaternion_xyzw
            )
        self.world_T_base: pin.SE3 = se3(
            config.base_pose.position, config.base_pose.quaternion_xyzw
        )
        home = adapter.home_configuration(self.model) if config.home is None else config.home
        self.home: FloatArray = self.model.joint_vector(home)
        if not self.model.within_limits(self.home):
            raise ModelError(
                f"robot '{name}': home configuration is outside the joint limits: "
                + "; ".join(self.model.limit_violations(self.home))
            )

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.model.dof

    def reconfigured(self, **changes: Any) -> Robot:
        """The same robot with configuration fields changed (executor, base_pose, ...), as a
        new, unconnected robot."""
        config = RobotConfig.model_validate({**self.config.model_dump(), **changes})
        return Robot(self.name, self.adapter, config, self._executor_factories)

    def connect(self, joints: ArrayLike | None = None) -> RobotState:
        """Connect the executor with the robot at `joints` (default: home)."""
        self.executor.connect(self.home if joints is None else joints)
        return self.state()

    def state(self) -> RobotState:
        """The executor's joints with their tool pose (ExecutorError before connect)."""
        return RobotState(self.model, self.world_T_base, self.executor.state().positions)

    def check_envelope(self, joints: ArrayLike) -> None:
        """Raise TrajectoryRefused if any configuration of a joint path puts the tool outside
        the configured workspace or inside a keep-out box (checked before any motion)."""
        cfg = self.config
        if cfg.workspace is None and not cfg.keep_out:
            return
        for k, q in enumerate(np.asarray(joints, dtype=float)):
            p = self.fk_world(q).translation.tolist()
            if cfg.workspace is not None and not cfg.workspace.contains(p):
                raise TrajectoryRefused(
                    f"waypoint {k} puts the tool at ({p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f}) m, "
                    f"outside {self.name}'s workspace {cfg.workspace.min}..{cfg.workspace.max}"
                )
            for box in cfg.keep_out:
                if box.contains(p):
                    label = f" '{box.name}'" if box.name else ""
                    raise TrajectoryRefused(
                        f"waypoint {k} puts the tool at ({p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f}) m, "
                        f"inside the keep-out box{label} {box.min}..{box.max}"
                    )

    def named_configuration(self, name: str) -> FloatArray:
        """'home' or another configuration the adapter names."""
        named = {"home": self.home, **self.adapter.named_configurations(self.model)}
        if name not in named:
            raise UnknownNameError("configuration", name, named)
        return np.array(named[name])

    def fk_world(self, q: ArrayLike) -> pin.SE3:
        """Tool pose in the world frame."""
        return self.world_T_base * self.model.fk(q)

    def to_base(self, world_pose: pin.SE3) -> pin.SE3:
        """A world-frame pose expressed in this robot's base frame."""
        return self.world_T_base.actInv(world_pose)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, adapter={self.adapter.name!r}, dof={self.dof})"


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


def load_config(path: Path | None) -> tuple[PluginsConfig, str, Path]:
    """plugins.toml at path; None means ./plugins.toml if present, else the embedded defaults.

    Returns the config, a label for messages, and the folder plugin files are relative to.
    """
    if path is None and Path(DEFAULT_CONFIG_NAME).is_file():
        path = Path(DEFAULT_CONFIG_NAME)
    if path is None:
        return load_embedded_config(), "embedded default plugins.toml", Path.cwd()
    if not path.is_file():
        raise ConfigError(f"{path}: no such file (pass an existing plugins.toml)")
    return _parse_config(path.read_text(), str(path)), str(path), path.resolve().parent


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
        plugins = load_plugins(config.plugins, base_dir=base_dir, entry_points=entry_points)
        return cls(config, plugins, label)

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
            robot = Robot(name, self.plugins.adapters[cfg.adapter], cfg, self.plugins.executors)
        except RobobasisError as exc:
            self.failures.append(PluginFailure(name, f"{self.label} robots.{name}", str(exc)))
            raise PluginError(f"robot '{name}' is not available: {exc}") from exc
        except Exception as exc:  # an adapter's own bug while building its model
            reason = f"{type(exc).__name__}: {exc}"
            self.failures.append(PluginFailure(name, f"adapter {cfg.adapter}", reason))
            raise PluginError(f"robot '{name}' is not available: {reason}") from exc
        self._robots[name] = robot
        return robot

    def available(self) -> list[Robot]:
        """Every robot that builds; the others are added to `failures`."""
        out = []
        for name in self.names:
            try:
                out.append(self.robot(name))
            except PluginError:
                continue
        return out
