"""Fitting an object's centre from the points of its visible surface, given its known shape.

The camera sees only the near surface, whose centroid sits up to half the object's size in
front of the centre (16 mm for a 5 cm cube): a sphere of known radius or an upright cube of
known side is fitted instead.
"""

from __future__ import annotations

import math

import numpy as np
from robobasis.core._lapack import lapack
from robobasis.core.kinematics.frames import FloatArray


def _median(values: FloatArray) -> FloatArray:
    """np.median along the first axis, exactly (the mean of the middle two of an even
    count), by one partial sort: np.median's own checks cost 25-50 us a call on a blob.
    The columns of an n x 3 blob are sorted as the rows of their own transposed copy, whose
    values lie next to each other (15 us on a thousand points against 22 in place)."""
    n = len(values)
    lower, upper = (n - 1) // 2, n // 2
    if values.ndim == 1:
        middle = np.partition(values, [lower, upper])
        return np.asarray((middle[lower] + middle[upper]) / 2)
    columns = np.array(values.T, order="C")  # always a copy: partitioned in place
    columns.partition([lower, upper], axis=1)
    return np.asarray((columns[:, lower] + columns[:, upper]) / 2)


def _centroid(points: FloatArray) -> FloatArray:
    """The mean of the rows of points (n x 3), by one matrix-vector product: np.mean along
    the first axis costs 17-25 us on a blob of a thousand points, the product 2-4 us (the
    same to rounding, 2e-16 m)."""
    n = len(points)
    if n == 0:
        return np.full(points.shape[1:], math.nan)
    return np.asarray(np.full(n, 1.0 / n).dot(points))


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


ITERATIONS = 15
"""Levenberg-Marquardt iterations of a cube fit in all."""
SETTLED_STEP = 1e-5
"""A step of the centre this small (m, far below the depth noise) is a fit's last, taken
without evaluating the distances again. Not more:
at 1e-4 a fit of the test cell's yellow cube stopped 1.7 mm short of its minimum, still
creeping toward it in steps under 0.1 mm (fits elsewhere took one evaluation fewer)."""


def _box_distances(
    params: FloatArray, columns: FloatArray, half: float
) -> tuple[FloatArray, FloatArray]:
    """Signed distances (k x n) of n points to k upright boxes, and their Jacobians
    (k x 4 x n) with respect to the box's (c, yaw). All in the fit's frame (x0, y0, up):
    columns (3 x n) the points, params (k x 4) each box's centre c and its yaw about up.

    Written for ~150 points, where numpy's per-call cost dominates: the k fits share every
    call, the frame's rotation is left out (the points are turned into it once per fit),
    each box's yaw turns the points in one matrix product, no boolean indexing, one where()
    per branch of the distance."""
    turns = []  # k x 3 x 3: the world-to-box rotation, -yaw about up
    for yaw in params[:, 3].tolist():
        c, s = math.cos(yaw), math.sin(yaw)
        turns.append(((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0)))
    turn = np.array(turns)
    q = turn @ (columns - params[:, :3, None])  # k x 3 x n: the points in the box's axes
    beyond = np.abs(q)
    beyond -= half  # per axis: how far beyond the faces (negative inside)
    excess = np.maximum(beyond, 0.0)
    out_norm = np.sqrt(np.einsum("kin,kin->kn", excess, excess))
    is_out = out_norm > 0
    # two maximums of k x n, not numpy's slower reduction along the middle axis
    nearest = np.maximum(np.maximum(beyond[:, 0], beyond[:, 1]), beyond[:, 2])
    distance = np.where(is_out, out_norm, nearest)
    # the gradient of the distance in the box's axes: along the offset from the box outside,
    # along the nearest face's normal inside
    grad = np.copysign(
        np.where(
            is_out[:, None],
            excess / np.where(is_out, out_norm, 1.0)[:, None],
            beyond == nearest[:, None],
        ),
        q,
    )
    jac = np.empty((len(params), 4, columns.shape[1]))
    np.matmul(turn.transpose(0, 2, 1), grad, out=jac[:, :3])
    np.negative(jac[:, :3], out=jac[:, :3])  # d/dc = -(grad turned back by yaw)
    np.multiply(grad[:, 0], q[:, 1], out=jac[:, 3])  # dq/dyaw = (q1, -q0, 0)
    jac[:, 3] -= grad[:, 1] * q[:, 0]
    return distance, jac


