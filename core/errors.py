"""The error hierarchy: everything robobasis raises on purpose derives from RobobasisError."""

from __future__ import annotations

from collections.abc import Iterable


class RobobasisError(Exception):
    """Root of every error robobasis raises on purpose."""


class ConfigError(RobobasisError):
    """A configuration file or value is invalid; the message names where and how to fix it."""


class PluginError(RobobasisError):
    """A plugin failed to import, to register or to validate."""


class UnknownNameError(RobobasisError, KeyError):
    """A name (robot, frame, joint, executor, ...) is not among the available ones."""

    def __init__(self, kind: str, name: str, available: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.available = sorted(available)
        choices = ", ".join(self.available) if self.available else "(none)"
        super().__init__(f"unknown {kind} '{name}'; available: {choices}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class ModelError(RobobasisError):
    """A robot model (URDF, DH table) cannot be used as given."""


class FrameNotFound(UnknownNameError, ModelError):
    """A frame named in an adapter or a call does not exist in the model."""

    def __init__(self, name: str, available: Iterable[str]) -> None:
        super().__init__("frame", name, available)


class JointCountError(RobobasisError, ValueError):
    """A joint vector has the wrong length for the robot."""

    def __init__(self, robot: str, joint_names: list[str], got: int) -> None:
        super().__init__(
            f"{robot} has {len(joint_names)} joints ({', '.join(joint_names)}), got {got} values"
        )


class ExecutorError(RobobasisError):
    """An executor was used out of order or failed."""
