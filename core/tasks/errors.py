"""Errors of task files: a sequence with problems (each with its file, line and column)."""

from __future__ import annotations

from typing import NamedTuple

from robobasis.core.errors import ConfigError, InvalidValue


class SequenceProblem(NamedTuple):
    """One problem in a sequence file."""

    file: str
    line: int
    column: int
    step: str | None
    field: str
    message: str

    def __str__(self) -> str:
        step = f" step {self.step}:" if self.step else ""
        field = f" {self.field}:" if self.field else ""
        return f"{self.file}:{self.line}:{self.column}:{step}{field} {self.message}"


class SequenceInvalid(ConfigError):
    """A sequence file with errors; nothing was run."""

    def __init__(self, errors: list[SequenceProblem]) -> None:
        self.errors = errors
        super().__init__("\n".join(str(e) for e in errors))


class UnresolvedReference(InvalidValue, KeyError):
    """A ${...} reference names something that is not there; the message says what."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])
