"""How a thesis job ends when its task file's run did not finish: an operator's stop (Ctrl-C,
or a stop() from another thread) ends the whole job, which runs many motions (a stop that
only skipped one of them would leave the operator pressing it again and again), and a run
stopped by a failing step is no result."""

from __future__ import annotations

from robobasis import RunResult
from robobasis.thesis.errors import ThesisRunFailed


def finished(result: RunResult, job: str) -> RunResult:
    """The result of a run that went through to its end (a step may have failed with
    on_failure: continue); KeyboardInterrupt for an operator's stop, which the CLI reports
    as interrupted (exit status 130); ThesisRunFailed naming the step where it stopped."""
    if result.status == "interrupted":
        raise KeyboardInterrupt(result.reason)
    if result.stopped_at is not None:
        raise ThesisRunFailed(f"{job} stopped at step {result.stopped_at}: {result.reason}")
    return result
