"""Thinning a sampled curve: what is kept reproduces every sample within the tolerance."""

from __future__ import annotations

import itertools

import numpy as np
from robobasis.core.kinematics.polyline import graded, simplified


def _interpolated(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(at, times, values[:, j]) for j in range(values.shape[1])])


def test_thinned_samples_stay_within_the_tolerance() -> None:
    """Linear interpolation between the kept samples of a smooth 6-joint signal stays
    within the tolerance of every sample, with far fewer samples kept."""
    t = np.linspace(0.0, 3.0, 3001)
    q = np.column_stack([np.sin(t * (k + 1)) * 0.8 + 0.1 * t**2 for k in range(6)])
    keep = simplified(t, q, 1e-3)
    error = np.max(np.abs(_interpolated(t[keep], q[keep], t) - q))
    assert error <= 1e-3
    assert len(keep) < len(t) / 10
    assert keep[0] == 0 and keep[-1] == len(t) - 1


def _recursive_rdp(times: np.ndarray, values: np.ndarray, tolerance: float) -> np.ndarray:
    """Ramer-Douglas-Peucker as textbooks write it, one segment at a time (the oracle)."""
    keep = np.zeros(len(times), dtype=bool)
    keep[[0, -1]] = True
    stack = [(0, len(times) - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        span = times[b] - times[a]
        s = (times[a + 1 : b] - times[a]) / span if span > 0 else np.zeros(b - a - 1)
        line = values[a] + s[:, None] * (values[b] - values[a])
        error = np.max(np.abs(values[a + 1 : b] - line), axis=1)
        worst = int(np.argmax(error))
        if error[worst] > tolerance:
            keep[a + 1 + worst] = True
            stack += [(a, a + 1 + worst), (a + 1 + worst, b)]
    return np.flatnonzero(keep)


def test_level_by_level_keeps_what_the_recursion_keeps(rng: np.random.Generator) -> None:
    """The samples kept are the recursive algorithm's, exactly, over random walks of 2 to
    400 samples: uneven and repeated times, ties among the errors, any tolerance."""
    for trial in range(200):
        n, dims = int(rng.integers(2, 400)), int(rng.integers(1, 12))
        times = np.sort(rng.uniform(0, 3, n)) if trial % 3 else np.arange(n, dtype=float)
        if trial % 7 == 0:
            times[n // 2 :] = times[n // 2]  # segments of no duration
        values = np.cumsum(rng.normal(size=(n, dims)), axis=0)
        if trial % 5 == 0:
            values = np.round(values, 1)  # equal errors: the first is the split
        tolerance = float(10 ** rng.uniform(-3, 0.5))
        assert np.array_equal(
            simplified(times, values, tolerance), _recursive_rdp(times, values, tolerance)
        )


def _settling(n: int = 1500) -> tuple[np.ndarray, np.ndarray]:
    """A 3-D motion that moves in its first second and then settles on its goal for two
    (a DMP rollout's shape)."""
    t = np.linspace(0.0, 3.0, n)
    fast = 1.0 - np.exp(-4.0 * t) * (1.0 + 4.0 * t)  # critically damped approach
    return t, np.column_stack([fast, np.sin(2 * np.pi * np.minimum(t, 1.0)) * 0.1, fast**2])


def test_graded_blocks_stay_within_the_tolerance_and_grow_where_the_path_settles() -> None:
    """On a path that settles, linear interpolation between the kept samples (checked by
    np.interp) stays within the tolerance of every sample; the gaps between them are powers
    of two aligned to their size, short where the path moves and long where it settles;
    under a third of the samples are kept."""
    t, q = _settling()
    for tolerance in (1e-3, 1e-4, 1e-5):
        keep = graded(t, q, tolerance)
        assert keep[0] == 0 and keep[-1] == len(t) - 1
        assert np.max(np.abs(_interpolated(t[keep], q[keep], t) - q)) <= tolerance
        gaps = np.diff(keep)[:-1]  # the last block may be cut short by the path's end
        assert np.all((gaps & (gaps - 1)) == 0) and np.all(keep[:-2] % gaps == 0)
        assert len(keep) < len(t) / 3
    keep = graded(t, q, 1e-4)
    assert np.diff(keep)[keep[:-1] < 300].max() < np.diff(keep)[keep[:-1] > 1200].min()
    assert np.diff(keep).max() == 64


def test_a_graded_block_is_kept_whole_only_where_no_larger_one_holds(
    rng: np.random.Generator,
) -> None:
    """Over random walks that settle, every kept gap's chord holds and its aligned parent
    block's (twice the size) does not, unless the parent is beyond longest; a walk that
    never holds keeps every sample, and one or two samples are kept as they are."""
    for _ in range(100):
        n = int(rng.integers(3, 500))
        t = np.cumsum(rng.uniform(0.001, 0.01, n))
        q = np.cumsum(rng.normal(size=(n, 3)) * np.exp(-np.arange(n) / 60)[:, None], axis=0)
        tolerance, longest = float(10 ** rng.uniform(-3, 0)), int(rng.choice([2, 8, 64]))
        keep = graded(t, q, tolerance, longest)
        for a, b in itertools.pairwise(keep):
            chord = _interpolated(t[[a, b]], q[[a, b]], t[a : b + 1])
            assert np.max(np.abs(chord - q[a : b + 1])) <= tolerance
            m = b - a
            parent = a - a % (2 * m)
            end = min(parent + 2 * m, n - 1)
            if 2 * m <= longest and end > b:
                wider = _interpolated(t[[parent, end]], q[[parent, end]], t[parent : end + 1])
                assert np.max(np.abs(wider - q[parent : end + 1])) > tolerance
    t = np.linspace(0.0, 1.0, 50)
    assert np.array_equal(graded(t, np.sin(20 * t)[:, None], 0.0), np.arange(50))
    assert np.array_equal(graded(t[:2], t[:2, None], 1.0), [0, 1])
    assert np.array_equal(graded(t[:1], t[:1, None], 1.0), [0])
