"""The checks an adapter passes when its plugin loads: the fast part of the contract suite.

Each problem comes back as one sentence with the fix. The full suite (robobasis.testing)
adds the slow clauses: Jacobians, IK round trips, the executor, the behaviors.
"""

from __future__ import annotations

import math
import re

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.framework.adapter import ADAPTER_API_VERSION, RobotAdapter
from robobasis.core.kinematics.model import RobotModel
from robobasis.schemas.dh import looks_like_degrees
from robobasis.schemas.plugins_config import NAME_PATTERN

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
        elif model.is_revolute(i) and looks_like_degrees(lo, hi):
            problems.append(
                f"joint '{joint}': position limits [{lo:g}, {hi:g}] look like degrees: give "
                f"radians (e.g. {math.radians(lo):.4f}, {math.radians(hi):.4f})"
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
    problems.extend(home_problems(model, adapter.home_configuration(model), "home"))
    return problems


def home_problems(model: RobotModel, home: ArrayLike, label: str) -> list[str]:
    """A home that is not dof values strictly inside the limits, in words: which joint, by
    how much, and a degrees hint when the values read as degrees."""
    values = np.asarray(home, dtype=float).reshape(-1) if np.size(home) else np.zeros(0)
    if values.shape != (model.dof,) or not np.all(np.isfinite(values)):
        return [
            f"{label} {np.round(values, 4).tolist()} must be {model.dof} finite joint values "
            f"(rad), one per joint: {', '.join(model.joint_names)}"
        ]
    lim = model.limits
    outside = [i for i in range(model.dof) if not lim.lower[i] <= values[i] <= lim.upper[i]]
    if outside:
        radians = np.radians(values)
        hint = (
            f"; it looks like degrees: in radians {np.round(radians, 4).tolist()}"
            if model.within_limits(radians)
            else ""
        )
        where = ", ".join(
            f"{model.joint_names[i]} = {values[i]:g} outside [{lim.lower[i]:.4g}, "
            f"{lim.upper[i]:.4g}]"
            for i in outside
        )
        return [f"{label} {np.round(values, 4).tolist()} puts {where}{hint}"]
    on_limit = [
        model.joint_names[i]
        for i in range(model.dof)
        if np.isclose(values[i], lim.lower[i]) or np.isclose(values[i], lim.upper[i])
    ]
    if on_limit:
        return [
            f"{label} {np.round(values, 4).tolist()} puts {', '.join(on_limit)} on a limit; "
            "give a home inside the limits, away from them"
        ]
    return []
