"""Thinning a sampled curve: what is kept reproduces every sample within the tolerance."""

from __future__ import annotations

import numpy as np
from robobasis.core.kinematics.polyline import simplified, strided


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


def test_a_stride_keeps_every_mth_sample_for_the_largest_m_within_the_tolerance() -> None:
    """strided keeps every m-th sample and the last, for the largest stride whose linear
    interpolation (checked here by np.interp) stays within the tolerance, the next stride
    not; a straight line takes the longest stride allowed."""
    t = np.linspace(0.0, 2.0, 1001)
    q = np.column_stack([np.sin(3 * t), np.cos(2 * t) * 0.5, t**2])

    def error(keep: np.ndarray) -> float:
        return float(np.max(np.abs(_interpolated(t[keep], q[keep], t) - q)))

    keep = strided(t, q, 1e-4)
    m = int(keep[1] - keep[0])
    assert m > 1 and keep[-1] == len(t) - 1
    assert np.array_equal(keep[:-1], np.arange(0, len(t) - 1, m))
    assert error(keep) <= 1e-4
    assert error(np.r_[np.arange(0, len(t) - 1, m + 1), len(t) - 1]) > 1e-4
    line = np.column_stack([t, 2 * t])
    assert np.array_equal(strided(t, line, 1e-9, longest=7)[:3], [0, 7, 14])


def test_a_stride_of_too_few_samples_keeps_them_all() -> None:
    """One or two samples, or a tolerance nothing meets, keep every sample."""
    t = np.linspace(0.0, 1.0, 50)
    q = np.sin(20 * t)[:, None]
    assert np.array_equal(strided(t, q, 0.0), np.arange(50))
    assert np.array_equal(strided(t[:2], q[:2], 1.0), [0, 1])
    assert np.array_equal(strided(t[:1], q[:1], 1.0), [0])
