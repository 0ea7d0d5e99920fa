"""Fitting an object's centre from the points of its visible surface, given its known shape.

The camera sees only the near surface, whose centroid sits up to half the object's size in
front of the centre (16 mm for a 5 cm cube): a sphere of known radius or an upright cube of
known side is fitted instead.
"""

from __future__ import annotations

import math

import numpy as np
from robobasis.core.kinematics.frames import FloatArray


def fit_sphere(points: FloatArray, radius: float) -> tuple[FloatArray, float]:
    """Centre of a sphere of known radius through the points (camera frame: the centre lies
    behind the visible surface); Gauss-Newton from the surface centroid pushed back."""
    centroid = points.mean(axis=0)
    c = centroid + radius * centroid / np.linalg.norm(centroid)
    for _ in range(20):
        d = points - c
        dist = np.linalg.norm(d, axis=1)
        r = dist - radius
        J = -d / dist[:, None]
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        c = c + step
        if np.linalg.norm(step) < 1e-9:
            break
    return c, float(np.sqrt(np.mean((np.linalg.norm(points - c, axis=1) - radius) ** 2)))


_AXES = np.arange(3)

ITERATIONS = 15
"""Levenberg-Marquardt iterations of a cube fit in all."""
SETTLED_STEP = 1e-5
"""A step of the centre this small (m, far below the depth noise) ends a fit."""


