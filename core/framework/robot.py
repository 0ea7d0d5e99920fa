"""A configured robot: an adapter placed in the world.

A `Robot` is what behaviors receive: its model (with the configured tool frame), its IK
solver, its base pose in the world and its home configuration, all checked when it is built.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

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
from robobasis.core.planning.collision import (
    CollisionChecker,
    cached_self_pairs,
    densified,
    spacing,
)
from robobasis.core.planning.geometry import RobotGeometry, geometry_of
from robobasis.core.planning.obstacles import (
    floor,
    robot_obstacles,
    support_height,
    world_obstacles,
)
from robobasis.schemas.plugins_config import RobotConfig
from robobasis.schemas.world import EMPTY_WORLD, World

if TYPE_CHECKING:  # the simulated cell is imported where a scene is used (robot.py is on
    # every command's path, a scene only on a simulated task's)
    from robobasis.core.framework.cell import SimulatedCell
    from robobasis.schemas.scene import Scene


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


PARK = "park"
"""The named configuration a robot rests at while idle (see `Robot.resting`)."""


class Robot:
    """One configured robot. Built by `RobotRegistry.robot`; its model, limits and home are
    read-only, and `reconfigured` gives a changed copy."""

    def __init__(
        self,
        name: str,
        adapter: RobotAdapter,
        config: RobotConfig,
        executors: Mapping[str, ExecutorFactory] | None = None,
        neighbours: Callable[[], list[Robot]] | None = None,
    ) -> None:
        """neighbours: the other robots of the shared world (the registry's), whose shapes
        where they stand are obstacles to this robot's motions; None: it stands alone."""
        self.name = name
        self._neighbours = neighbours
        self._checker: tuple[World, tuple[object, ...], CollisionChecker] | None = None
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
        self.executor.max_duration = config.max_trajectory_duration
        self.executor.max_duration_setting = (
            f"robots.{name}.max_trajectory_duration in plugins.toml"
        )
        home = adapter.home_configuration(self.model) if config.home is None else config.home
        self.home: FloatArray = np.array(self.model.joint_vector(home))
        self.home.flags.writeable = False  # shared by every behavior that sends it home
        if not self.model.within_limits(self.home):
            raise ModelError(
                f"robot '{name}': home configuration is outside the joint limits: "
                + "; ".join(self.model.limit_violations(self.home))
            )
        if config.collision.allowed:  # a misspelt link is a configuration error, found now
            self._configured_pairs(self.collision_geometry)
        self.scene: Scene | None = None
        """The simulated scene around the robot (`in_scene`); None: none."""
        self._cell: SimulatedCell | None = None

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.model.dof

    def reconfigured(self, **changes: Any) -> Robot:
        """The same robot with configuration fields changed (executor, base_pose, ...), as a
        new, unconnected robot in the same world (the same neighbours)."""
        config = RobotConfig.model_validate({**self.config.model_dump(), **changes})
        return Robot(self.name, self.adapter, config, self._executor_factories, self._neighbours)

    def sharing(self, neighbours: Callable[[], list[Robot]]) -> None:
        """Stand among these robots from now on (a task file's robots see each other as the
        file sets them up, not the registry's robots they were copied from)."""
        self._neighbours = neighbours
        self._checker = None

    def in_scene(self, scene: Scene) -> Robot:
        """The same robot, unconnected, with the scene built in its simulation at connect
        (`cell`); it needs an executor with a simulation (pybullet)."""
        from robobasis.core.execution.pybullet_executor import PybulletExecutor

        if not isinstance(self.executor, PybulletExecutor):
            raise ConfigError(
                f"robot '{self.name}': a simulated scene needs the pybullet executor, and this "
                f"robot runs on '{self.config.executor}'; give it executor: pybullet (a task "
                "file's robots: section, or plugins.toml)"
            )
        robot = self.reconfigured()
        robot.scene = scene
        return robot

    @property
    def cell(self) -> SimulatedCell | None:
        """The scene in this robot's simulation while it is connected; None without a scene
        or a connection. A new simulation (after a fault) gets the scene as it started."""
        from robobasis.core.execution.pybullet_executor import PybulletExecutor
        from robobasis.core.framework.cell import SimulatedCell

        executor = self.executor
        if (
            self.scene is None
            or not executor.connected
            or not isinstance(executor, PybulletExecutor)
        ):
            return None
        if self._cell is None or self._cell.simulation is not executor.simulation:
            self._cell = SimulatedCell(executor, self.scene)
        return self._cell

    @property
    def built_cell(self) -> SimulatedCell | None:
        """The cell if a behavior has built it in the current simulation, else None (what an
        observer reads: building it would add the scene's bodies to the simulation)."""
        from robobasis.core.execution.pybullet_executor import PybulletExecutor

        executor = self.executor
        if self._cell is None or not isinstance(executor, PybulletExecutor):
            return None
        return self._cell if self._cell.simulation is executor.simulation else None

    # collision -------------------------------------------------------------------------------

    @property
    def collision_geometry(self) -> RobotGeometry:
        """This robot's collision shapes (from the URDF), built on first use."""
        return geometry_of(self.model)

    def neighbours(self) -> list[Robot]:
        """The other robots standing in this robot's world."""
        return [] if self._neighbours is None else self._neighbours()

    def collision_checker(
        self, world: World | None = None, touching: frozenset[str] = frozenset()
    ) -> CollisionChecker:
        """The checker of this robot's motions now: its own shapes against each other, the
        world's objects (except those named in touching, which the motion may touch: the
        object align goes to), the floor, and the other robots where they stand, all padded
        as plugins.toml says. Reused while the world and the other robots stay the same."""
        world = world or EMPTY_WORLD
        cfg = self.config.collision
        others = self.neighbours() if cfg.other_robots else []
        key = (touching, tuple((r.name, r.standing().tobytes()) for r in others))
        if self._checker is not None and self._checker[0] is world and self._checker[1] == key:
            return self._checker[2]
        geometry = self.collision_geometry
        obstacles = [o for o in world_obstacles(world) if o.name not in touching]
        if cfg.floor:
            height = cfg.floor_height
            if height is None:
                height = support_height(geometry, self.world_T_base)
            obstacles.append(floor(height))
        for other in others:
            obstacles += robot_obstacles(
                other.name, other.collision_geometry, other.world_T_base, other.standing()
            )
        allowed = set(cached_self_pairs(geometry, cfg.padding, self.home))
        allowed |= self._configured_pairs(geometry)
        allowed |= {frozenset(pair) for pair in self.adapter.allowed_collisions()}
        checker = CollisionChecker(
            geometry, self.world_T_base, obstacles, padding=cfg.padding, allowed=allowed
        )
        self._checker = (world, key, checker)
        return checker

    def _configured_pairs(self, geometry: RobotGeometry) -> set[frozenset[str]]:
        links = sorted({s.link for s in geometry.shapes})
        pairs = set()
        for pair in self.config.collision.allowed:
            for link in pair:
                if link not in links:
                    raise UnknownNameError(
                        f"link in robots.{self.name}.collision.allowed", link, links
                    )
            pairs.add(frozenset(pair))
        return pairs

    def standing(self) -> FloatArray:
        """Where the robot's joints are now: the executor's; when it is not connected, where
        it rests (`resting`), which is all the others can assume of it."""
        return self.executor.state().positions if self.executor.connected else self.resting()

    def resting(self) -> FloatArray:
        """The adapter's "park" configuration, clear of the shared workspace; else home."""
        named = self.adapter.named_configurations(self.model)
        return np.array(named[PARK]) if PARK in named else self.home.copy()

    def connect(self, joints: ArrayLike | None = None) -> RobotState:
        """Connect the executor with the robot at `joints` (default: home)."""
        self.executor.connect(self.home if joints is None else joints)
        return self.state()

    def state(self) -> RobotState:
        """The executor's joints with their tool pose (ExecutorError before connect)."""
        return RobotState(self.model, self.world_T_base, self.executor.state().positions)

    def check_envelope(self, joints: ArrayLike) -> None:
        """Raise TrajectoryRefused if the tool point leaves the configured workspace or enters
        a keep-out box anywhere along a joint path (checked before any motion): the path is
        sampled so that the tool moves at most `spacing` between samples, and the boxes are
        grown (the workspace shrunk) by that much, so nothing between samples is missed."""
        cfg = self.config
        if cfg.workspace is None and not cfg.keep_out:
            return
        margin = spacing(self.config.collision.padding)
        path = np.atleast_2d(np.asarray(joints, dtype=float))
        for k, q in enumerate(densified(path, self.collision_geometry, margin)):
            p = self.fk_world(q).translation.tolist()
            if cfg.workspace is not None and not cfg.workspace.contains(p, -margin):
                raise TrajectoryRefused(
                    f"sample {k} of the path puts the tool at ({p[0]:+.4f}, {p[1]:+.4f}, "
                    f"{p[2]:+.4f}) m, outside {self.name}'s workspace {cfg.workspace.min}.."
                    f"{cfg.workspace.max} shrunk by {margin * 1e3:.1f} mm (the most the tool "
                    "moves between two checked samples)"
                )
            for box in cfg.keep_out:
                if box.contains(p, margin):
                    label = f" '{box.name}'" if box.name else ""
                    raise TrajectoryRefused(
                        f"sample {k} of the path puts the tool at ({p[0]:+.4f}, {p[1]:+.4f}, "
                        f"{p[2]:+.4f}) m, inside the keep-out box{label} {box.min}..{box.max} "
                        f"grown by {margin * 1e3:.1f} mm (the most the tool moves between two "
                        "checked samples)"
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
