"""An operator's stop ends the thesis scripts: they run many motions, and a Ctrl-C (or a
stop() from another thread) that only skipped one of them would leave the operator pressing
it again and again."""

from __future__ import annotations

from typing import TypeVar

from robobasis import BehaviorOutcome

OutcomeT = TypeVar("OutcomeT", bound=BehaviorOutcome)


def end_if_stopped(outcome: OutcomeT) -> OutcomeT:
    """The outcome, unless its motion was stopped by the operator: then KeyboardInterrupt,
    which the CLI reports as interrupted (exit status 130)."""
    if outcome.reason == "stopped":
        raise KeyboardInterrupt(outcome.message)
    return outcome
