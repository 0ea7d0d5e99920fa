"""Choosing a motion's goal among the joint solutions of a target: collision-free, and the one
the robot reaches with the least motion (as MoveIt prefers the IK solution nearest the
current state).

A revolute joint whose limits span more than a turn reaches the same pose at q and q +- 2 pi:
the UR5's wrists have two turns each way. The turn nearest the start is taken, so a goal is
never a full wrist turn away when a closer one sits at the same place.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.ik import IKResult
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.planning.collision import CollisionChecker

_REVOLUTE = re.compile(r"JointModel(R[XYZ]|RevoluteUnaligned)")


def nearest_turn(model: RobotModel, joints: ArrayLike, near: ArrayLike) -> FloatArray:
    """joints with each revolute joint turned by whole turns toward near, within its limits
    (every link's pose unchanged)."""
    q = np.array(joints, dtype=float)
    target = np.asarray(near, dtype=float)
    lower, upper = model.limits.lower, model.limits.upper
    for joint in model.pin_model.joints[1:]:
        if joint.nq != 1 or not _REVOLUTE.fullmatch(joint.shortname()):
            continue
        i = joint.idx_q
        turns = round((target[i] - q[i]) / (2 * math.pi))
        best = q[i]
        for k in (turns - 1, turns, turns + 1):
            shifted = q[i] + 2 * math.pi * k
            if lower[i] <= shifted <= upper[i] and abs(shifted - target[i]) < abs(best - target[i]):
                best = shifted
        q[i] = best
    return q


def nearest_free_solution(
    checker: CollisionChecker,
    solve: Callable[[FloatArray], IKResult],
    start: ArrayLike,
    seeds: Iterable[FloatArray],
) -> FloatArray | None:
    """Of the solutions solve finds from each seed, the collision-free one (turned to the
    nearest turn) that moves the robot least from start: the smallest bound on how far any
    of its points travels along the straight joint step. None when none is free."""
    model = checker.model
    q0 = np.asarray(start, dtype=float)
    best: FloatArray | None = None
    best_move = math.inf
    for seed in seeds:
        result = solve(seed)
        if not result.success:
            continue
        q = nearest_turn(model, result.joints, q0)
        move = checker.geometry.max_displacement(q - q0)
        if move < best_move and checker.contact(q) is None:
            best, best_move = q, move
    return best


__all__ = ["nearest_free_solution", "nearest_turn"]
