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

import importlib
from pathlib import Path as _Path
from typing import TYPE_CHECKING, Any

# The design card keeps core/, adapters/, ... beside this folder and setuptools maps them to
# robobasis.<folder>. Imported straight from a source checkout (python -m robobasis in the
# repository root puts this folder first on sys.path), those sub-packages are found here.
_source_root = _Path(__file__).resolve().parent.parent
if (_source_root / "core" / "__init__.py").is_file() and str(_source_root) not in __path__:
    __path__.append(str(_source_root))

__version__ = "0.1.0"

if TYPE_CHECKING:  # the names for type checkers and editors; at run time, __getattr__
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

# Each public name's module ("module:attribute" where the names differ), imported when the
# name is first used: importing every one here cost 3 s (yourdfpy, trimesh, pybullet, scipy)
# before any command could answer.
_LAZY: dict[str, str] = {
    "ADAPTER_API_VERSION": "robobasis.core.framework.adapter",
    "add_object": "robobasis.core.perception.scene",
    "AlignInput": "robobasis.schemas.align",
    "AlignOutcome": "robobasis.schemas.align",
    "Behavior": "robobasis.core.framework.behavior",
    "BehaviorOutcome": "robobasis.schemas.outcome",
    "Behaviors": "robobasis.core.framework.behaviors_registry",
    "CalibrateInput": "robobasis.schemas.calibrate",
    "CalibrateOutcome": "robobasis.schemas.calibrate",
    "check_output_folder": "robobasis.core.fileio.folders",
    "COLORS": "robobasis.schemas.colors",
    "ConfigError": "robobasis.errors",
    "densify_waypoints": "robobasis.core.learning.teach",
    "DepthNoise": "robobasis.core.perception.camera",
    "detect": "robobasis.core.perception.detection",
    "detect_in_frame": "robobasis.core.perception.detection",
    "Detection": "robobasis.core.perception.detection",
    "DHAdapter": "robobasis.core.framework.adapter",
    "DHJoint": "robobasis.schemas.dh",
    "DHTable": "robobasis.schemas.dh",
    "ExecutionReport": "robobasis.core.execution.executor",
    "Executor": "robobasis.core.execution.executor",
    "ExecutorContext": "robobasis.core.execution.executor",
    "ExecutorError": "robobasis.errors",
    "ExecutorFactory": "robobasis.core.execution.executor",
    "ExecutorFault": "robobasis.errors",
    "FindColoredObjectInput": "robobasis.schemas.find_colored_object",
    "FindColoredObjectOutcome": "robobasis.schemas.find_colored_object",
    "FloatArray": "robobasis.core.kinematics.frames",
    "FrameDetection": "robobasis.core.perception.detection",
    "FrameNotFound": "robobasis.errors",
    "HomeInput": "robobasis.schemas.home",
    "HomeOutcome": "robobasis.schemas.home",
    "hookimpl": "robobasis.core.framework.hookspecs",
    "hue_range": "robobasis.schemas.colors",
    "IKOptions": "robobasis.core.kinematics.ik",
    "IKResult": "robobasis.core.kinematics.ik",
    "IKSolver": "robobasis.core.kinematics.ik",
    "Intrinsics": "robobasis.core.perception.camera",
    "InvalidValue": "robobasis.errors",
    "JointCountError": "robobasis.errors",
    "JointLimits": "robobasis.core.kinematics.model",
    "JointState": "robobasis.core.execution.executor",
    "JointTrajectory": "robobasis.core.execution.trajectory",
    "KINECT": "robobasis.core.perception.camera",
    "KinematicExecutor": "robobasis.core.execution.executor",
    "LevenbergMarquardtIK": "robobasis.core.kinematics.ik",
    "load_plugins": "robobasis.core.framework.plugins",
    "load_sequence": "robobasis.core.tasks.sequence:load",
    "LoadedSequence": "robobasis.core.tasks.sequence",
    "look_at": "robobasis.core.perception.camera",
    "matrix_to_quaternion_xyzw": "robobasis.core.kinematics.frames",
    "ModelError": "robobasis.errors",
    "MotionInput": "robobasis.schemas.motion",
    "MotionOutcome": "robobasis.schemas.outcome",
    "MotionStopped": "robobasis.errors",
    "move_object": "robobasis.core.perception.scene",
    "PluginError": "robobasis.errors",
    "PluginFailure": "robobasis.core.framework.plugins",
    "Pose": "robobasis.schemas.pose",
    "pose_from_se3": "robobasis.core.kinematics.frames",
    "Problem": "robobasis.core.framework.behavior",
    "PybulletExecutor": "robobasis.core.execution.pybullet_executor",
    "quaternion_xyzw_to_matrix": "robobasis.core.kinematics.frames",
    "ReachInput": "robobasis.schemas.reach",
    "ReachOutcome": "robobasis.schemas.reach",
    "Reason": "robobasis.schemas.outcome",
    "Recording": "robobasis.core.replay.recording",
    "render": "robobasis.core.perception.camera",
    "resample": "robobasis.core.learning.teach",
    "rgba": "robobasis.core.perception.scene",
    "RGBDFrame": "robobasis.core.perception.camera",
    "RobobasisError": "robobasis.errors",
    "Robot": "robobasis.core.framework.robot",
    "RobotAdapter": "robobasis.core.framework.adapter",
    "RobotModel": "robobasis.core.kinematics.model",
    "RobotRegistry": "robobasis.core.framework.registry",
    "RobotState": "robobasis.core.kinematics.state",
    "rotation_angle": "robobasis.core.kinematics.frames",
    "run_sequence": "robobasis.core.tasks.runner",
    "RunObserver": "robobasis.core.tasks.runner",
    "RunResult": "robobasis.core.tasks.runner",
    "se3": "robobasis.core.kinematics.frames",
    "se3_from_pose": "robobasis.core.kinematics.frames",
    "SequenceInvalid": "robobasis.errors",
    "Skill": "robobasis.core.learning.skills",
    "SkillLibrary": "robobasis.core.learning.skills",
    "StepRecord": "robobasis.core.tasks.runner",
    "teach": "robobasis.core.learning.teach",
    "time_parameterize": "robobasis.core.execution.trajectory",
    "TrajectoryRefused": "robobasis.errors",
    "UnknownNameError": "robobasis.errors",
    "UrdfAdapter": "robobasis.core.framework.adapter",
    "World": "robobasis.schemas.world",
    "WorldObject": "robobasis.schemas.world",
    "write_replay": "robobasis.core.replay.html",
}


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'robobasis' has no attribute {name!r}")
    module, _, attribute = target.partition(":")
    value = getattr(importlib.import_module(module), attribute or name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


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
