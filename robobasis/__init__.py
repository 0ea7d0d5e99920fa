"""robobasis: robot-independent basis behaviors and skill transfer between robots."""

from __future__ import annotations

from pathlib import Path as _Path

# The design card keeps core/, adapters/, ... beside this folder and setuptools maps them to
# robobasis.<folder>. Imported straight from a source checkout (python -m robobasis in the
# repository root puts this folder first on sys.path), those sub-packages are found here.
_source_root = _Path(__file__).resolve().parent.parent
if (_source_root / "core" / "__init__.py").is_file() and str(_source_root) not in __path__:
    __path__.append(str(_source_root))

__version__ = "0.1.0"

from robobasis.core.errors import (
    ConfigError,
    ExecutorError,
    FrameNotFound,
    JointCountError,
    ModelError,
    PluginError,
    RobobasisError,
    UnknownNameError,
)
from robobasis.core.framework.adapter import (
    ADAPTER_API_VERSION,
    DHAdapter,
    RobotAdapter,
    UrdfAdapter,
)
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import PluginFailure, load_plugins
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.ik import IKOptions, IKResult, IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.model import JointLimits, RobotModel
from robobasis.schemas.dh import DHJoint, DHTable
from robobasis.schemas.pose import Pose

__all__ = [
    "ADAPTER_API_VERSION",
    "ConfigError",
    "DHAdapter",
    "DHJoint",
    "DHTable",
    "ExecutorError",
    "FrameNotFound",
    "IKOptions",
    "IKResult",
    "IKSolver",
    "JointCountError",
    "JointLimits",
    "LevenbergMarquardtIK",
    "ModelError",
    "PluginError",
    "PluginFailure",
    "Pose",
    "RobobasisError",
    "Robot",
    "RobotAdapter",
    "RobotModel",
    "RobotRegistry",
    "UnknownNameError",
    "UrdfAdapter",
    "__version__",
    "hookimpl",
    "load_plugins",
]
