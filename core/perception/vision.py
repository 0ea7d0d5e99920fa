"""Finding a colored object in an RGB-D frame: HSV mask, blobs, 3-D points, shape fit.

The mask comes from OpenCV (cvtColor + inRange: 0.75 ms per 640 x 480 frame against 40-55 ms
in numpy). Points come from the depth, outliers go by median absolute deviation, and the
object's centre is fitted with its known shape: the camera sees only the near surface, whose
centroid sits up to half the object's size in front of the centre (16 mm for a 5 cm cube).
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import cv2
import numpy as np
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.perception.camera import RGBDFrame
from robobasis.core.perception.color import reject_outliers

Shape = Literal["cube", "sphere"]
MAX_FIT_POINTS = 150
"""Points used by a shape fit (a fixed random subset of the blob)."""
GOOD_FIT_RMS = 1.5e-3
"""A cube fit this close to the points (m, about the Kinect's noise) needs no second start."""


class FrameDetection(NamedTuple):
    """Result of looking for one color in a frame."""

    blobs: list[tuple[int, FloatArray]]
    """(pixel count, surface centroid in the camera frame) per blob, largest first."""
    centre: FloatArray | None
    """The object's centre in the camera frame (shape-fitted when a shape was given)."""
    surface_centroid: FloatArray | None
    n_points: int
    residual: float | None
    """RMS distance of the points from the fitted shape's surface (m)."""


def hsv_mask(
    rgb: np.ndarray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
) -> np.ndarray:
    """Boolean mask; hue in degrees (low > high wraps through 0), S and V in [0, 1]."""
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)  # H in [0, 180), S and V in [0, 255]
    s_lo, s_hi = round(saturation[0] * 255), round(saturation[1] * 255)
    v_lo, v_hi = round(value[0] * 255), round(value[1] * 255)
    h_lo, h_hi = hue[0] / 2, hue[1] / 2

    def band(a: float, b: float) -> np.ndarray:
        return cv2.inRange(
            hsv, np.array([math.floor(a), s_lo, v_lo]), np.array([math.ceil(b), s_hi, v_hi])
        )

    mask = band(h_lo, h_hi) if h_lo <= h_hi else cv2.bitwise_or(band(h_lo, 179), band(0, h_hi))
    return mask > 0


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


def detect_in_frame(
    frame: RGBDFrame,
    hue: tuple[float, float],
    saturation: tuple[float, float] = (0.4, 1.0),
    value: tuple[float, float] = (0.2, 1.0),
    *,
    shape: Shape | None = None,
    size: float | None = None,
    min_pixels: int = 30,
    outlier_mad: float = 3.0,
) -> FrameDetection:
    """The largest blob of the color, its 3-D points and centre (camera frame)."""
    mask = hsv_mask(frame.rgb, hue, saturation, value) & np.isfinite(frame.depth)
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return FrameDetection([], None, None, 0, None)
    # label only the region that holds the color: most of a frame is something else
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    crop = mask[r0:r1, c0:c1]
    count, labels, stats, _ = cv2.connectedComponentsWithStats(
        crop.astype(np.uint8), connectivity=8
    )
    order = sorted(
        (k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= min_pixels),
        key=lambda k: -stats[k, cv2.CC_STAT_AREA],
    )
    if not order:
        return FrameDetection([], None, None, 0, None)
    all_points = frame.points(mask)  # once, in the row-major order of np.nonzero(mask)
    pixel_labels = labels[crop]
    grouped = {k: all_points[pixel_labels == k] for k in order}
    blobs = [(int(stats[k, cv2.CC_STAT_AREA]), grouped[k].mean(axis=0)) for k in order]
    points = reject_outliers(grouped[order[0]], outlier_mad)
    surface = points.mean(axis=0)
    if shape is None or size is None:
        return FrameDetection(blobs, surface, surface, len(points), None)
    rng = np.random.default_rng(0)
    subset = (
        points
        if len(points) <= MAX_FIT_POINTS
        else points[rng.choice(len(points), MAX_FIT_POINTS, replace=False)]
    )
    if shape == "sphere":
        centre, residual = fit_sphere(subset, size)
    else:
        up = frame.camera_pose[:3, :3].T @ np.array([0.0, 0.0, 1.0])  # world up, camera frame
        centre, residual = fit_upright_cube(subset, size, up)
    return FrameDetection(blobs, centre, surface, len(points), residual)
