"""Dynamic movement primitives: position DMPs and an orientation DMP on SO(3).

Position, default formulation (Hoffmann et al. 2009, Pastor et al. 2009):

    tau v' = K (g - x) - D v - K (g - x0) s + K f(s),   tau x' = v,   tau s' = -alpha s

critically damped (D = 2 sqrt(K)), f(s) = sum_i psi_i(s) w_i s / sum_i psi_i(s). The
thesis's form (Ijspeert et al., thesis Eq. 4.3) is offered as `formulation="ijspeert"`:

    tau v' = K (g - x) - D v + (g - x0) f(s)

A dimension whose demonstration ends where it starts (|g - x0| below AMPLITUDE_EPS of its
extent: a loop) is fitted with its extent (max - min) as the amplitude, so that the fit does
not depend on the unit (the literal form divides zero by zero there) and the loop keeps its
size toward any goal. Every other dimension is rolled out with the literal g - x0: a new goal
at the start makes no motion, and the motion changes continuously with the goal. The weights
of all dimensions come from one regularized least-squares solve over all samples.

Both forms are a critically damped filter x'' + 2 w x' + w^2 x = w^2 r(t), w = sqrt(K) /
tau, driven by a known r(t) (the phase is s = exp(-alpha t / tau)). A rollout therefore
integrates exactly: the zero-order-hold discretisation of w^2 / (p + w)^2, fed with r at
each step's midpoint, runs as one IIR filter over all dimensions (core/learning/_filter.py).

Orientation (after Ude et al. 2014): the same transformation system on the rotation vector
e = log(R_g R^T) (twice the quaternion log of g * conj(q)), integrated on SO(3) with the
exponential map; never independent DMPs on the quaternion's components.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import cached_property, partial
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.learning._filter import CriticallyDampedFilter
from robobasis.schemas.skill import DMPParameters

AMPLITUDE_EPS = 1e-6
"""|g - x0| below this fraction of a dimension's extent counts as no displacement (ijspeert
form): a loop. Relative, so that metres and millimetres fit the same DMP."""


def damping(params: DMPParameters) -> float:
    """D = 2 sqrt(K): critical damping."""
    return 2.0 * math.sqrt(params.stiffness)


def _centers(params: DMPParameters) -> FloatArray:
    """Kernel centres in phase, evenly spaced in time over the demonstration."""
    return _kernels(params.n_kernels, params.alpha, params.width)[0]


def _widths(params: DMPParameters) -> FloatArray:
    """Kernel widths h_i = width / (c_{i+1} - c_i)^2 (the last kernel: its gap before)."""
    return _kernels(params.n_kernels, params.alpha, params.width)[1]


@functools.lru_cache(maxsize=64)
def _kernels(n_kernels: int, alpha: float, width: float) -> tuple[FloatArray, FloatArray]:
    """The centres and widths of a parameter set, made once and read-only: a rollout asks
    for them at every block of phases (0.3 of its 1.8 ms when remade each time)."""
    centers = np.exp(-alpha * np.linspace(0.0, 1.0, n_kernels))
    gaps = np.abs(np.diff(centers))
    widths = np.asarray(width / np.append(gaps, gaps[-1]) ** 2, dtype=float)
    centers.flags.writeable = widths.flags.writeable = False
    return centers, widths


_BLOCK_ROWS = 256
"""Phases evaluated together: 256 x 50 kernels keep each temporary array under 128 KiB,
which the allocator reuses; a whole rollout's (4000 x 50) is fresh memory every time, and
its page faults cost more than the arithmetic (2x on this project's machine)."""


def _basis_blocks(params: DMPParameters, s: FloatArray) -> Iterator[tuple[slice, FloatArray]]:
    """The rows of `basis`, _BLOCK_ROWS phases at a time (each row depends on its phase
    only, so they are the same numbers as in one piece)."""
    widths, centers = _widths(params), _centers(params)
    for start in range(0, len(s), _BLOCK_ROWS):
        rows = slice(start, start + _BLOCK_ROWS)
        phase = s[rows]
        psi = np.exp(-widths * (phase[:, None] - centers) ** 2)
        yield rows, psi * (phase / np.maximum(psi.sum(axis=1), 1e-300))[:, None]


def basis(params: DMPParameters, s: FloatArray) -> FloatArray:
    """Normalised kernels times the phase (N x n_kernels): f(s) = basis(params, s) @ w."""
    out = np.empty((len(s), params.n_kernels))
    for rows, block in _basis_blocks(params, s):
        out[rows] = block
    return out


def forcing(params: DMPParameters, s: FloatArray, weights: FloatArray) -> FloatArray:
    """f(s) = basis(params, s) @ weights (N x dims), without the N x n_kernels matrix."""
    out = np.empty((len(s), weights.shape[1]))
    for rows, block in _basis_blocks(params, s):
        out[rows] = block @ weights
    return out


@dataclass(frozen=True)
class Rollout:
    """A generated movement."""

    times: FloatArray
    """Seconds from the start (N)."""
    positions: FloatArray
    """N x d."""
    velocities: FloatArray
    """N x d, dx/dt."""
    converged: bool
    """Whether |x - g| fell below the goal threshold within the time allowed."""
    _reference: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)
    """r(t), the input of the filter the rollout integrated."""
    _omega: float = field(repr=False, compare=False)
    """The filter's natural frequency w (rad/s)."""

    @cached_property
    def accelerations(self) -> FloatArray:
        """N x d, d2x/dt2 = w^2 (r(t) - x) - 2 w x': made when first asked for (a reach
        never asks; it cost a third of the rollout's kernel evaluations)."""
        w = self._omega
        return w * w * (self._reference(self.times) - self.positions) - 2 * w * self.velocities


