"""Thinning a sampled curve: the samples that linear interpolation needs. `simplified`
(Ramer-Douglas-Peucker) keeps the fewest: the replay keys the measured joints with it, and
a dense Cartesian path picks the waypoints its IK must solve with it. `graded` keeps blocks
of power-of-two sizes, in a few numpy passes: a skill's rollout, dense where the tool moves
and sparse where it settles on the goal, is thinned with it before its IK."""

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


def graded(
    times: FloatArray, positions: FloatArray, tolerance: float, longest: int = 64
) -> np.ndarray:
    """Indices of the samples to keep so that linear interpolation in time between them
    stays within tolerance of every sample: the first sample of each block of the largest
    size (a power of two up to longest, aligned to its size) whose chord holds over its
    samples, and the last. A path that slows down (a rollout settling on its goal) keeps
    long blocks there and short ones where it moves, where one stride for the whole path
    keeps the short ones everywhere (on the UR5, of the benchmark skill's 1475 samples, with
    chords within a quarter of the path tolerance: 738 strided, 200 graded).

    Top down: the blocks of one size are checked at once, and only the halves of those
    whose chord does not hold go on to the next size. Aligned blocks of one size are rows
    of the samples reshaped, so a size's check reads the span of its open blocks as views
    (half the time of gathering each open block's samples by index, the same verdicts)."""
    n = len(times)
    if n < 3:
        return np.arange(n)
    keep = np.zeros(n, dtype=bool)
    keep[[0, -1]] = True
    m = 1 << max(0, int(longest).bit_length() - 1)  # the largest power of two <= longest
    open_blocks = np.ones(-(-(n - 1) // m), dtype=bool)  # per block of size m from 0
    while m > 1:
        ids = np.flatnonzero(open_blocks)
        if not ids.size:
            return np.flatnonzero(keep)
        lo, hi = int(ids[0]), int(ids[-1]) + 1
        held = np.zeros_like(open_blocks)
        held[lo:hi] = _chord_errors(times, positions, lo * m, m, hi - lo) <= tolerance
        held &= open_blocks
        keep[np.flatnonzero(held) * m] = True
        m //= 2
        # each block not held goes on as its two halves (one, where the path's end cuts it)
        open_blocks = np.repeat(open_blocks & ~held, 2)[: -(-(n - 1) // m)]
    keep[np.flatnonzero(open_blocks)] = True  # blocks of one sample: what no block held
    return np.flatnonzero(keep)


def _chord_errors(
    times: FloatArray, positions: FloatArray, start: int, m: int, count: int
) -> FloatArray:
    """Of each of count blocks of m samples from start (the last cut short at the path's
    last sample), the largest deviation of a sample from the block's chord."""
    n = len(times)
    stop = min(start + count * m, n - 1)
    full = (stop - start) // m
    errors = np.empty(count)
    if full:
        end = start + full * m
        a, b = positions[start:end:m], positions[start + m : end + 1 : m]
        ta, tb = times[start:end:m], times[start + m : end + 1 : m]
        s = (times[start:end].reshape(full, m) - ta[:, None]) / (tb - ta)[:, None]
        line = a[:, None, :] + s[:, :, None] * (b - a)[:, None, :]
        errors[:full] = np.abs(positions[start:end].reshape(full, m, -1) - line).max(axis=(1, 2))
    if full < count:  # the last block
        first, last = start + full * m, stop
        s_last = (times[first:last] - times[first]) / (times[last] - times[first])
        line_last = positions[first] + s_last[:, None] * (positions[last] - positions[first])
        errors[full:] = np.abs(positions[first:last] - line_last).max()
    return errors


__all__ = ["graded", "simplified"]
