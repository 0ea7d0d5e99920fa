"""Fitting an object's centre from the points of its visible surface, given its known shape.

The camera sees only the near surface, whose centroid sits up to half the object's size in
front of the centre (16 mm for a 5 cm cube): a sphere of known radius or an upright cube of
known side is fitted instead.
"""

from __future__ import annotations

import math

import numpy as np
from robobasis.core.kinematics.frames import FloatArray

GOOD_FIT_RMS = 1.5e-3
"""A cube fit this close to the points (m, about the Kinect's noise) needs no second start."""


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


def _box_distance(
    params: FloatArray, points: FloatArray, half: float, up: FloatArray, x0: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Signed distances of the points to an upright box (centre c, yaw about up), and their
    Jacobian with respect to (c, yaw)."""
    c, yaw = params[:3], params[3]
    y0 = np.cross(up, x0)
    ca, sa = math.cos(yaw), math.sin(yaw)
    axes = np.column_stack([ca * x0 + sa * y0, -sa * x0 + ca * y0, up])  # box axes, frame coords
    q = (points - c) @ axes  # local coordinates
    dq_dyaw = np.column_stack([q[:, 1], -q[:, 0], np.zeros(len(q))])
    local = np.abs(q) - half
    sign = np.sign(q)
    outside = np.maximum(local, 0.0)
    out_norm = np.linalg.norm(outside, axis=1)
    is_out = out_norm > 0
    # gradient of the distance with respect to the local coordinates
    grad = np.zeros_like(q)
    grad[is_out] = sign[is_out] * outside[is_out] / out_norm[is_out, None]
    inner = ~is_out
    k = np.argmax(local[inner], axis=1)
    rows = np.flatnonzero(inner)
    grad[rows, k] = sign[rows, k]
    distance = np.where(is_out, out_norm, local.max(axis=1))
    jac = np.column_stack([-(grad @ axes.T), np.sum(grad * dq_dyaw, axis=1)])
    return distance, jac


def fit_upright_cube(points: FloatArray, side: float, up: FloatArray) -> tuple[FloatArray, float]:
    """Centre of a cube of known side standing upright (one axis along `up`, camera frame):
    Levenberg-Marquardt on the box's signed distance over the centre and the yaw."""
    half = side / 2
    centroid = points.mean(axis=0)
    view = centroid / np.linalg.norm(centroid)
    x0 = np.cross(up, view)
    x0 = x0 / np.linalg.norm(x0) if np.linalg.norm(x0) > 1e-6 else np.cross(up, [1.0, 0.0, 0.0])
    x0 = x0 / np.linalg.norm(x0)
    # the horizontal spread of the points gives the yaw modulo 90 degrees
    flat = points - np.outer(points @ up, up)
    flat -= flat.mean(axis=0)
    _, _, vt = np.linalg.svd(flat, full_matrices=False)
    yaw0 = math.atan2(vt[0] @ np.cross(up, x0), vt[0] @ x0) % (math.pi / 2)
    best: tuple[float, FloatArray] | None = None
    for yaw in (yaw0, yaw0 + math.pi / 4):
        params = np.append(centroid + half * view, yaw)
        mu = 1e-6
        r, J = _box_distance(params, points, half, up, x0)
        cost = float(r @ r)
        for _ in range(15):
            H = J.T @ J
            step = np.linalg.solve(H + mu * np.diag(np.diag(H) + 1e-12), -J.T @ r)
            trial = params + step
            r2, J2 = _box_distance(trial, points, half, up, x0)
            cost2 = float(r2 @ r2)
            if cost2 < cost:
                gain = (cost - cost2) / cost
                params, r, J, cost, mu = trial, r2, J2, cost2, mu * 0.3
                # a micrometre is far below the depth noise: stop refining there
                if np.linalg.norm(step[:3]) < 1e-6 or gain < 1e-6:
                    break
            else:
                mu *= 10
        if best is None or cost < best[0]:
            best = (cost, params)
        if math.sqrt(cost / len(points)) < GOOD_FIT_RMS:  # no need to try the other yaw
            break
    assert best is not None
    return best[1][:3], float(np.sqrt(best[0] / len(points)))
