"""IK along a dense Cartesian path, solved only at the waypoints its accuracy needs.

A skill's rollout has a waypoint every few milliseconds of its motion (about 1500 for the
benchmark's 2 s skill, which settles for longer): IK at every one cost 250 ms of a reach.
Here IK runs at key waypoints, the joints in between are interpolated linearly (as the
executor interpolates joint waypoints), and every waypoint is then checked by FK against
the path tolerance:

1. keys: the waypoints that Ramer-Douglas-Peucker keeps so that the chords between them (in
   position, and in rotation-matrix entries) stay within half the tolerance;
2. each key is solved from the previous key's solution (IKSolver._path_step); a joint jump
   above max_joint_step between keys with waypoints between them gets the middle waypoint
   as a new key, and only between neighbouring waypoints is it the branch switch that fails
   the path, as in IKSolver.solve_path;
3. a segment with a waypoint off the path by more than the tolerance gets its worst
   waypoint as a new key, until none is off (at worst every waypoint is a key).

Keys are met to the solver's own tolerances (the last waypoint, the reach's target, is a
key); every other waypoint is met within `tolerance`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.ik import REASON_CONVERGED, IKSolver, PathIKResult
from robobasis.core.kinematics.polyline import simplified

PATH_TOLERANCE = (1e-4, 1e-3)
"""Largest position (m) and rotation (rad) error of a waypoint between keys."""


def solve_keyed_path(
    solver: IKSolver,
    positions: FloatArray,
    rotations: FloatArray | None,
    seed: FloatArray,
    *,
    max_joint_step: float = 0.25,
    tolerance: tuple[float, float] = PATH_TOLERANCE,
) -> PathIKResult:
    """Joints for every waypoint, IK at the keys only (see the module).

    positions: N x 3 tool positions in the base frame; rotations: N x 3 x 3 tool rotations,
    or None for the position only."""
    model = solver.model
    n = len(positions)
    if n == 0:
        return PathIKResult(True, np.zeros((0, model.dof)), None, REASON_CONVERGED)
    position_only = rotations is None
    position_tol, rotation_tol = tolerance
    features = positions / position_tol
    if rotations is not None:
        features = np.hstack([features, rotations.reshape(n, 9) / rotation_tol])
    else:
        rotations = np.broadcast_to(np.eye(3), (n, 3, 3))
    targets = _Targets(positions, rotations)
    keys = set(simplified(np.arange(n, dtype=float), features, 0.5).tolist())
    start = np.clip(model.joint_vector(seed), model.limits.lower, model.limits.upper)
    solved: dict[int, FloatArray] = {}
    while True:
        failure = _solve_keys(solver, targets, start, keys, solved, position_only, max_joint_step)
        if isinstance(failure, PathIKResult):
            return failure
        if failure:  # keys were added between two that jumped: solve them first
            continue
        ordered = np.array(sorted(keys))
        joints = _interpolated(ordered, np.array([solved[k] for k in ordered]), n)
        off = _worst_off_path(
            model.fk, joints, positions, rotations, ordered, position_only, tolerance
        )
        if not off:
            return PathIKResult(True, joints, None, REASON_CONVERGED)
        keys.update(off)


class _Targets:
    """The waypoints as poses, each built when first asked for (only keys are)."""

    def __init__(self, positions: FloatArray, rotations: FloatArray) -> None:
        self._positions, self._rotations = positions, rotations

    def __getitem__(self, k: int) -> pin.SE3:
        return pin.SE3(np.array(self._rotations[k]), np.array(self._positions[k]))


def _solve_keys(
    solver: IKSolver,
    targets: _Targets,
    start: FloatArray,
    keys: set[int],
    solved: dict[int, FloatArray],
    position_only: bool,
    max_joint_step: float,
) -> PathIKResult | bool:
    """Solve the keys not solved yet, in order; True if keys were added, a failed result if
    the path cannot be followed, else False."""
    previous, previous_key = start, -1
    for k in sorted(keys):
        if k in solved:
            previous, previous_key = solved[k], k
            continue
        result = solver._path_step(targets[k], previous, position_only)
        if not result.success:
            return _failed(solved, k, len(start), result.reason)
        jump = float(np.max(np.abs(result.joints - previous)))
        if k > 0 and jump > max_joint_step:
            if k - previous_key > 1:
                keys.add((k + previous_key) // 2)
                return True
            return _failed(
                solved,
                k,
                len(start),
                f"joint jump of {jump:.3f} rad (a singularity or a joint limit on the way)",
            )
        solved[k] = np.asarray(result.joints)
        previous, previous_key = solved[k], k
    return False


def _failed(solved: dict[int, FloatArray], k: int, dof: int, reason: str) -> PathIKResult:
    """The failure at waypoint k, with the solutions of the keys before it."""
    before = [solved[j] for j in sorted(solved) if j < k]
    return PathIKResult(False, np.array(before).reshape(-1, dof), k, reason)


def _interpolated(keys: np.ndarray, key_joints: FloatArray, n: int) -> FloatArray:
    """Joints at every waypoint 0..n-1, linear between the keys' solutions."""
    at = np.arange(n, dtype=float)
    return np.column_stack(
        [np.interp(at, keys, key_joints[:, j]) for j in range(key_joints.shape[1])]
    )


def _worst_off_path(
    fk: Callable[[FloatArray], pin.SE3],
    joints: FloatArray,
    positions: FloatArray,
    rotations: FloatArray,
    keys: np.ndarray,
    position_only: bool,
    tolerance: tuple[float, float],
) -> list[int]:
    """Per segment between keys with a waypoint outside the tolerance, the worst waypoint."""
    between = np.setdiff1d(np.arange(len(joints)), keys)
    if between.size == 0:
        return []
    reached = np.array([fk(q).homogeneous for q in joints[between]])  # one array per pose
    gap = reached[:, :3, 3] - positions[between]
    # worst first: the position error in units of its tolerance, or the rotation's
    score = np.sqrt(np.einsum("ij,ij->i", gap, gap)) / tolerance[0]
    if not position_only:
        relative = reached[:, :3, :3].transpose(0, 2, 1) @ rotations[between]
        cos = np.clip((np.trace(relative, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
        score = np.maximum(score, np.arccos(cos) / tolerance[1])
    segment = np.searchsorted(keys, between)  # waypoints between keys[s - 1] and keys[s]
    worst: dict[int, tuple[float, int]] = {}
    for s, value, k in zip(segment.tolist(), score.tolist(), between.tolist(), strict=True):
        if value > 1.0 and value > worst.get(s, (0.0, -1))[0]:
            worst[s] = (value, k)
    return [k for _, k in worst.values()]


__all__ = ["PATH_TOLERANCE", "solve_keyed_path"]
