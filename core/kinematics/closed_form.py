"""IK solvers with a closed form: every branch of a pose at once, the one nearest the seed
inside the limits, the numeric solver for what the closed form does not cover.

A subclass gives the branches of a pose (`_branches`); the template picks among them for a
single solve (`solve_pose`, whose guard then measures the result by FK) and along a path
(`solve_path` and the keyed path, stepped by the branch nearest the last solution: the
continuous one). Position-only targets go to the numeric solver, and so does a pose at a
singularity where the seed's value of the free joint fits no branch (`_seed_decides`). A
subclass that also gives the branches of many poses at once (`_branches_many`) has a whole
path solved together (`_solve_dense`): the picks are chained in numpy (`chained_nearest`),
not one waypoint after another in Python.
"""

from __future__ import annotations

import math
from abc import abstractmethod

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from robobasis.core.kinematics.frames import FloatArray, pose_errors, pose_errors_many
from robobasis.core.kinematics.ik import (
    REASON_CONVERGED,
    REASON_UNREACHABLE,
    IKResult,
    LevenbergMarquardtIK,
    PathIKResult,
    joint_jump_reason,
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
    same distance: it turns the negative way, whatever the rounding of its value says.
    Each joint's value is its branch's plus n times 2 pi, so that the same branch and
    shifts give the same value to the bit from any seed (`chained_nearest` relies on it)."""
    # Python floats, the constants and each joint's (seed, lower, upper) bound once: the
    # loop runs up to 8 x 7 times per solve (16 -> 12 us on 8 UR5 branches).
    joints = list(zip(seed.tolist(), lower.tolist(), upper.tolist(), strict=True))
    rows = branches.tolist() if isinstance(branches, np.ndarray) else branches
    two_pi, tie = TWO_PI, math.pi - HALF_TURN_TIE
    best: list[float] | None = None
    best_d = math.inf
    for row in rows:
        shifted = []
        d = 0.0
        for q, (s, lo, hi) in zip(row, joints, strict=True):
            n = ((s - q) / two_pi + 0.5) // 1.0  # the turns that bring q within pi of s
            v = q + n * two_pi
            if v - s > tie:
                n -= 1.0
                v = q + n * two_pi
            if v > hi:
                v = q + (n - 1.0) * two_pi
            elif v < lo:
                v = q + (n + 1.0) * two_pi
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


def nearest_within_limits_many(
    branches: FloatArray, seeds: FloatArray, lower: FloatArray, upper: FloatArray
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """`nearest_within_limits` of each row at once: branches K x B x n (a NaN row: a branch
    that does not exist), seeds K x n. The picks (K x n, NaN where no branch fits) and
    whether one fits. The scalar's arithmetic, operation for operation: the same picks to
    the bit."""
    s = seeds[:, None, :]
    with np.errstate(invalid="ignore"):  # NaN branches stay NaN and fit nowhere
        n = np.floor((s - branches) / TWO_PI + 0.5)
        n -= branches + n * TWO_PI - s > math.pi - HALF_TURN_TIE
        v = branches + n * TWO_PI
        n -= v > upper
        n += v < lower
        v = branches + n * TWO_PI
        gap = v - s
        gap *= gap
        gap[(v < lower) | (v > upper)] = math.inf  # a joint outside: its branch does not fit
        d = gap[:, :, 0].copy()  # summed joint by joint, in the scalar's order
        for j in range(1, gap.shape[2]):
            d += gap[:, :, j]
    d[np.isnan(d)] = math.inf  # a branch that does not exist
    best = np.argmin(d, axis=1)  # the first of equals, as the scalar's strict <
    rows = np.arange(len(d))
    found = np.isfinite(d[rows, best])
    picks = v[rows, best]
    picks[~found] = math.nan
    return picks, found


def chained_nearest(
    branches: FloatArray, seed: FloatArray, lower: FloatArray, upper: FloatArray
) -> FloatArray:
    """Along a path: row k's `nearest_within_limits` from row k-1's pick, row 0's from the
    seed, as far as every row has a pick (L x n, L <= K rows of branches K x B x n; row L,
    if any, has no branch that fits).

    Speculated, then checked, a round at a time: every row is first picked from the
    round's start (where the path stays within half a turn of it, and its nearest branch
    stays the nearest, those are the chained picks), then from the row before's guess.
    Where the two agree to the bit, the guess before was the chained pick (by induction
    from the start, which is exact), so the agreeing rows and the first that disagrees are
    the chained picks; the next round starts after them."""
    picks: list[FloatArray] = []
    previous = seed
    start, count = 0, len(branches)
    while start < count:
        rest = branches[start:]
        from_start = np.broadcast_to(previous, (len(rest), len(previous)))
        guess, _ = nearest_within_limits_many(rest, from_start, lower, upper)
        chained, found = nearest_within_limits_many(
            rest, np.vstack([previous[None], guess[:-1]]), lower, upper
        )
        agree = (guess == chained).all(axis=1)  # a NaN (no pick) never agrees
        settled = len(rest) if agree.all() else int(np.argmin(agree))
        stuck = settled < len(rest) and not found[settled]  # no branch fits that row
        if settled < len(rest) and not stuck:
            settled += 1  # picked from the row before's guess, which was exact
        picks.append(chained[:settled])
        start += settled
        if stuck:
            break
        previous = chained[settled - 1]
    return np.concatenate(picks) if picks else np.zeros((0, len(seed)))


class ClosedFormIK(LevenbergMarquardtIK):
    """Pose IK from a closed form (see the module); the numeric solver for positions."""

    @abstractmethod
    def _branches(self, target: pin.SE3, seed: FloatArray) -> list[tuple[float, ...]]:
        """Every solution of target (base frame), in any multiple of 2 pi; seed breaks the
        ties a singularity leaves."""

    def _branches_many(self, targets: FloatArray) -> FloatArray | None:
        """Every solution of each target (N x 4 x 4, base frame) as N x B x dof, a NaN row
        for a branch a target does not have, and all of a target's rows NaN where the
        seed would break a tie (a singularity: `_branches` decides it). None (the
        default): no such form, the targets are solved one at a time."""
        return None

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

    def _solve_dense(
        self, poses: FloatArray, seed: FloatArray, max_joint_step: float
    ) -> PathIKResult | None:
        # A closed form solves every waypoint of a skill's path (~250) in the time the keys
        # (~35), their velocities and the curves' check took: and each one exactly.
        chain = self._chained(poses, seed)
        if chain is None:
            return None
        joints, failure = chain
        jumps = np.abs(np.diff(np.vstack([seed[None], joints]), axis=0)).max(axis=1)
        jumps[:1] = 0.0  # the first waypoint may be as far from the seed as it is
        over = np.flatnonzero(jumps > max_joint_step)
        if over.size:
            k = int(over[0])
            return PathIKResult(False, joints[:k], k, joint_jump_reason(float(jumps[k])))
        if failure is not None:
            return PathIKResult(False, joints, len(joints), failure.reason)
        return PathIKResult(True, joints, None, REASON_CONVERGED)

    def _chained(
        self, poses: FloatArray, q: FloatArray
    ) -> tuple[FloatArray, IKResult | None] | None:
        """`_path_step` along the poses (N x 4 x 4), each from the one before's solution:
        the solutions (L x dof) up to the first waypoint that fails, and its result (None
        if none did). The closed form of all the poses at once, the picks chained in numpy
        and measured by one batched FK; a waypoint the batch cannot settle (no branch fits,
        FK off, a singularity) is `_path_step`'s, and the batch goes on after it. None: no
        `_branches_many`."""
        branches = self._branches_many(poses)
        if branches is None:
            return None
        lim, opts, dof = self.model.limits, self.options, self.model.dof
        joints: list[FloatArray] = []
        failure = None
        done = 0
        while done < len(poses):
            picks = chained_nearest(branches[done:], q, lim.lower, lim.upper)
            if len(picks):
                position_error, rotation_error = pose_errors_many(
                    self.model.fk_many(picks),
                    poses[done : done + len(picks), :3, 3],
                    poses[done : done + len(picks), :3, :3],
                )
                assert rotation_error is not None  # a pose target has a rotation
                met = (position_error <= opts.position_tolerance) & (
                    rotation_error <= opts.rotation_tolerance
                )
                kept = len(picks) if met.all() else int(np.argmin(met))
                joints.append(picks[:kept])
                done += kept
                if kept:
                    q = picks[kept - 1]
            if done == len(poses):
                break
            step = self._path_step(pin.SE3(poses[done]), q, False)
            if not step.success:
                failure = step
                break
            joints.append(step.joints[None])
            done += 1
            q = step.joints
        return (np.concatenate(joints).reshape(-1, dof) if joints else np.zeros((0, dof))), failure


__all__ = [
    "HALF_TURN_TIE",
    "ClosedFormIK",
    "chained_nearest",
    "nearest_within_limits",
    "nearest_within_limits_many",
]
