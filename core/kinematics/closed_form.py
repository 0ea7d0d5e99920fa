"""IK solvers with a closed form: every branch of a pose at once, the one nearest the seed
inside the limits, the numeric solver for what the closed form does not cover.

A subclass gives the branches of a pose (`_branches`); the template picks among them for a
single solve (`solve_pose`, whose guard then measures the result by FK) and along a path
(`solve_path` and the keyed path, stepped by the branch nearest the last solution: the
continuous one). Position-only targets go to the numeric solver, and so does a pose at a
singularity where the seed's value of the free joint fits no branch (`_seed_decides`).
"""

from __future__ import annotations

import math
from abc import abstractmethod

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray, pose_errors
from robobasis.core.kinematics.ik import (
    REASON_CONVERGED,
    REASON_UNREACHABLE,
    IKResult,
    LevenbergMarquardtIK,
)

TWO_PI = 2 * math.pi
HALF_TURN_TIE = 1e-9
"""How near half a turn (rad) a joint's two ways to a branch count as equally near."""


def nearest_within_limits(
    branches: list[tuple[float, ...]] | FloatArray,
    seed: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
) -> FloatArray | None:
    """The branch closest to the seed once each joint is shifted by the multiple of 2 pi
    nearest the seed that keeps it inside its limits; None when no branch fits them.

    A joint half a turn from the seed (within HALF_TURN_TIE) could turn either way at the
    same distance: it turns the negative way, whatever the rounding of its value says."""
    # Python floats, the constants and each joint's (seed, lower, upper) bound once: the
    # loop runs up to 8 x 7 times per solve (16 -> 12 us on 8 UR5 branches).
    joints = list(zip(seed.tolist(), lower.tolist(), upper.tolist(), strict=True))
    rows = branches.tolist() if isinstance(branches, np.ndarray) else branches
    pi, two_pi, tie = math.pi, TWO_PI, math.pi - HALF_TURN_TIE
    best: list[float] | None = None
    best_d = math.inf
    for row in rows:
        shifted = []
        d = 0.0
        for q, (s, lo, hi) in zip(row, joints, strict=True):
            v = s + (q - s + pi) % two_pi - pi
            if v - s > tie:
                v -= two_pi
            if v > hi:
                v -= two_pi
            elif v < lo:
                v += two_pi
            if not lo <= v <= hi:
                break
            d += (v - s) * (v - s)
            if d >= best_d:  # no nearer than the best so far: the rest cannot help
                break
            shifted.append(v)
        else:
            if d < best_d:
                best, best_d = shifted, d
    return None if best is None else np.array(best)


class ClosedFormIK(LevenbergMarquardtIK):
    """Pose IK from a closed form (see the module); the numeric solver for positions."""

    @abstractmethod
    def _branches(self, target: pin.SE3, seed: FloatArray) -> list[tuple[float, ...]]:
        """Every solution of target (base frame), in any multiple of 2 pi; seed breaks the
        ties a singularity leaves."""

    def _seed_decides(self, target: pin.SE3) -> bool:
        """Whether `_branches` took a joint from the seed (a singularity, where a joint is
        free), so that no branch from this seed does not mean none from another. False by
        default."""
        return False

    def _solve_pose(
        self, target: pin.SE3, seed: FloatArray, posture: FloatArray | None
    ) -> IKResult:
        # The template's guard measures the result by FK: that is the one accuracy check.
        lim = self.model.limits
        branches = self._branches(target, seed)
        q = nearest_within_limits(branches, seed, lim.lower, lim.upper)
        if q is not None:
            return IKResult(True, q, 0.0, 0.0, 1, 0, REASON_CONVERGED)
        if self._seed_decides(target):  # the seed's value of the free joint fits nowhere
            return super()._solve_pose(target, seed, posture)
        reason = (
            f"{REASON_UNREACHABLE}: all {len(branches)} solutions leave the joint limits"
            if branches
            else f"{REASON_UNREACHABLE}: out of reach"
        )
        return IKResult(False, seed, math.inf, math.inf, 1, 0, reason)

    def _path_step(self, target: pin.SE3, q: FloatArray, position_only: bool) -> IKResult:
        # Along a path: the branch nearest the last solution, measured by FK here since a
        # path's keys skip the template's guard (35-50 us against 90-130 for the numeric
        # step); the numeric step when that is no solution.
        if not position_only:
            lim, opts = self.model.limits, self.options
            qk = nearest_within_limits(self._branches(target, q), q, lim.lower, lim.upper)
            if qk is not None:
                position_error, rotation_error = pose_errors(self.model.fk(qk), target)
                if (
                    position_error <= opts.position_tolerance
                    and rotation_error <= opts.rotation_tolerance
                ):
                    return IKResult(
                        True, qk, position_error, rotation_error, 1, 0, REASON_CONVERGED
                    )
        return super()._path_step(target, q, position_only)


__all__ = ["HALF_TURN_TIE", "ClosedFormIK", "nearest_within_limits"]
