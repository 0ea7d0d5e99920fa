"""learn_skill: a skill learned from what a robot just did, inside a task file."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StringConstraints

from ._model import StrictModel
from ._types import FiniteFloat, NonNegativeFloat
from .outcome import BehaviorOutcome, TrajectoryRecord
from .skill import MAX_NAME_LENGTH, NAME_PATTERN


class LearnSkillInput(StrictModel):
    """An earlier motion's recorded trajectory (`${STEP.trajectory}` of a reach, align or
    home with `record_trajectory: true`, on the robot this step runs on) and the skill's
    name; the skill goes to the world's motion library."""

    trajectory: TrajectoryRecord
    """The demonstration: joint names, times (s) and positions (rad) of the motion."""
    name: Annotated[str, StringConstraints(pattern=NAME_PATTERN, max_length=MAX_NAME_LENGTH)]
    """The skill's name (its file is NAME.skill.json in the motion library)."""
    replace: bool = False
    """Replace a skill of that name (default: refuse, so that nothing taught is lost)."""
    kernels: int = Field(50, ge=2, le=1000)
    """Basis functions per dimension."""
    formulation: Literal["hoffmann", "ijspeert"] = "hoffmann"
    """The DMP's form (see the skill schema)."""
    rate: FiniteFloat = Field(500.0, gt=0, le=10000)
    """Samples per second the demonstration is resampled to before fitting."""


class LearnSkillOutcome(BehaviorOutcome):
    """Outcome of learn_skill: the skill, by name for later steps (`skill: ${ID.skill}`)."""

    skill: str | None = None
    """The skill's name."""
    file: str | None = None
    """Where it was saved."""
    samples: int = 0
    """Samples the DMP was fitted to."""
    reproduction_rms: NonNegativeFloat | None = None
    """RMS distance between the demonstration's tool path and the skill's (m)."""
