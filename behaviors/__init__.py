"""robobasis.behaviors: the built-in basis behaviors, robot-independent.

They register through the `robobasis.behaviors` entry point group, the same way a user's
own behavior would.
"""

from __future__ import annotations

from typing import Any

from robobasis.core.framework.behavior import Behavior
from robobasis.core.framework.hookspecs import hookimpl

from .align import Align
from .calibrate import Calibrate
from .find_colored_object import FindColoredObject
from .home import Home
from .learn_skill import LearnSkill
from .place_object import PlaceObject
from .reach import Reach

__all__ = [
    "Align",
    "Calibrate",
    "FindColoredObject",
    "Home",
    "LearnSkill",
    "PlaceObject",
    "Reach",
    "robobasis_behaviors",
]


@hookimpl
def robobasis_behaviors() -> list[Behavior[Any, Any]]:
    """reach, align, home, calibrate, find_colored_object; learn_skill, which learns a skill
    from an earlier step's motion in a task file; and place_object, which moves an object
    of a simulated scene (the operator's part of the thesis's tests)."""
    return [
        Reach(),
        Align(),
        Home(),
        Calibrate(),
        FindColoredObject(),
        LearnSkill(),
        PlaceObject(),
    ]
