"""Every error robobasis raises on purpose, in one place.

All derive from `RobobasisError` and from the builtin they match (`ValueError`, `KeyError`,
`RuntimeError`), so `except ValueError` in existing code keeps catching bad values. The CLI
prints a `RobobasisError` as one line (exit status 2 for bad input, 1 for a failure while
running); anything else is a bug, logged with its traceback.
"""

from __future__ import annotations

from robobasis.benchmarks.errors import PeerMismatch, PeerMissing
from robobasis.core.errors import (
    ConfigError,
    InvalidValue,
    PluginError,
    RobobasisError,
    UnknownNameError,
)
from robobasis.core.execution.errors import (
    ExecutorError,
    ExecutorFault,
    MotionStopped,
    TrajectoryRefused,
)
from robobasis.core.kinematics.errors import FrameNotFound, JointCountError, ModelError
from robobasis.core.planning.errors import CollisionRefused
from robobasis.core.replay.errors import ReplayError
from robobasis.core.tasks.errors import SequenceInvalid, SequenceProblem, UnresolvedReference

__all__ = [
    "CollisionRefused",
    "ConfigError",
    "ExecutorError",
    "ExecutorFault",
    "FrameNotFound",
    "InvalidValue",
    "JointCountError",
    "ModelError",
    "MotionStopped",
    "PeerMismatch",
    "PeerMissing",
    "PluginError",
    "ReplayError",
    "RobobasisError",
    "SequenceInvalid",
    "SequenceProblem",
    "TrajectoryRefused",
    "UnknownNameError",
    "UnresolvedReference",
]