def _box_distances(
    params: FloatArray,
    points: FloatArray,
    half: float,
    frame: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Signed distances (k x n) of the points to k upright boxes (params k x 4: centre c,
    yaw about up; frame: 3 x 3, columns x0, y0 = up x x0, up: the box's axes at yaw 0),
    and their Jacobians (k x n x 4) with respect to (c, yaw).

    Written for ~150 points, where numpy's per-call cost dominates: the k fits share every
    call, no boolean indexing, one where() per branch of the distance."""
    yaw = np.zeros((len(params), 3, 3))  # per fit, the turn about up
    yaw[:, 0, 0] = yaw[:, 1, 1] = np.cos(params[:, 3])
    yaw[:, 1, 0] = np.sin(params[:, 3])
    yaw[:, 0, 1] = -yaw[:, 1, 0]
    yaw[:, 2, 2] = 1.0
    axes = frame @ yaw  # per fit, columns: the box's axes in frame coordinates
    q = (points - params[:, None, :3]) @ axes  # local coordinates
    offset = q - np.clip(q, -half, half)  # from the box's nearest point; zero inside
    out_norm = np.sqrt(np.einsum("kni,kni->kn", offset, offset))
    is_out = out_norm > 0
    local = np.abs(q) - half
    nearest = np.argmax(local, axis=2)  # the nearest face, for a point inside
    # the gradient of the distance in local coordinates: along the offset outside, along
    # the nearest face's normal inside
    grad = np.where(
        is_out[:, :, None],
        offset / np.where(is_out, out_norm, 1.0)[:, :, None],
        (nearest[:, :, None] == _AXES) * np.sign(q),
    )
    jac = np.empty((*q.shape[:2], 4))
    jac[:, :, :3] = -(grad @ axes.transpose(0, 2, 1))
    jac[:, :, 3] = grad[:, :, 0] * q[:, :, 1] - grad[:, :, 1] * q[:, :, 0]  # dq/dyaw = (q1, -q0, 0)
    inside = np.maximum(np.maximum(local[:, :, 0], local[:, :, 1]), local[:, :, 2])
    return np.where(is_out, out_norm, inside), jac


class _CubeFits:
    """k Levenberg-Marquardt fits of an upright cube to the same points, stepped at once."""

    def __init__(
        self,
        params: FloatArray,
        points: FloatArray,
        half: float,
        frame: FloatArray,
    ) -> None:
        self.points, self.half, self.frame = points, half, frame
        self.params = params
        """k x 4: centre and yaw of each fit."""
        self.r, self.J = _box_distances(params, points, half, frame)
        self.cost = np.einsum("kn,kn->k", self.r, self.r)
        """k: sum of squared distances."""
        self.mu = np.full(len(params), 1e-6)
        self.settled = np.zeros(len(params), dtype=bool)
        """k: whether the fit stopped refining (a step under SETTLED_STEP, or no gain)."""

    def iterate(self, iterations: int) -> None:
        """Up to `iterations` steps, fewer once every fit has settled."""
        params, r, J, cost, mu, settled = (
            self.params,
            self.r,
            self.J,
            self.cost,
            self.mu,
            self.settled.copy(),
        )
        for _ in range(iterations):
            if settled.all():
                break
            H = J.transpose(0, 2, 1) @ J
            diagonal = np.einsum("kii->ki", H)  # a view: Marquardt's damping of the diagonal
            diagonal += mu[:, None] * (diagonal + 1e-12)
            step = np.linalg.solve(H, -(r[:, None, :] @ J).transpose(0, 2, 1))[:, :, 0]
            trial = params + step
            r2, J2 = _box_distances(trial, self.points, self.half, self.frame)
            cost2 = np.einsum("kn,kn->k", r2, r2)
            better = (cost2 < cost) & ~settled
            gain = (cost - cost2) / np.maximum(cost, 1e-300)
            moved = np.sqrt(np.einsum("ki,ki->k", step[:, :3], step[:, :3]))
            params = np.where(better[:, None], trial, params)
            r = np.where(better[:, None], r2, r)
            J = np.where(better[:, None, None], J2, J)
            cost = np.where(better, cost2, cost)
            mu = np.where(better, mu * 0.3, np.where(settled, mu, mu * 10))
            settled |= better & ((moved < SETTLED_STEP) | (gain < 1e-6))
        self.params, self.r, self.J, self.cost, self.mu, self.settled = (
            params,
            r,
            J,
            cost,
            mu,
            settled,
        )


_X = np.array([1.0, 0.0, 0.0])


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """a x b of two 3-vectors (np.cross costs 20 us on them)."""
    (a0, a1, a2), (b0, b1, b2) = a.tolist(), b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def fit_upright_cube(points: FloatArray, side: float, up: FloatArray) -> tuple[FloatArray, float]:
    """Centre of a cube of known side standing upright (one axis along `up`, camera frame):
    Levenberg-Marquardt on the box's signed distance over the centre and the yaw, from two
    yaws 45 degrees apart (the points' spread gives the yaw modulo 90 degrees, not which of
    the two diagonals it is), both stepped at once to the end: the lower cost wins. (Picking
    the better start after a few iterations saved a third of the time but ended some fits in
    another minimum, up to 2.5 mm away, as often for the worse as for the better; the demo's
    largest UR5 error went from 2.29 to 2.99 mm.)"""
    half = side / 2
    centroid = points.mean(axis=0)
    view = centroid / np.linalg.norm(centroid)
    x0 = _cross(up, view)
    x0 = x0 / np.linalg.norm(x0) if np.linalg.norm(x0) > 1e-6 else _cross(up, _X)
    x0 = x0 / np.linalg.norm(x0)
    frame = np.column_stack([x0, _cross(up, x0), up])
    # the horizontal spread of the points gives the yaw modulo 90 degrees
    flat = points - np.outer(points @ up, up)
    flat -= flat.mean(axis=0)
    _, _, vt = np.linalg.svd(flat, full_matrices=False)
    yaw0 = math.atan2(vt[0] @ frame[:, 1], vt[0] @ x0) % (math.pi / 2)
    starts = np.empty((2, 4))
    starts[:, :3] = centroid + half * view
    starts[:, 3] = (yaw0, yaw0 + math.pi / 4)
    fits = _CubeFits(starts, points, half, frame)
    fits.iterate(ITERATIONS)
    best = int(np.argmin(fits.cost))
    return fits.params[best, :3], math.sqrt(float(fits.cost[best]) / len(points))
