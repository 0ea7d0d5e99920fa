"""The checks an adapter passes when its plugin loads: the fast part of the contract suite.

Each problem comes back as one sentence with the fix. The full suite (robobasis.testing)
adds the slow clauses: Jacobians, IK round trips, the executor, the behaviors.
"""

from __future__ import annotations

import math
import re

import numpy as np
from robobasis.core.framework.adapter import ADAPTER_API_VERSION, RobotAdapter
from robobasis.core.kinematics.model import RobotModel
from robobasis.schemas.plugins_config import NAME_PATTERN

MAX_REVOLUTE_RANGE = 4 * math.pi
"""A joint range beyond two turns each way is almost surely in degrees."""
MAX_SPEED = 50.0
"""rad/s; more is almost surely deg/s."""
_NAME = re.compile(NAME_PATTERN)


def limits_problems(model: RobotModel) -> list[str]:
    """Limits that are not finite, not ordered, or look like degrees."""
    problems = []
    lim = model.limits
    for i, joint in enumerate(model.joint_names):
        lo, hi, v = lim.lower[i], lim.upper[i], lim.velocity[i]
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            problems.append(
                f"joint '{joint}': position limits [{lo}, {hi}] must be finite with lower < upper"
            )
        elif max(abs(lo), abs(hi)) > MAX_REVOLUTE_RANGE:
            problems.append(
                f"joint '{joint}': position limits [{lo:g}, {hi:g}] exceed 4 pi rad; they look "
                "like "
                f"degrees: give radians (e.g. {math.radians(lo):.4f}, {math.radians(hi):.4f})"
            )
        if not (np.isfinite(v) and v > 0):
            problems.append(
                f"joint '{joint}': velocity limit {v} must be a finite value > 0 (rad/s)"
            )
        elif v > MAX_SPEED:
            problems.append(
                f"joint '{joint}': velocity limit {v:g} rad/s looks like deg/s: give rad/s "
                f"(e.g. {math.radians(v):.4f})"
            )
    return problems


def registration_problems(adapter: RobotAdapter) -> list[str]:
    """What stops the adapter from being used, each with its fix (empty: it may load)."""
    problems = []
    if not _NAME.match(adapter.name):
        problems.append(f"name {adapter.name!r}: use lower-case letters, digits and '_'")
    if adapter.api_version != ADAPTER_API_VERSION:
        problems.append(
            f"API version {adapter.api_version}: this robobasis supports {ADAPTER_API_VERSION}; "
            "update the adapter"
        )
    try:
        model = adapter.model()
    except Exception as exc:  # a plugin's model may fail in any way; say how
        return [*problems, f"its model does not build: {type(exc).__name__}: {exc}"]
    problems.extend(limits_problems(model))
    home = adapter.home_configuration(model)
    if np.shape(home) != (model.dof,) or not model.within_limits(home):
        problems.append(
            f"home configuration {np.round(home, 4).tolist()} is not {model.dof} values inside "
            "the joint limits; fix home_configuration"
        )
    return problems
