"""robobasis: robot-independent basis behaviors and skill transfer between robots.

The public API, by who uses it:

- everyone: `RobotRegistry` (robots from plugins.toml) and `Robot`, `World` / `WorldObject` /
  `Pose`, the behaviors through `registry.behaviors.for_robot(name, robot)`, `run_sequence` /
  `load_sequence`, `Skill` / `SkillLibrary` / `teach`;
- adapter authors: `RobotAdapter`, `UrdfAdapter`, `DHAdapter`, `DHTable`, `RobotModel`,
  `JointLimits`, `IKSolver`, `hookimpl`;
- behavior authors: `Behavior`, `Problem`, the input and outcome models in `robobasis.schemas`;
- executor authors: `Executor`, `ExecutorContext`, `ExecutorFault`, `TrajectoryRefused`,
  `JointTrajectory`, `ExecutionReport`, `JointState`;
- perception: `render`, `look_at`, `KINECT`, `DepthNoise`, `detect`, `detect_in_frame`,
  `hue_range`, scene objects `add_object` / `move_object`;
- viewing a run: `Recording` (a `RunObserver` for `run_sequence`) and `write_replay`.

Every error robobasis raises on purpose derives from `RobobasisError` (see `robobasis.errors`).
"""

from __future__ import annotations

from pathlib import Path as _Path

# The design card keeps core/, adapters/, ... beside this folder and setuptools maps them to
# robobasis.<folder>. Imported straight from a source checkout (python -m robobasis in the
# repository root puts this folder first on sys.path), those sub-packages are found here.
_source_root = _Path(__file__).resolve().parent.parent
if (_source_root / "core" / "__init__.py").is_file() and str(_source_root) not in __path__:
    __path__.append(str(_source_root))

__version__ = "0.1.0"

from robobasis.core.execution.executor import (
    ExecutionReport,
    Executor,
    ExecutorContext,
    ExecutorFactory,
    JointState,
    KinematicExecutor,
)
from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.execution.trajectory import JointTrajectory, time_parameterize
from robobasis.core.fileio.folders import check_output_folder
from robobasis.core.framework.adapter import (
    ADAPTER_API_VERSION,
    DHAdapter,
    RobotAdapter,
    UrdfAdapter,
)
from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.behaviors_registry import Behaviors
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import PluginFailure, load_plugins
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import (
    FloatArray,
    matrix_to_quaternion_xyzw,
    pose_from_se3,
    quaternion_xyzw_to_matrix,
    rotation_angle,
    se3,
    se3_from_pose,
)
from robobasis.core.kinematics.ik import IKOptions, IKResult, IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.model import JointLimits, RobotModel
from robobasis.core.kinematics.state import RobotState
from robobasis.core.learning.skills import Skill, SkillLibrary
from robobasis.core.learning.teach import densify_waypoints, resample, teach
from robobasis.core.perception.camera import (
    KINECT,
    DepthNoise,
    Intrinsics,
    RGBDFrame,
    look_at,
    render,
)
from robobasis.core.perception.detection import (
    Detection,
    FrameDetection,
    detect,
    detect_in_frame,
)
from robobasis.core.perception.scene import add_object, move_object, rgba
from robobasis.core.replay.html import write_replay
from robobasis.core.replay.recording import Recording
from robobasis.core.tasks.runner import RunObserver, RunResult, StepRecord, run_sequence
from robobasis.core.tasks.sequence import LoadedSequence
from robobasis.core.tasks.sequence import load as load_sequence
from robobasis.errors import (
    ConfigError,
    ExecutorError,
    ExecutorFault,
    FrameNotFound,
    InvalidValue,
    JointCountError,
    ModelError,
    MotionStopped,
    PluginError,
    RobobasisError,
    SequenceInvalid,
    TrajectoryRefused,
    UnknownNameError,
)
from robobasis.schemas.align import AlignInput, AlignOutcome
from robobasis.schemas.calibrate import CalibrateInput, CalibrateOutcome
from robobasis.schemas.colors import COLORS, hue_range
from robobasis.schemas.dh import DHJoint, DHTable
from robobasis.schemas.find_colored_object import (
    FindColoredObjectInput,
    FindColoredObjectOutcome,
)
from robobasis.schemas.home import HomeInput, HomeOutcome
from robobasis.schemas.motion import MotionInput
from robobasis.schemas.outcome import BehaviorOutcome, MotionOutcome, Reason
from robobasis.schemas.pose import Pose
from robobasis.schemas.reach import ReachInput, ReachOutcome
from robobasis.schemas.world import World, WorldObject

__all__ = [
    "ADAPTER_API_VERSION",
    "COLORS",
    "KINECT",
    "AlignInput",
    "AlignOutcome",
    "Behavior",
    "BehaviorOutcome",
    "Behaviors",
    "CalibrateInput",
    "CalibrateOutcome",
    "ConfigError",
    "DHAdapter",
    "DHJoint",
    "DHTable",
    "DepthNoise",
    "Detection",
    "ExecutionReport",
    "Executor",
    "ExecutorContext",
    "ExecutorError",
    "ExecutorFactory",
    "ExecutorFault",
    "FindColoredObjectInput",
    "FindColoredObjectOutcome",
    "FloatArray",
    "FrameDetection",
    "FrameNotFound",
    "HomeInput",
    "HomeOutcome",
    "IKOptions",
    "IKResult",
    "IKSolver",
    "Intrinsics",
    "InvalidValue",
    "JointCountError",
    "JointLimits",
    "JointState",
    "JointTrajectory",
    "KinematicExecutor",
    "LevenbergMarquardtIK",
    "LoadedSequence",
    "ModelError",
    "MotionInput",
    "MotionOutcome",
    "MotionStopped",
    "PluginError",
    "PluginFailure",
    "Pose",
    "Problem",
    "PybulletExecutor",
    "RGBDFrame",
    "ReachInput",
    "ReachOutcome",
    "Reason",
    "Recording",
    "RobobasisError",
    "Robot",
    "RobotAdapter",
    "RobotModel",
    "RobotRegistry",
    "RobotState",
    "RunObserver",
    "RunResult",
    "SequenceInvalid",
    "Skill",
    "SkillLibrary",
    "StepRecord",
    "TrajectoryRefused",
    "UnknownNameError",
    "UrdfAdapter",
    "World",
    "WorldObject",
    "__version__",
    "add_object",
    "check_output_folder",
    "densify_waypoints",
    "detect",
    "detect_in_frame",
    "hookimpl",
    "hue_range",
    "load_plugins",
    "load_sequence",
    "look_at",
    "matrix_to_quaternion_xyzw",
    "move_object",
    "pose_from_se3",
    "quaternion_xyzw_to_matrix",
    "render",
    "resample",
    "rgba",
    "rotation_angle",
    "run_sequence",
    "se3",
    "se3_from_pose",
    "teach",
    "time_parameterize",
    "write_replay",
]
