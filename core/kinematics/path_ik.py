"""IK along a dense Cartesian path, solved only at the waypoints its accuracy needs.

A skill's rollout has a waypoint every few milliseconds of its motion (about 1500 for the
benchmark's 2 s skill, which settles for longer): IK at every one cost 250 ms of a reach.
Here IK runs at key waypoints and the joints in between follow a cubic Hermite curve
through the keys' solutions, with the joint velocities the Jacobian gives for the path's
own velocity there (a curve that is right to third order, where a straight line in joint
space is right to first: a quarter of the keys for the same tolerance). Every waypoint is
then checked by FK against the path tolerance and the joint limits:

1. keys: the waypoints that Ramer-Douglas-Peucker keeps so that the chords between them (in
   position, and in rotation-matrix entries) stay within INITIAL_KEY_SPACING tolerances;
2. each key is solved from the previous key's solution (IKSolver._path_step); a joint jump
   above max_joint_step between keys with waypoints between them gets the middle waypoint
   as a new key, and only between neighbouring waypoints is it the branch switch that fails
   the path, as in IKSolver.solve_path;
3. a segment between keys with a waypoint off the path by more than the tolerance, or
   outside the joint limits, gets its worst waypoint as a new key, until none is off (at
   worst every waypoint is a key). A segment's curve depends on its two keys only, so only
   the segments a new key split are checked again, all of a round's at once.

Keys are met to the solver's own tolerances (the last waypoint, the reach's target, is a
key); every other waypoint is met within `tolerance`. A solver that solves a whole pose
path at once faster than that (`IKSolver._solve_dense`: the UR5's closed form, ~250
waypoints in a third of the keyed path's time) meets every waypoint to its own tolerances
instead.
"""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.kinematics.frames import FloatArray, pose_errors_many, rotation_logs
from robobasis.core.kinematics.ik import (
    REASON_CONVERGED,
    IKSolver,
    PathIKResult,
    joint_jump_reason,
)
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.polyline import simplified

PATH_TOLERANCE = (1e-4, 1e-3)
"""Largest position (m) and rotation (rad) error of a waypoint between keys."""
INITIAL_KEY_SPACING = 8.0
"""The first keys' chords stay within this many tolerances of the path: the Hermite curve
between keys is far closer to the path than the chord (measured on the benchmark's skill:
35-38 keys in all on the UR5 and Baxter where straight lines between keys needed 138-141)."""

LSTSQ_RCOND = 1e-9
"""Singular values below this fraction of the largest count as zero in a key's velocity."""
NORMAL_CONDITION = 1e8
"""Condition number of a key's Gram matrix J J^T (the square of J's) below which its
velocity comes from the normal equations (relative error ~1e-8 at the bound), above which
from the SVD."""


def in_tolerances(
    positions: FloatArray,
    rotations: FloatArray | None,
    tolerance: tuple[float, float] = PATH_TOLERANCE,
) -> FloatArray:
    """A path's samples in units of the tolerance, one row each: the positions, then (unless
    rotations is None) the rotation matrices' entries, which move by at most the angle."""
    position_tol, rotation_tol = tolerance
    features = positions / position_tol
    if rotations is None:
        return features
    return np.hstack([features, rotations.reshape(len(rotations), 9) / rotation_tol])


def solve_keyed_path(
    solver: IKSolver,
    positions: FloatArray,
    rotations: FloatArray | None,
    seed: FloatArray,
    *,
    max_joint_step: float = 0.25,
    tolerance: tuple[float, float] = PATH_TOLERANCE,
    times: ArrayLike | None = None,
) -> PathIKResult:
    """Joints for every waypoint, IK at the keys only (see the module), or at every
    waypoint where the solver solves a whole path at once in less time
    (`IKSolver._solve_dense`: a closed form with `_branches_many`, the UR5's).

    positions: N x 3 tool positions in the base frame; rotations: N x 3 x 3 tool rotations,
    or None for the position only; times: when the path passes each waypoint (increasing),
    for waypoints not evenly spaced in time (default: evenly). The curve between keys and
    its velocities at them follow that timing."""
    model = solver.model
    n = len(positions)
    if n == 0:
        return PathIKResult(True, np.zeros((0, model.dof)), None, REASON_CONVERGED)
    position_only = rotations is None
    at = np.arange(n, dtype=float) if times is None else _checked_times(times, n)
    start = np.clip(model.joint_vector(seed), model.limits.lower, model.limits.upper)
    if rotations is not None:
        poses = np.zeros((n, 4, 4))
        poses[:, :3, :3], poses[:, :3, 3], poses[:, 3, 3] = rotations, positions, 1.0
        dense = solver._solve_dense(poses, start, max_joint_step)
        if dense is not None:  # every waypoint solved exactly, in less time than the keys
            return dense
    features = in_tolerances(positions, rotations, tolerance)
    if rotations is None:
        rotations = np.broadcast_to(np.eye(3), (n, 3, 3))
    path = _Path(model, positions, rotations, position_only, tolerance, at)
    keys = set(simplified(at, features, INITIAL_KEY_SPACING).tolist())
    solved: dict[int, FloatArray] = {}
    joints = np.empty((n, model.dof))
    checked: set[tuple[int, int]] = set()  # segments (key, next key) found within tolerance
    while True:
        failure = _solve_keys(solver, path, start, keys, solved, max_joint_step)
        if isinstance(failure, PathIKResult):
            return failure
        if failure:  # keys were added between two that jumped: solve them first
            continue
        ordered = sorted(keys)
        joints[ordered] = [solved[k] for k in ordered]
        pairs = [
            (a, b) for a, b in itertools.pairwise(ordered) if b - a > 1 and (a, b) not in checked
        ]
        off = path.fill_and_check(joints, pairs, solved)
        checked.update(pair for pair in pairs if pair[0] not in off)
        if not off:
            return PathIKResult(True, joints, None, REASON_CONVERGED)
        keys.update(off.values())