def _fit_weights(params: DMPParameters, s: FloatArray, target: FloatArray) -> FloatArray:
    """Kernel weights of every dimension from one ridge-regularised least-squares solve."""
    phi = basis(params, s)
    gram = phi.T @ phi
    gram += params.regularization * np.trace(gram) / gram.shape[0] * np.eye(gram.shape[0])
    return np.asarray(np.linalg.solve(gram, phi.T @ target))


def _derivatives(times: FloatArray, values: FloatArray) -> tuple[FloatArray, FloatArray]:
    velocity = np.gradient(values, times, axis=0, edge_order=2)
    return velocity, np.gradient(velocity, times, axis=0, edge_order=2)


FORCING_MEMO = 16
"""Phase grids whose forcing terms a primitive keeps (a reach's rollout asks for 3-5 grids,
one per extension; 16 hold those of a few speeds)."""


class _Primitive:
    """What a fitted DMP holds: its parameters, weights and the demonstration's ends."""

    def __init__(
        self,
        parameters: DMPParameters,
        weights: FloatArray,
        start: FloatArray,
        goal: FloatArray,
        duration: float,
    ) -> None:
        self.parameters = parameters
        self.weights = np.array(weights, dtype=float)
        """n_kernels x d, read-only: the forcing terms kept (`_forcing`) were made from them."""
        self.weights.flags.writeable = False
        self.start = np.asarray(start, dtype=float)
        """The demonstration's start (a position, or a 3 x 3 rotation)."""
        self.goal = np.asarray(goal, dtype=float)
        """The demonstration's goal (likewise)."""
        self.duration = float(duration)
        """The demonstration's duration (s): tau = 1 reproduces it."""
        self._forcing_kept: dict[bytes, tuple[DMPParameters, FloatArray, FloatArray]] = {}

    def _forcing(self, s: FloatArray) -> FloatArray:
        """forcing(parameters, s, weights), read-only, kept for up to FORCING_MEMO phase
        grids. The phase depends on neither the start nor the goal, so every rollout at one
        speed evaluates the kernels at the same phases: a reach to a new goal with a skill
        used before reuses its forcing terms (the kernels were 60 % of a rollout). An entry
        holds the parameters and weights it was made from: ones set anew make new entries."""
        key = s.tobytes()
        kept = self._forcing_kept.get(key)
        if kept is not None and kept[0] is self.parameters and kept[1] is self.weights:
            return kept[2]
        f = forcing(self.parameters, s, self.weights)
        f.flags.writeable = False
        memo = self._forcing_kept
        if len(memo) >= FORCING_MEMO:  # full: start afresh, in one assignment (a skill may
            memo = self._forcing_kept = {}  # roll out in two threads at once)
        memo[key] = (self.parameters, self.weights, f)
        return f


