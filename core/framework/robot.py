"""A configured robot: an adapter placed in the world.

A `Robot` is what behaviors receive: its model (with the configured tool frame), its IK
solver, its base pose in the world and its home configuration, all checked when it is built.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.errors import ConfigError, PluginError, UnknownNameError
from robobasis.core.execution.errors import TrajectoryRefused
from robobasis.core.execution.executor import (
    Executor,
    ExecutorContext,
    ExecutorFactory,
    KinematicExecutor,
)
from robobasis.core.framework.adapter import RobotAdapter
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.frames import FloatArray, se3
from robobasis.core.kinematics.ik import IKSolver
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.state import RobotState
from robobasis.schemas.plugins_config import RobotConfig


def _kinematic(model: RobotModel, context: ExecutorContext) -> Executor:
    return KinematicExecutor(model, **context.options)


def _build_executor(
    name: str,
    config: RobotConfig,
    factory: ExecutorFactory,
    model: RobotModel,
    world_T_base: pin.SE3,
) -> Executor:
    """The configured executor; a factory that refuses its options or returns something
    else than an Executor is a configuration error naming the robot and the executor."""
    context = ExecutorContext(world_T_base, dict(config.executor_options))
    where = f"robot '{name}': executor '{config.executor}'"
    try:
        executor = factory(model, context)
    except TypeError as exc:  # an unknown or ill-typed option, or a factory of another shape
        if config.executor_options:
            raise ConfigError(
                f"{where}: {exc}; check robots.{name}.executor_options in plugins.toml"
            ) from exc
        raise PluginError(
            f"{where}: {exc}; an executor factory is called as factory(model, context)"
        ) from exc
    if not isinstance(executor, Executor):
        raise PluginError(
            f"{where}: the factory returned {type(executor).__name__}, not an Executor"
        )
    return executor


class Robot:
    """One configured robot. Built by `RobotRegistry.robot`; its model, limits and home are
    read-only, and `reconfigured` gives a changed copy."""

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
            dict(executors) if executors is not None else {"kinematic": _kinematic}
        )
        factories.update(adapter.executor_factories())
        self._executor_factories = factories
        if config.executor not in factories:
            raise UnknownNameError("executor", config.executor, factories)
        self.world_T_base: pin.SE3 = se3(
            config.base_pose.position, config.base_pose.quaternion_xyzw
        )
        self.executor: Executor = _build_executor(
            name, config, factories[config.executor], self.model, self.world_T_base
        )
        """Runs this robot's trajectories; connect it with `connect`."""
        home = adapter.home_configuration(self.model) if config.home is None else config.home
        self.home: FloatArray = np.array(self.model.joint_vector(home))
        self.home.flags.writeable = False  # shared by every behavior that sends it home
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
