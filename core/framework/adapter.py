"""Robot adapters: what differs between robots (kinematics, limits, IK, executor).

Behaviors never see an adapter; they see a configured `Robot`. An adapter is what a plugin
provides through the `robobasis_adapters` hook. Subclass `RobotAdapter` (one abstract
method, `build_model`), or use `UrdfAdapter` or `DHAdapter` directly: the next robot a user
brings will come one of those two ways.
"""

from __future__ import annotations

import re
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from robobasis.core.execution.executor import ExecutorFactory
from robobasis.core.kinematics.dh import dh_to_urdf
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.frames import FloatArray, se3_from_pose
from robobasis.core.kinematics.ik import IKOptions, IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.spherical_wrist import SphericalWristIK
from robobasis.schemas.dh import DHTable
from robobasis.schemas.pose import Pose

ADAPTER_API_VERSION = 1
"""Version of the adapter interface; an adapter declares the version it was written for."""

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
HOME_MARGIN = 0.1
"""The default home keeps each joint at least this fraction of its range from its limits."""


class RobotAdapter(ABC):
    """A robot type. Subclasses implement `build_model`; the rest has working defaults."""

    api_version: int = ADAPTER_API_VERSION

    def __init__(
        self,
        name: str,
        description: str = "",
        named: Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        """named: configurations besides home, such as "park" (see named_configurations)."""
        if not _NAME.match(name):
            raise ModelError(
                f"adapter name {name!r} must be lower case letters, digits and '_', "
                "starting with a letter (it is typed on the command line)"
            )
        self.name = name
        self.description = description
        self._named = {k: np.asarray(v, dtype=float) for k, v in (named or {}).items()}
        self._model: RobotModel | None = None

    @abstractmethod
    def build_model(self) -> RobotModel:
        """The robot's kinematic model (called once; see `model`)."""

    def model(self) -> RobotModel:
        """The kinematic model, built on first use and then shared."""
        if self._model is None:
            self._model = self.build_model()
        return self._model

    def make_ik_solver(self, model: RobotModel, options: IKOptions | None = None) -> IKSolver:
        """The IK solver for `model` (which may have another tool frame than the default).

        Override to supply a closed form; the default is the numeric solver.
        """
        return LevenbergMarquardtIK(model, options)

    def capabilities(self) -> frozenset[str]:
        """What this robot can do, for the contract suite to test (or skip, with the reason):
        'orientation' (6+ DoF: full pose control), 'pybullet' (its URDF runs in pybullet)."""
        return frozenset({"orientation", "pybullet"} if self.model().dof >= 6 else {"pybullet"})

    def executor_factories(self) -> dict[str, ExecutorFactory]:
        """Executors this adapter supplies itself (a real controller's driver, say), by name;
        they take precedence over the registered ones of the same name."""
        return {}

    def allowed_collisions(self) -> list[tuple[str, str]]:
        """Link pairs of this robot never checked against each other, besides those found by
        sampling (adjacent, always touching, touching at home): e.g. a cosmetic cover over a
        joint whose shape overlaps the links beside it."""
        return []

    def named_configurations(self, model: RobotModel) -> dict[str, FloatArray]:
        """Configurations besides home that `home` can go to by name (those given as `named`,
        none by default). "park" is where the robot rests while idle, clear of the workspace
        it shares with other robots: where the others assume it stands while it is not
        connected."""
        return {k: v.copy() for k, v in self._named.items()}

    def home_configuration(self, model: RobotModel) -> FloatArray:
        """Default home: 0 for a joint whose limits leave zero well inside (a tenth of the
        range from either), else the middle of its range: never on or next to a limit."""
        lim = model.limits
        margin = HOME_MARGIN * (lim.upper - lim.lower)
        zero_inside = (lim.lower + margin <= 0) & (lim.upper - margin >= 0)
        return np.where(zero_inside, 0.0, (lim.lower + lim.upper) / 2)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


class UrdfAdapter(RobotAdapter):
    """A robot defined by a URDF: path, base link, tool frame, and the joints to keep.

    urdf may be a callable returning the path, so that locating it (in an installed data
    package, say) happens when the model is first needed and a failure is reported then.
    tool_offset: a fixed pose of the controlled tool point in tool_frame (a gripper's length,
    or a flange whose approach axis is x), so no hand-made URDF copy is needed; the model's
    tool frame is then TOOL_FRAME_offset. package_dirs: where `package://NAME/` resolves
    (folders holding NAME/), needed for URDF text and for a file outside its ROS package.
    """

    def __init__(
        self,
        name: str,
        urdf: Path | str | Callable[[], Path],
        base_frame: str,
        tool_frame: str,
        *,
        joints: Sequence[str] | None = None,
        locked_values: Mapping[str, float] | None = None,
        home: Sequence[float] | None = None,
        description: str = "",
        allowed_collisions: Sequence[tuple[str, str]] = (),
        tool_offset: pin.SE3 | Pose | None = None,
        package_dirs: Sequence[Path | str] | None = None,
        named: Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        super().__init__(name, description, named)
        self._allowed_collisions = list(allowed_collisions)
        self.tool_offset = (
            se3_from_pose(tool_offset) if isinstance(tool_offset, Pose) else tool_offset
        )
        self.package_dirs = None if package_dirs is None else [Path(d) for d in package_dirs]
        self._urdf = urdf
        self.base_frame = base_frame
        self.tool_frame = tool_frame
        self.joints = list(joints) if joints is not None else None
        self.locked_values = dict(locked_values or {})
        self._home = None if home is None else np.asarray(home, dtype=float)

    def allowed_collisions(self) -> list[tuple[str, str]]:
        """The link pairs given at construction (see RobotAdapter.allowed_collisions)."""
        return list(self._allowed_collisions)

    def urdf_path(self) -> Path | str:
        """The URDF path (or text)."""
        return self._urdf() if callable(self._urdf) else self._urdf

    def build_model(self) -> RobotModel:
        return RobotModel.from_urdf(
            self.urdf_path(),
            self.base_frame,
            self.tool_frame,
            joints=self.joints,
            locked_values=self.locked_values,
            name=self.name,
            package_dirs=self.package_dirs,
            tool_offset=self.tool_offset,
        )

    def home_configuration(self, model: RobotModel) -> FloatArray:
        return super().home_configuration(model) if self._home is None else self._home.copy()


class DHAdapter(RobotAdapter):
    """A robot defined by a Denavit-Hartenberg table, converted to a URDF so that Pinocchio
    and pybullet load the same model as for any URDF robot."""

    def __init__(
        self,
        name: str,
        table: DHTable,
        *,
        home: Sequence[float] | None = None,
        description: str = "",
        named: Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        super().__init__(name, description, named)
        self.table = table
        self._home = None if home is None else np.asarray(home, dtype=float)

    def urdf_xml(self) -> str:
        """The generated URDF text."""
        return dh_to_urdf(self.table, self.name)

    def build_model(self) -> RobotModel:
        return RobotModel.from_urdf(
            self.urdf_xml(), self.table.base_frame, self.table.tool_frame, name=self.name
        )

    def home_configuration(self, model: RobotModel) -> FloatArray:
        return super().home_configuration(model) if self._home is None else self._home.copy()

    def make_ik_solver(self, model: RobotModel, options: IKOptions | None = None) -> IKSolver:
        """The spherical-wrist closed form when the table has that structure (six-axis
        industrial arms) and the model keeps the table's frames; else the numeric solver."""
        table = self.table
        if (model.base_frame, model.tool_frame) == (table.base_frame, table.tool_frame):
            try:
                return SphericalWristIK(model, table, options)
            except ModelError:
                pass  # another structure: the numeric solver handles any arm
        return super().make_ik_solver(model, options)
