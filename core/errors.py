"""The root of the error hierarchy and the errors every layer shares.

Everything robobasis raises on purpose derives from `RobobasisError`, and from the builtin
it matches (a bad value is also a `ValueError`, an unknown name also a `KeyError`), so that
callers' `except ValueError` keeps working. Each sub-package keeps its own errors in one
`errors` module; `robobasis.errors` re-exports them all. Anything else that escapes is a bug.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class RobobasisError(Exception):
    """Root of every error robobasis raises on purpose."""

    def __reduce__(self) -> tuple[Any, ...]:
        # subclasses take other constructor arguments than the message (UnknownNameError takes
        # kind, name, available): rebuild from the message and the attributes instead, so an
        # error raised in a sweep worker reaches the user as it would with one worker
        return _rebuilt, (type(self), self.args, self.__dict__)


def _rebuilt(kind: type[RobobasisError], args: tuple[Any, ...], state: dict[str, Any]) -> Any:
    error = kind.__new__(kind)
    error.args = args
    error.__dict__.update(state)
    return error


class InvalidValue(RobobasisError, ValueError):
    """A value outside its domain (a NaN joint, a zero quaternion, too few points, ...); the
    message names the value and what is expected."""


class ConfigError(RobobasisError, ValueError):
    """A configuration file or value is invalid; the message names where and how to fix it."""


class PluginError(RobobasisError, RuntimeError):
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