class PositionDMP(_Primitive):
    """A DMP over d dimensions, fitted to one demonstration."""

    def __init__(
        self,
        parameters: DMPParameters,
        weights: FloatArray,
        start: FloatArray,
        goal: FloatArray,
        duration: float,
        amplitude: FloatArray,
    ) -> None:
        super().__init__(parameters, weights, start, goal, duration)
        self.amplitude = np.asarray(amplitude, dtype=float)
        """The amplitude each dimension was fitted with (ijspeert form; ones otherwise)."""

    @property
    def dims(self) -> int:
        return int(self.weights.shape[1])

    @classmethod
    def fit(
        cls, times: ArrayLike, positions: ArrayLike, parameters: DMPParameters | None = None
    ) -> PositionDMP:
        """Fit to a demonstration sampled at `times` (N, increasing) with `positions` (N x d)."""
        params = parameters or DMPParameters()
        t = np.asarray(times, dtype=float).reshape(-1)
        x = np.asarray(positions, dtype=float)
        if x.ndim == 1:
            x = x[:, None]
        if x.shape[0] != t.shape[0] or t.shape[0] < 3:
            raise InvalidValue(
                f"need N >= 3 times and N x d positions, got {t.shape} and {x.shape}"
            )
        if not (np.isfinite(t).all() and np.isfinite(x).all()) or np.any(np.diff(t) <= 0):
            raise InvalidValue("demonstration times must increase and all values be finite")
        t = t - t[0]
        tau = float(t[-1])
        xd, xdd = _derivatives(t, x)
        x0, g = x[0], x[-1]
        K, D = params.stiffness, damping(params)
        s = np.exp(-params.alpha * t / tau)
        # v = tau x', tau v' = tau^2 x''
        tv_dot, v = tau * tau * xdd, tau * xd
        if params.formulation == "hoffmann":
            target = (tv_dot + D * v) / K - (g - x) + (g - x0) * s[:, None]
            amplitude = np.ones(x.shape[1])
        else:
            extent = np.ptp(x, axis=0)
            loop = np.abs(g - x0) <= AMPLITUDE_EPS * extent
            amplitude = np.where(loop, np.where(extent > 0, extent, 1.0), g - x0)
            target = (tv_dot + D * v - K * (g - x)) / amplitude
        weights = _fit_weights(params, s, target)
        return cls(params, weights, x0, g, tau, amplitude)

    def _reference(
        self, t: FloatArray, tau: float, start: FloatArray, goal: FloatArray
    ) -> FloatArray:
        """r(t): the input of the critically damped filter x'' + 2w x' + w^2 x = w^2 r."""
        params = self.parameters
        s = np.exp(-params.alpha * t / tau)
        f = self._forcing(s)
        if params.formulation == "hoffmann":
            return np.asarray(goal - (goal - start) * s[:, None] + f)
        # a displacement dimension was fitted with exactly g - x0 of the demonstration; a
        # loop with its extent, which it keeps
        displaced = self.amplitude == self.goal - self.start
        amplitude = np.where(displaced, goal - start, self.amplitude)
        return np.asarray(goal + amplitude * f / params.stiffness)

    def rollout(
        self,
        start: ArrayLike | None = None,
        goal: ArrayLike | None = None,
        *,
        tau: float = 1.0,
        dt: float | None = None,
        goal_threshold: float = 1e-5,
        max_duration: float = 5.0,
    ) -> Rollout:
        """The movement from start to goal (defaults: the demonstration's), tau x slower.

        Runs past the demonstration's (scaled) duration until it has converged, up to
        max_duration times the scaled duration: |x - g| < goal_threshold, and the speed so
        low that the motion would not cover goal_threshold in another scaled duration (a
        path crossing the goal at speed has not arrived).
        """
        x0 = self.start if start is None else np.asarray(start, dtype=float).reshape(-1)
        g = self.goal if goal is None else np.asarray(goal, dtype=float).reshape(-1)
        if x0.shape != (self.dims,) or g.shape != (self.dims,):
            raise InvalidValue(f"start and goal need {self.dims} values")
        if not (np.isfinite(x0).all() and np.isfinite(g).all()) or not (
            tau > 0 and math.isfinite(tau)
        ):
            raise InvalidValue("start, goal and tau must be finite (tau > 0)")
        T = self.duration * tau
        step = dt if dt is not None else T / 1000.0
        omega = math.sqrt(self.parameters.stiffness) / T
        filters = CriticallyDampedFilter(omega, step, self.dims)
        n = math.ceil(T / step) + 1
        limit = math.ceil(max_duration * T / step) + 1
        # Output k depends on inputs before k; the filter starts at rest at x0, and each
        # extension (by half the scaled duration, until it has converged) continues from its
        # state. (Doubling instead computed 2004 samples of the benchmark's skill to keep
        # 1466; the kernels of the unkept ones were a quarter of its rollout's time.)
        extension = max(1, n // 2)
        y_parts: list[FloatArray] = []
        v_parts: list[FloatArray] = []
        done_to = 0
        while True:
            t_new = np.arange(done_to, n, dtype=float) * step
            r = self._reference(t_new + step / 2, T, x0, g) - x0  # deviation form: rest at 0
            y_new, v_new = filters.run(r)
            y_parts.append(y_new)
            v_parts.append(v_new)
            done_to = n
            done = bool(
                np.linalg.norm(y_new[-1] + x0 - g) < goal_threshold
                and np.linalg.norm(v_new[-1]) * T < goal_threshold
            )
            if done or n >= limit:
                break
            n = min(limit, n + extension)
        t: FloatArray = np.arange(n, dtype=float) * step
        y, v = np.concatenate(y_parts), np.concatenate(v_parts)
        positions = y + x0
        if done:  # trim the tail once the threshold holds from there on
            inside = (np.linalg.norm(positions - g, axis=1) < goal_threshold) & (
                np.linalg.norm(v, axis=1) * T < goal_threshold
            )
            last_out = np.flatnonzero(~inside)
            end = int(last_out[-1]) + 2 if last_out.size else 1
            end = max(end, math.ceil(T / step) + 1)
            t, positions, v = t[:end], positions[:end], v[:end]
        return Rollout(
            t, positions, v, bool(done), partial(self._reference, tau=T, start=x0, goal=g), omega
        )


class OrientationRollout(NamedTuple):
    times: FloatArray
    rotations: FloatArray
    """N x 3 x 3."""
    angular_velocities: FloatArray
    """N x 3, world frame (rad/s)."""
    converged: bool


class OrientationDMP(_Primitive):
    """Orientation DMP on SO(3) (Hoffmann-style transformation system on the log map)."""

    @classmethod
    def fit(
        cls, times: ArrayLike, rotations: ArrayLike, parameters: DMPParameters | None = None
    ) -> OrientationDMP:
        """Fit to rotations (N x 3 x 3) sampled at times."""
        params = parameters or DMPParameters()
        t = np.asarray(times, dtype=float).reshape(-1)
        R = np.asarray(rotations, dtype=float)
        if R.shape != (t.shape[0], 3, 3) or t.shape[0] < 3:
            raise InvalidValue(f"need N >= 3 rotations as N x 3 x 3, got {R.shape}")
        t = t - t[0]
        tau = float(t[-1])
        g = R[-1]
        # angular velocity (world) between samples, then at the samples
        steps = (
            np.array([pin.log3(R[k + 1] @ R[k].T) for k in range(len(t) - 1)]) / np.diff(t)[:, None]
        )
        omega = np.vstack([steps[:1], (steps[:-1] + steps[1:]) / 2, steps[-1:]])
        omega_dot = np.gradient(omega, t, axis=0, edge_order=2)
        e = np.array([pin.log3(g @ Rk.T) for Rk in R])
        e0 = e[0]
        K, D = params.stiffness, damping(params)
        s = np.exp(-params.alpha * t / tau)
        target = (tau * tau * omega_dot + D * tau * omega) / K - e + e0 * s[:, None]
        weights = _fit_weights(params, s, target)
        return cls(params, weights, R[0], g, tau)

    def rollout(
        self,
        start: ArrayLike | None = None,
        goal: ArrayLike | None = None,
        *,
        tau: float = 1.0,
        dt: float | None = None,
        goal_threshold: float = 1e-5,
        max_duration: float = 5.0,
    ) -> OrientationRollout:
        """Semi-implicit Euler on SO(3) from start to goal rotation (3 x 3 each)."""
        R = np.array(self.start if start is None else start, dtype=float)
        G = np.array(self.goal if goal is None else goal, dtype=float)
        params = self.parameters
        T = self.duration * tau
        step = dt if dt is not None else T / 1000.0
        K, D = params.stiffness, damping(params)
        e0 = pin.log3(G @ R.T)
        n_demo = math.ceil(T / step) + 1
        limit = math.ceil(max_duration * T / step) + 1
        t_all: FloatArray = np.arange(limit, dtype=float) * step
        s_all = np.exp(-params.alpha * t_all / T)
        f_all = self._forcing(s_all)
        eta = np.zeros(3)  # tau * angular velocity
        rotations, rates = [R.copy()], [np.zeros(3)]
        converged = False
        for k in range(limit - 1):
            e = pin.log3(G @ R.T)
            eta = eta + step / T * (K * e - D * eta - K * e0 * s_all[k] + K * f_all[k])
            R = pin.exp3(eta * step / T) @ R
            rotations.append(R.copy())
            rates.append(eta / T)
            if k + 2 >= n_demo and np.linalg.norm(pin.log3(G @ R.T)) < goal_threshold:
                converged = True
                break
        n = len(rotations)
        return OrientationRollout(t_all[:n], np.array(rotations), np.array(rates), converged)


__all__ = [
    "AMPLITUDE_EPS",
    "DMPParameters",
    "OrientationDMP",
    "OrientationRollout",
    "PositionDMP",
    "Rollout",
    "basis",
    "damping",
    "forcing",
]
