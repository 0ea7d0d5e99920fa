"""Errors of robot models: a model that cannot be used, a missing frame, a wrong joint count."""

from __future__ import annotations

from collections.abc import Iterable

from robobasis.core.errors import RobobasisError, UnknownNameError


class ModelError(RobobasisError, ValueError):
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