def _damped_steps(J: FloatArray, r: FloatArray, mu: list[float]) -> FloatArray:
    """The k fits' Levenberg-Marquardt steps (k x 4): (H + mu diag(H)) step = -J r with
    H = J J^T. One fit (the footprint start's) is solved by LAPACK's Cholesky solve called
    directly (10 us a step against 19 for numpy's solve), k fits by numpy's stacked solve."""
    if len(J) == 1:
        J0 = J[0]
        H = J0.dot(J0.T)
        diagonal = H.reshape(-1)[::5]  # a view: Marquardt's damping of the diagonal
        diagonal += mu[0] * (diagonal + 1e-12)
        gradient = J0.dot(r[0])
        _, step, info = lapack()[1](H, np.negative(gradient, out=gradient))
        if info == 0:
            return np.asarray(step)[None]
        # not positive definite to rounding (a NaN point, or no point constraining some
        # parameter at mu = 0): numpy's general solve, which raises when it is singular
        return np.linalg.solve(H, gradient)[None]
    H = J @ J.transpose(0, 2, 1)
    diagonal = H.reshape(len(H), -1)[:, ::5]
    diagonal += np.array(mu)[:, None] * (diagonal + 1e-12)
    return np.asarray(np.linalg.solve(H, -(J @ r[:, :, None]))[:, :, 0])


class _CubeFits:
    """k Levenberg-Marquardt fits of an upright cube to the same points, stepped at once
    (in the fit's frame: see _box_distances)."""

    def __init__(self, params: FloatArray, columns: FloatArray, half: float) -> None:
        self.columns, self.half = columns, half
        self.params = params
        """k x 4: centre and yaw of each fit."""
        self.r, self.J = _box_distances(params, columns, half)
        self.cost = np.einsum("kn,kn->k", self.r, self.r)
        """k: sum of squared distances."""
        self.mu = np.full(len(params), 1e-6)
        self.settled = np.zeros(len(params), dtype=bool)
        """k: whether the fit stopped refining (a step under SETTLED_STEP, or no gain)."""

    def iterate(self, iterations: int) -> None:
        """Up to `iterations` steps, fewer once every fit has settled. The k fits' damping
        and stopping are kept in Python lists (k is 2: numpy's per-call cost is most of an
        iteration), and a step that improves every fit is taken without blending."""
        params, r, J, cost = self.params, self.r, self.J, self.cost
        mu, settled = self.mu.tolist(), self.settled.tolist()
        for _ in range(iterations):
            if all(settled):
                break
            step = _damped_steps(J, r, mu)
            # A step of the centre under SETTLED_STEP is its fit's last, taken untried: the
            # distances are not evaluated again for it (4-5 % of a frame's detection), so
            # the cost kept is the one before it. Near the minimum such a step is most of
            # the way left: stopping short of it ended fits up to 0.013 mm away.
            moved = np.einsum("ki,ki->k", step[:, :3], step[:, :3]).tolist()
            last = [
                not done and squared < SETTLED_STEP**2
                for done, squared in zip(settled, moved, strict=True)
            ]
            if any(last):
                params = params + step * np.array(last, dtype=float)[:, None]
                settled = [done or end for done, end in zip(settled, last, strict=True)]
                if all(settled):
                    break
            trial = params + step
            r2, J2 = _box_distances(trial, self.columns, self.half)
            cost2 = np.einsum("kn,kn->k", r2, r2)
            better = []
            for i, (old, new) in enumerate(zip(cost.tolist(), cost2.tolist(), strict=True)):
                improved = new < old and not settled[i]
                better.append(improved)
                if improved:
                    mu[i] *= 0.3
                    settled[i] = (old - new) / max(old, 1e-300) < 1e-6
                elif not settled[i]:
                    mu[i] *= 10
            if all(better):
                params, r, J, cost = trial, r2, J2, cost2
            elif any(better):
                taken = np.array(better)
                params = np.where(taken[:, None], trial, params)
                r = np.where(taken[:, None], r2, r)
                J = np.where(taken[:, None, None], J2, J)
                cost = np.where(taken, cost2, cost)
        self.params, self.r, self.J, self.cost = params, r, J, cost
        self.mu, self.settled = np.array(mu), np.array(settled)