def _checked_times(times: ArrayLike, n: int) -> FloatArray:
    """The waypoints' times as floats: one per waypoint, finite, each later than the last."""
    t = np.asarray(times, dtype=float)
    if t.shape != (n,):
        raise InvalidValue(f"a path of {n} waypoints needs {n} times, got shape {t.shape}")
    if not np.isfinite(t).all() or (np.diff(t) <= 0).any():
        raise InvalidValue("a path's times must be finite and increase from waypoint to waypoint")
    return t


class _Path:
    """The waypoints, their joint-space curve between keys, and its check."""

    def __init__(
        self,
        model: RobotModel,
        positions: FloatArray,
        rotations: FloatArray,
        position_only: bool,
        tolerance: tuple[float, float],
        times: FloatArray,
    ) -> None:
        self.model, self.positions, self.rotations = model, positions, rotations
        self.position_only, self.tolerance = position_only, tolerance
        self.times = times
        """The curve's parameter at each waypoint (its index, for an evenly timed path)."""
        self._velocities: dict[int, FloatArray] = {}

    def target(self, k: int) -> pin.SE3:
        """Waypoint k as a pose (built only for keys)."""
        return pin.SE3(np.array(self.rotations[k]), np.array(self.positions[k]))

    def velocities(self, keys: list[int], solved: dict[int, FloatArray]) -> FloatArray:
        """Joint velocity at each key, per unit of the path's time (per waypoint on an evenly
        timed path), solved at solved[k] (each key once, as a key is solved once): the
        least-squares (for a redundant arm, least-norm) solution of J dq = the path's
        velocity there, from the neighbouring waypoints. The new keys are solved together:
        their stacked Jacobians in one `least_squares`, lstsq's solution with its rcond."""
        new = sorted({k for k in keys if k not in self._velocities})
        if new:
            self._velocities.update(zip(new, self._solve_velocities(new, solved), strict=True))
        return np.array([self._velocities[k] for k in keys]).reshape(-1, self.model.dof)

    def _solve_velocities(self, keys: list[int], solved: dict[int, FloatArray]) -> FloatArray:
        n, at = len(self.positions), np.array(keys)
        before, after = np.maximum(at - 1, 0), np.minimum(at + 1, n - 1)
        span = self.times[after] - self.times[before]
        span = np.where(span > 0, span, 1.0)[:, None]  # 0 only on a one-waypoint path
        twist = (self.positions[after] - self.positions[before]) / span
        J = np.array([self.model.jacobian(solved[k]) for k in keys])
        if self.position_only:
            J = J[:, :3]
        else:
            turns = self.rotations[after] @ self.rotations[before].transpose(0, 2, 1)
            twist = np.hstack([twist, rotation_logs(turns) / span])
        return least_squares(J, twist)

    def fill_and_check(
        self,
        joints: FloatArray,
        segments: list[tuple[int, int]],
        solved: dict[int, FloatArray],
    ) -> dict[int, int]:
        """Write the cubic Hermite curve of each segment (key a, key b) into the joints
        between them, all segments at once; per segment with a waypoint outside the joint
        limits (the first such) or off the tolerance (the worst), a -> that waypoint."""
        if not segments:
            return {}
        a, b = (np.array(ends) for ends in zip(*segments, strict=True))
        counts = b - a - 1
        firsts = np.cumsum(counts) - counts  # each segment's first row
        segment = np.repeat(np.arange(len(segments)), counts)
        at = a[segment] + 1 + np.arange(counts.sum()) - firsts[segment]  # waypoint of a row
        times = self.times
        h = (times[b] - times[a])[segment, None]
        t = (times[at] - times[a][segment])[:, None] / h
        ends = a.tolist() + b.tolist()
        qa, qb = np.split(np.array([solved[k] for k in ends]), 2)
        va, vb = np.split(self.velocities(ends, solved), 2)
        t2, t3 = t * t, t * t * t
        curve = (
            (2 * t3 - 3 * t2 + 1) * qa[segment]
            + (t3 - 2 * t2 + t) * h * va[segment]
            + (3 * t2 - 2 * t3) * qb[segment]
            + (t3 - t2) * h * vb[segment]
        )
        joints[at] = curve
        lim = self.model.limits
        outside = ((curve < lim.lower) | (curve > lim.upper)).any(axis=1)
        score = np.full(len(at), np.inf)
        score[~outside] = _scores(
            self.model,
            curve[~outside],
            self.positions[at[~outside]],
            self.rotations[at[~outside]],
            self.position_only,
            self.tolerance,
        )
        worst = np.maximum.reduceat(score, firsts)
        off = {}
        for s in np.flatnonzero(worst > 1.0).tolist():
            rows = score[firsts[s] : firsts[s] + counts[s]]
            off[int(a[s])] = int(at[firsts[s] + int(np.argmax(rows))])  # the first at the worst
        return off


