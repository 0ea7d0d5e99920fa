"""The DMP's critically damped filter: lfilter's recurrence, as accurate, continued across
stretches, on the rollout's own coefficients."""

from __future__ import annotations

import math

import numpy as np
import pytest
from robobasis.core.learning._filter import CriticallyDampedFilter, coefficients
from scipy.signal import lfilter

# (stiffness, scaled duration s, steps, dimensions): a slow soft skill to a stiff long one
CASES = [(100.0, 1.5, 1001, 3), (400.0, 3.0, 1501, 3), (1000.0, 0.8, 2001, 12)]


def _inputs(steps: int, dims: int, seed: int) -> np.ndarray:
    """A reference-like input: a random walk of order one, about a non-zero level."""
    walk = np.cumsum(np.random.default_rng(seed).normal(size=(steps, dims)), axis=0)
    return 0.3 + 0.01 * walk


def _extended_precision(b: np.ndarray, a: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The recurrence from rest, step by step in x87 extended precision (64-bit mantissa)."""
    b, a, r = (v.astype(np.longdouble) for v in (b, a, r))
    y = np.zeros_like(r)
    for k in range(len(r)):
        y[k] = b[0] * r[k]
        if k >= 1:
            y[k] += b[1] * r[k - 1] - a[1] * y[k - 1]
        if k >= 2:
            y[k] += b[2] * r[k - 2] - a[2] * y[k - 2]
    return y


@pytest.mark.parametrize(("stiffness", "duration", "steps", "dims"), CASES)
def test_the_filter_is_lfilters_recurrence_as_accurately(
    stiffness: float, duration: float, steps: int, dims: int
) -> None:
    """Positions and velocities agree with scipy.signal.lfilter on the same coefficients, and
    neither is farther than lfilter from the recurrence in extended precision: within
    1.5x lfilter's own error, at most 1e-13 of outputs of order one."""
    omega, dt = math.sqrt(stiffness) / duration, duration / 1000
    b_position, b_velocity, a = coefficients(omega, dt)
    r = _inputs(steps, dims, seed=steps)
    positions, velocities = CriticallyDampedFilter(omega, dt, dims).run(r)
    assert positions.shape == velocities.shape == (steps, dims)
    for ours, b in ((positions, b_position), (velocities, b_velocity)):
        exact = _extended_precision(b, a, r)
        assert float(np.abs(exact).max()) > 0.3  # outputs of order one
        theirs = lfilter(b, a, r, axis=0)
        ours_error = float(np.abs(ours - exact).max())
        lfilter_error = float(np.abs(theirs - exact).max())
        assert ours_error <= max(1.5 * lfilter_error, 1e-15)
        assert ours_error < 1e-13
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=2e-13)


def test_stretches_continue_where_the_last_left_off() -> None:
    """Run over stretches of 1, 2, 500 and 498 steps, the filter gives the outputs of one
    run over all 1001, to rounding: at a boundary the outputs before it are added in
    another order."""
    omega, dt, dims = math.sqrt(200.0) / 1.2, 1.2e-3, 4
    r = _inputs(1001, dims, seed=3)
    whole = CriticallyDampedFilter(omega, dt, dims).run(r)
    pieces = CriticallyDampedFilter(omega, dt, dims)
    parts = [pieces.run(r[start:end]) for start, end in ((0, 1), (1, 3), (3, 503), (503, 1001))]
    for k in range(2):
        joined = np.concatenate([part[k] for part in parts])
        np.testing.assert_allclose(joined, whole[k], rtol=0, atol=1e-15)


def test_the_first_output_of_a_filter_at_rest_is_zero() -> None:
    """No direct term: each output depends on the inputs before it, so a filter at rest
    starts at rest, however large the first input."""
    positions, velocities = CriticallyDampedFilter(10.0, 1e-3, 2).run(np.full((5, 2), 1e3))
    assert positions[0].tolist() == velocities[0].tolist() == [0.0, 0.0]
    assert (positions[1:] > 0).all() and (velocities[1:] > 0).all()
