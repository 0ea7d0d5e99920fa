"""Finding a colored object in a colored point cloud: HSV threshold, blobs, outliers, centroid.

The thesis thresholded in HSV with OpenCV and averaged the matching points after a median
filter. Here the HSV threshold runs on the cloud's colors in numpy, matching points are
grouped into blobs by Euclidean clustering (points within `cluster_distance` of each other),
and within the blob, points further than `outlier_mad` median absolute deviations from the
median are rejected before the centroid is taken.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

# Hue ranges in degrees for the named colors (saturation >= 0.4, value >= 0.2 by default).
NAMED_HUES: dict[str, tuple[float, float]] = {
    "red": (340.0, 15.0),
    "orange": (15.0, 40.0),
    "yellow": (45.0, 70.0),
    "green": (85.0, 150.0),
    "cyan": (170.0, 200.0),
    "blue": (210.0, 260.0),
    "magenta": (280.0, 330.0),
}


def rgb_to_hsv(rgb: ArrayLike) -> FloatArray:
    """N x 3 colors in 0..255 to hue (degrees, [0, 360)), saturation and value ([0, 1])."""
    c = np.asarray(rgb, dtype=float) / 255.0
    value = c.max(axis=1)
    chroma = value - c.min(axis=1)
    saturation = np.divide(chroma, value, out=np.zeros_like(value), where=value > 0)
    r, g, b = c[:, 0], c[:, 1], c[:, 2]
    safe = np.where(chroma > 0, chroma, 1.0)
    hue = np.select(
        [value == r, value == g],
        [((g - b) / safe) % 6, (b - r) / safe + 2],
        default=(r - g) / safe + 4,
    )
    hue = np.where(chroma > 0, hue * 60.0, 0.0) % 360.0
    return np.column_stack([hue, saturation, value])


def hsv_mask(
    hsv: FloatArray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
) -> np.ndarray:
    """Boolean mask of the rows inside the range; a hue range with low > high wraps."""
    h, s, v = hsv[:, 0], hsv[:, 1], hsv[:, 2]
    lo, hi = hue
    in_hue = (h >= lo) & (h <= hi) if lo <= hi else (h >= lo) | (h <= hi)
    return np.asarray(
        in_hue & (s >= saturation[0]) & (s <= saturation[1]) & (v >= value[0]) & (v <= value[1])
    )


class Detection(NamedTuple):
    """Result of locating colored points."""

    blobs: list[FloatArray]
    """Matching points grouped into blobs, largest first (each M x 3)."""
    centroid: FloatArray | None
    """Centroid of the largest blob after outlier rejection."""
    kept: int
    """Points of the largest blob kept after outlier rejection."""
    spread: float | None
    """RMS distance of the kept points from the centroid (m)."""


def cluster(points: FloatArray, distance: float) -> list[FloatArray]:
    """Euclidean clusters (single linkage at `distance`), largest first."""
    if points.shape[0] == 0:
        return []
    tree = cKDTree(points)
    pairs = tree.query_pairs(distance, output_type="ndarray")
    from scipy.sparse import coo_matrix

    n = points.shape[0]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    count, labels = connected_components(graph, directed=False)
    groups = [points[labels == k] for k in range(count)]
    return sorted(groups, key=len, reverse=True)


def reject_outliers(points: FloatArray, mad_factor: float) -> FloatArray:
    """Points within mad_factor median absolute deviations of the median distance."""
    if points.shape[0] < 4:
        return points
    median = np.median(points, axis=0)
    dist = np.linalg.norm(points - median, axis=1)
    mad = np.median(np.abs(dist - np.median(dist)))
    if mad == 0:
        return points
    return np.asarray(points[np.abs(dist - np.median(dist)) <= mad_factor * 1.4826 * mad])


def detect(
    cloud: FloatArray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
    *,
    cluster_distance: float,
    outlier_mad: float,
    min_points: int,
) -> Detection:
    """Blobs of matching points with at least min_points each, and the largest's centroid."""
    finite = np.isfinite(cloud[:, :3]).all(axis=1)
    cloud = cloud[finite]
    mask = hsv_mask(rgb_to_hsv(cloud[:, 3:]), hue, saturation, value)
    blobs = [b for b in cluster(cloud[mask, :3], cluster_distance) if b.shape[0] >= min_points]
    if not blobs:
        return Detection([], None, 0, None)
    kept = reject_outliers(blobs[0], outlier_mad)
    centroid = kept.mean(axis=0)
    spread = float(np.sqrt(np.mean(np.sum((kept - centroid) ** 2, axis=1))))
    return Detection(blobs, centroid, int(kept.shape[0]), spread)