def least_squares(J: FloatArray, b: FloatArray) -> FloatArray:
    """Per row k, the least-squares (for more columns than rows, least-norm) solution of
    J[k] x = b[k] that lstsq gives with rcond LSTSQ_RCOND: K x n from J (K x m x n) and b
    (K x m).

    By the normal equations (the Gram matrix G of the smaller side, inverted as one
    stack: a quarter of the stacked SVD's time) where G's condition number is surely
    below NORMAL_CONDITION (||G|| ||G^-1|| in Frobenius norms bounds it): there every
    singular value is far above rcond, so lstsq's answer is the exact one, met to ~1e-8.
    The rows above it, or a stack with a singular G, go to the SVD."""
    wide = J.shape[1] <= J.shape[2]
    Jt = J.transpose(0, 2, 1)
    G = J @ Jt if wide else Jt @ J
    try:
        inverse = np.linalg.inv(G)
    except np.linalg.LinAlgError:
        return _svd_least_squares(J, b)
    bound = np.einsum("kij,kij->k", G, G) * np.einsum("kij,kij->k", inverse, inverse)
    if wide:
        x = (Jt @ (inverse @ b[:, :, None]))[:, :, 0]
    else:
        x = (inverse @ (Jt @ b[:, :, None]))[:, :, 0]
    poor = ~(bound < NORMAL_CONDITION**2)  # a NaN bound is poor too
    if poor.any():
        x[poor] = _svd_least_squares(J[poor], b[poor])
    return np.asarray(x)


def _svd_least_squares(J: FloatArray, b: FloatArray) -> FloatArray:
    """`least_squares` by the stacked SVD: singular values below LSTSQ_RCOND of each row's
    largest count as zero, as in lstsq."""
    u, sigma, vt = np.linalg.svd(J, full_matrices=False)
    kept = sigma > LSTSQ_RCOND * sigma[:, :1]  # relative to each key's largest
    inverse = np.where(kept, 1.0 / np.where(kept, sigma, 1.0), 0.0)
    along = np.einsum("kij,ki->kj", u, b) * inverse
    return np.asarray(np.einsum("kji,kj->ki", vt, along))


def _scores(
    model: RobotModel,
    joints: FloatArray,
    positions: FloatArray,
    rotations: FloatArray,
    position_only: bool,
    tolerance: tuple[float, float],
) -> FloatArray:
    """Per waypoint, the position error in units of its tolerance, or the rotation's if
    worse (> 1: off the path)."""
    if len(joints) == 0:
        return np.zeros(0)
    position_error, rotation_error = pose_errors_many(
        model.fk_many(joints), positions, None if position_only else rotations
    )
    score = position_error / tolerance[0]
    if rotation_error is not None:
        score = np.maximum(score, rotation_error / tolerance[1])
    return np.asarray(score)


def _solve_keys(
    solver: IKSolver,
    path: _Path,
    start: FloatArray,
    keys: set[int],
    solved: dict[int, FloatArray],
    max_joint_step: float,
) -> PathIKResult | bool:
    """Solve the keys not solved yet, in order; True if keys were added, a failed result if
    the path cannot be followed, else False."""
    previous, previous_key = start, -1
    for k in sorted(keys):
        if k in solved:
            previous, previous_key = solved[k], k
            continue
        result = solver._path_step(path.target(k), previous, path.position_only)
        if not result.success:
            return _failed(solved, k, len(start), result.reason)
        jump = float(np.max(np.abs(result.joints - previous)))
        if k > 0 and jump > max_joint_step:
            if k - previous_key > 1:
                keys.add((k + previous_key) // 2)
                return True
            return _failed(solved, k, len(start), joint_jump_reason(jump))
        solved[k] = np.asarray(result.joints)
        previous, previous_key = solved[k], k
    return False


def _failed(solved: dict[int, FloatArray], k: int, dof: int, reason: str) -> PathIKResult:
    """The failure at waypoint k, with the solutions of the keys before it."""
    before = [solved[j] for j in sorted(solved) if j < k]
    return PathIKResult(False, np.array(before).reshape(-1, dof), k, reason)


__all__ = [
    "INITIAL_KEY_SPACING",
    "NORMAL_CONDITION",
    "PATH_TOLERANCE",
    "in_tolerances",
    "least_squares",
    "solve_keyed_path",
]