_X = np.array([1.0, 0.0, 0.0])


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """a x b of two 3-vectors (np.cross costs 20 us on them)."""
    (a0, a1, a2), (b0, b1, b2) = a.tolist(), b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


FOOTPRINT_TOLERANCE = 0.3
"""How far (a fraction of the side) the points' footprint may be from the cube's square and
still give the fit its start (depth noise widens it by up to a quarter here)."""


def fit_upright_cube(points: FloatArray, side: float, up: FloatArray) -> tuple[FloatArray, float]:
    """Centre of a cube of known side standing upright (one axis along `up`, camera frame):
    Levenberg-Marquardt on the box's signed distance over the centre and the yaw.

    The start: seen from above, the top face and the side faces all project onto the cube's
    square footprint, so the points' smallest enclosing rectangle (across the plane normal
    to up) gives the centre's horizontal position and the yaw modulo 90 degrees, which is
    all of a cube's yaw; the top face's height (the median of the points within a fifth of
    the side below the highest), less half the side, gives its height. One fit from there
    ends after 4 evaluations of the distances on the bench's frames. When the footprint is
    not that square (a cube cut off by the image's edge or hidden in part), the fit starts
    from the surface centroid pushed back, with two yaws 45 degrees apart (the points'
    spread gives the yaw modulo 90 degrees, not which of the two diagonals it is), both
    stepped at once to the end: the lower cost wins. (Two such fits took about 8
    evaluations each; picking the better start after a few iterations had saved a third but
    ended fits up to 2.5 mm away. The footprint start ends where they do, to 0.02 mm, on a
    cube seen whole.)"""
    import cv2  # here: loaded already by any frame detection; a fit alone pays it once

    half = side / 2
    centroid = _centroid(points)
    view = centroid / np.linalg.norm(centroid)
    x0 = _cross(up, view)
    x0 = x0 / np.linalg.norm(x0) if np.linalg.norm(x0) > 1e-6 else _cross(up, _X)
    x0 = x0 / np.linalg.norm(x0)
    frame = np.column_stack([x0, _cross(up, x0), up])
    columns = frame.T @ points.T  # 3 x n: the points in the fit's frame
    (cx, cy), sides, angle = cv2.minAreaRect(np.ascontiguousarray(columns[:2].T, np.float32))
    if max(abs(s - side) for s in sides) <= FOOTPRINT_TOLERANCE * side:
        yaw = math.radians(angle) % (math.pi / 2)
        heights = columns[2]
        top = float(_median(heights[heights > heights.max() - 0.2 * side]))
        starts = np.array([[cx, cy, top - half, yaw]])
    else:
        flat = columns[:2] - columns[:2].mean(axis=1, keepdims=True)
        _, _, vt = np.linalg.svd(flat.T, full_matrices=False)
        yaw0 = math.atan2(vt[0, 1], vt[0, 0]) % (math.pi / 2)
        starts = np.empty((2, 4))
        starts[:, :3] = frame.T @ (centroid + half * view)
        starts[:, 3] = (yaw0, yaw0 + math.pi / 4)
    fits = _CubeFits(starts, columns, half)
    fits.iterate(ITERATIONS)
    best = int(np.argmin(fits.cost))
    return frame @ fits.params[best, :3], math.sqrt(float(fits.cost[best]) / len(points))
