"""The filter a DMP rollout integrates exactly: x'' + 2 w x' + w^2 x = w^2 r(t), r held over
each step (zero-order hold), from rest.

Discretised, the position and the velocity are two filters B(z) / A(z) with one denominator,
A = 1 - 2 e z^-1 + e^2 z^-2 (e = exp(-w dt), the double pole of critical damping), and
numerators without a direct term: each output depends on the inputs before it. Their
recurrence, y_k + a1 y_(k-1) + a2 y_(k-2) = b1 r_(k-1) + b2 r_(k-2), is a unit lower-triangular
banded system in y, which LAPACK's dtbtrs solves by forward substitution: the recurrence
scipy.signal.lfilter runs, to the same accuracy (tests/test_filter.py holds both to an
extended-precision recurrence). Not lfilter itself: importing scipy.signal costs 0.75 s on the
project's machine (scipy 1.17 rewrites some 800 docstrings as it loads), most of a task file's
run that reaches with a skill, for this one function; scipy.linalg, which every IK solve loads
anyway, costs 0.3 s. The price, warm: a rollout of the benchmark's skill takes 0.94 ms
instead of 0.85 (the reach around it, 14 ms, no measurable change).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from robobasis.core.kinematics.frames import FloatArray


def coefficients(omega: float, dt: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(b_position, b_velocity, a): the exact zero-order-hold discretisation of w^2/(p+w)^2
    (position) and of its derivative (velocity), as lfilter takes them."""
    p = math.exp(-omega * dt)
    wt = omega * dt
    b_position = np.array([0.0, 1.0 - p - wt * p, p * p - p + wt * p])
    b_velocity = omega * omega * dt * p * np.array([0.0, 1.0, -1.0])
    a = np.array([1.0, -2.0 * p, p * p])
    return b_position, b_velocity, a


class CriticallyDampedFilter:
    """Positions and velocities of `dims` independent systems of one w, run over consecutive
    stretches of input: each stretch continues from where the last one left the filter."""

    def __init__(self, omega: float, dt: float, dims: int) -> None:
        b_position, b_velocity, a = coefficients(omega, dt)
        self._numerators = (b_position.tolist(), b_velocity.tolist())
        self._a1, self._a2 = float(a[1]), float(a[2])
        self._inputs = np.zeros((dims, 2))
        """The last two inputs per dimension, oldest first (at rest: zero)."""
        self._outputs = np.zeros((2, dims, 2))
        """The same of each output (position, velocity)."""

    def run(self, r: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(positions, velocities), n x dims each, for the next n inputs (n x dims)."""
        n, dims = r.shape
        a1, a2 = self._a1, self._a2
        extended = np.empty((dims, n + 2))  # the two inputs before, then r
        extended[:, :2] = self._inputs
        extended[:, 2:] = r.T
        # One row per (output, dimension): the transpose of the column-major n x 2 dims
        # array LAPACK reads, which it then solves in place.
        rhs = np.empty((2 * dims, n))
        for j, (b0, b1, b2) in enumerate(self._numerators):
            part = rhs[j * dims : (j + 1) * dims]
            np.multiply(extended[:, 1:-1], b1, out=part)
            part += b2 * extended[:, :-2]
            if b0:
                part += b0 * extended[:, 2:]
            # the outputs before the stretch, moved to the right-hand side
            before = self._outputs[j]
            part[:, 0] -= a1 * before[:, 1] + a2 * before[:, 0]
            if n > 1:
                part[:, 1] -= a2 * before[:, 1]
        band = np.empty((3, n), order="F")  # the diagonal (unit, not read), then a1 and a2
        band[0], band[1], band[2] = 1.0, a1, a2
        # (its info is nonzero only for an illegal argument: a unit diagonal never fails)
        solved, _ = _dtbtrs()(band, rhs.T, uplo="L", diag="U", overwrite_b=1)
        outputs = solved.T.reshape(2, dims, n)
        self._inputs = extended[:, -2:].copy()
        self._outputs = np.concatenate([self._outputs, outputs], axis=2)[:, :, -2:].copy()
        return solved[:, :dims], solved[:, dims:]


@functools.cache
def _dtbtrs() -> Callable[..., Any]:
    """LAPACK's triangular banded solve, imported on first use (scipy.linalg: 0.3 s)."""
    from scipy.linalg.lapack import dtbtrs

    return dtbtrs  # type: ignore[no-any-return]
