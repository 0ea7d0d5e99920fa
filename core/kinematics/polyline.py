"""Thinning a sampled curve: the samples that linear interpolation needs (Ramer-Douglas-
Peucker). The replay keys the measured joints with it; a dense Cartesian path picks the
waypoints its IK must solve with it."""

from __future__ import annotations

import numpy as np
from robobasis.core.kinematics.frames import FloatArray


def simplified(times: FloatArray, positions: FloatArray, tolerance: float) -> np.ndarray:
    """Indices of the samples to keep so that linear interpolation in time between them
    stays within tolerance of every sample (Ramer-Douglas-Peucker); first and last kept."""
    n = len(times)
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    stack = [(0, n - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        span = times[b] - times[a]
        s = (times[a + 1 : b] - times[a]) / span if span > 0 else np.zeros(b - a - 1)
        line = positions[a] + s[:, None] * (positions[b] - positions[a])
        error = np.max(np.abs(positions[a + 1 : b] - line), axis=1)
        worst = int(np.argmax(error))
        if error[worst] > tolerance:
            k = a + 1 + worst
            keep[k] = True
            stack += [(a, k), (k, b)]
    return np.flatnonzero(keep)


__all__ = ["simplified"]
