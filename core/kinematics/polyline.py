"""Thinning a sampled curve: the samples that linear interpolation needs (Ramer-Douglas-
Peucker). The replay keys the measured joints with it; a dense Cartesian path picks the
waypoints its IK must solve with it. `strided` thins evenly instead, for a path whose
later steps estimate tangents from neighbouring samples (evenly spaced in time)."""

from __future__ import annotations

import numpy as np
from robobasis.core.kinematics.frames import FloatArray


def simplified(times: FloatArray, positions: FloatArray, tolerance: float) -> np.ndarray:
    """Indices of the samples to keep so that linear interpolation in time between them
    stays within tolerance of every sample (Ramer-Douglas-Peucker); first and last kept.

    Every segment is split at once, level by level (a segment's split depends on its ends
    only, so these are the recursion's splits), in a few numpy passes over the samples
    instead of one per segment."""
    n = len(times)
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    candidates = np.arange(1, n - 1)  # samples inside a segment that may still split
    while candidates.size:
        kept = np.flatnonzero(keep)
        segment = np.searchsorted(kept, candidates) - 1  # candidates are never kept
        a, b = kept[segment], kept[segment + 1]
        span = times[b] - times[a]
        s = np.where(span > 0, (times[candidates] - times[a]) / np.where(span > 0, span, 1.0), 0.0)
        line = positions[a] + s[:, None] * (positions[b] - positions[a])
        error = np.max(np.abs(positions[candidates] - line), axis=1)
        # candidates come in index order, so each segment's are contiguous: its worst (the
        # first of equals, as argmax) splits it if over the tolerance, else it is done
        # np.r_ costs 15 us a call here, a sixth of a level: plain concatenations instead
        boundary = np.concatenate(([True], segment[1:] != segment[:-1]))  # a segment's first
        starts = np.flatnonzero(boundary)
        group = np.cumsum(boundary) - 1
        worst = np.maximum.reduceat(error, starts)
        at_worst = np.flatnonzero(error == worst[group])
        worst_group = group[at_worst]
        first = at_worst[np.concatenate(([True], worst_group[1:] != worst_group[:-1]))]
        splitting = worst > tolerance
        keep[candidates[first[splitting]]] = True
        candidates = candidates[splitting[group] & ~keep[candidates]]
    return np.flatnonzero(keep)


def strided(
    times: FloatArray, positions: FloatArray, tolerance: float, longest: int = 16
) -> np.ndarray:
    """Indices of every m-th sample and the last, for the largest stride m (up to longest)
    whose linear interpolation in time stays within tolerance of every sample (a stride
    is tried only after the one below it held: the first that fails ends the search)."""
    n = len(times)
    every = np.arange(n)
    best = every
    for m in range(2, longest + 1):
        kept = np.r_[np.arange(0, n - 1, m), n - 1] if n > 1 else every
        if len(kept) == len(best):  # no fewer samples: a longer stride changes nothing
            break
        segment = np.minimum(every // m, len(kept) - 2)
        a, b = kept[segment], kept[segment + 1]
        s = (times - times[a]) / (times[b] - times[a])
        line = positions[a] + s[:, None] * (positions[b] - positions[a])
        if np.max(np.abs(positions - line)) > tolerance:
            break
        best = kept
    return best


__all__ = ["simplified", "strided"]
