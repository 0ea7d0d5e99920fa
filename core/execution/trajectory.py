"""Joint trajectories, and their time parameterization under velocity and acceleration limits.

A path (joint waypoints) is timed by a speed profile along it: a forward and a backward
pass bound the path speed at each waypoint by the velocity limits, by the acceleration
limits (along each segment and at each corner, where the direction of motion changes), and
by rest at both ends. A final check measures the timed trajectory by finite differences and,
should discretisation leave an excess, slows the whole trajectory down until it fits; the
path itself is never changed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.errors import InvalidValue
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import JointLimits


@dataclass(frozen=True)
class JointTrajectory:
    """Timed joint waypoints; positions are linear between them."""

    times: FloatArray
    """Seconds from the start, strictly increasing, times[0] == 0 (shape N)."""
    positions: FloatArray
    """Joint positions (shape N x dof)."""
    velocities: FloatArray
    """Joint velocities at the waypoints (shape N x dof)."""

    def __post_init__(self) -> None:
        t, q, v = self.times, self.positions, self.velocities
        if t.ndim != 1 or q.ndim != 2 or q.shape[0] != t.shape[0] or v.shape != q.shape:
            raise InvalidValue(
                f"trajectory shapes do not match: times {t.shape}, positions {q.shape}, "
                f"velocities {v.shape}"
            )
        if t.shape[0] < 1:
            raise InvalidValue("a trajectory needs at least one waypoint")
        if not (np.isfinite(t).all() and np.isfinite(q).all() and np.isfinite(v).all()):
            raise InvalidValue("trajectory values must be finite")
        if t[0] != 0.0 or (t.shape[0] > 1 and np.any(np.diff(t) <= 0)):
            raise InvalidValue("trajectory times must start at 0 and increase strictly")
        for array in (t, q, v):
            array.setflags(write=False)

    @property
    def duration(self) -> float:
        """Seconds from the first waypoint to the last."""
        return float(self.times[-1])

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.positions.shape[1])

    def segment_velocities(self) -> FloatArray:
        """Mean joint velocity over each segment (shape N-1 x dof)."""
        if self.times.shape[0] < 2:
            return np.zeros((0, self.dof))
        return np.diff(self.positions, axis=0) / np.diff(self.times)[:, None]

    def peak_accelerations(self) -> FloatArray:
        """Largest acceleration of each joint between consecutive segments (shape dof)."""
        v = self.segment_velocities()
        if v.shape[0] < 1:
            return np.zeros(self.dof)
        dt = np.diff(self.times)
        # rest at both ends: the first and last segments start and stop at zero velocity
        v = np.vstack([np.zeros(self.dof), v, np.zeros(self.dof)])
        spans = np.concatenate([[dt[0]], (dt[:-1] + dt[1:]) / 2, [dt[-1]]])
        return np.asarray(np.max(np.abs(np.diff(v, axis=0)) / spans[:, None], axis=0))

    def limit_ratio(self, velocity: FloatArray, acceleration: FloatArray) -> float:
        """How many times too fast the trajectory is for these limits (<= 1: within them):
        the uniform slow-down that brings it inside, since slowing by c divides velocities by
        c and accelerations by c^2."""
        v_ratio = float(np.max(np.abs(self.segment_velocities()) / velocity, initial=0.0))
        a_ratio = float(np.max(self.peak_accelerations() / acceleration, initial=0.0))
        return max(v_ratio, math.sqrt(a_ratio))

    def sample(self, t: float) -> FloatArray:
        """Positions at time t (clamped to the trajectory's span)."""
        if t <= 0 or self.times.shape[0] == 1:
            return np.array(self.positions[0])
        if t >= self.duration:
            return np.array(self.positions[-1])
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        w = (t - self.times[k]) / (self.times[k + 1] - self.times[k])
        return np.asarray(self.positions[k] * (1 - w) + self.positions[k + 1] * w)

    def samples(self, times: ArrayLike) -> FloatArray:
        """Positions at each of times (len(times) x dof), exactly as `sample` gives them one
        by one, in one pass."""
        t = np.asarray(times, dtype=float)
        if self.times.shape[0] == 1:
            return np.repeat(self.positions[:1], len(t), axis=0)
        last = len(self.times) - 2
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, last)
        span = self.times[k + 1] - self.times[k]
        w = np.where(span > 0, (t - self.times[k]) / np.where(span > 0, span, 1.0), 0.0)
        w = np.where(t >= self.duration, 1.0, np.where(t <= 0, 0.0, w))[:, None]
        k = np.where(t >= self.duration, last, k)
        return np.asarray(self.positions[k] * (1 - w) + self.positions[k + 1] * w)


def time_parameterize(
    path: ArrayLike, limits: JointLimits, *, speed_scale: float = 1.0
) -> JointTrajectory:
    """Time a joint path to rest-to-rest motion within the velocity and acceleration limits.

    speed_scale in (0, 1] scales both limits down (e.g. 0.5 for half speed).
    """
    q = np.asarray(path, dtype=float)
    if q.ndim != 2 or q.shape[0] < 1:
        raise InvalidValue(f"path must be N x dof waypoints, got shape {q.shape}")
    if not 0 < speed_scale <= 1:
        raise InvalidValue(f"speed_scale must be in (0, 1], got {speed_scale}")
    if q.shape[0] == 1 or not np.any(np.abs(np.diff(q, axis=0)) > 0):
        return JointTrajectory(np.zeros(1), q[:1].copy(), np.zeros((1, q.shape[1])))
    # Drop repeated waypoints: zero-length segments have no time of their own.
    keep = np.concatenate([[True], np.any(np.abs(np.diff(q, axis=0)) > 1e-12, axis=1)])
    q = q[keep]
    if q.shape[0] == 2:  # a straight segment: split it so the profile can rise and fall
        q = np.linspace(q[0], q[1], 9)
    vmax, amax = limits.velocity * speed_scale, limits.acceleration * speed_scale
    dq = np.diff(q, axis=0)  # per segment, per unit of the path parameter u (one per segment)
    with np.errstate(divide="ignore"):
        seg_speed = np.min(vmax / np.abs(dq), axis=1)  # du/dt allowed by the velocity limits
        seg_accel = np.min(amax / np.abs(dq), axis=1)  # d2u/dt2 allowed along each segment
        corner = np.abs(np.diff(dq, axis=0))  # change of direction at the inner waypoints
        corner_speed = np.sqrt(np.min(amax / corner, axis=1))
    n = q.shape[0]
    cap = np.full(n, np.inf)
    cap[:-1] = np.minimum(cap[:-1], seg_speed)
    cap[1:] = np.minimum(cap[1:], seg_speed)
    cap[1:-1] = np.minimum(cap[1:-1], corner_speed)
    cap[0] = cap[-1] = 0.0
    speed = cap.copy()
    for k in range(n - 1):
        speed[k + 1] = min(speed[k + 1], math.sqrt(speed[k] ** 2 + 2 * seg_accel[k]))
    for k in range(n - 2, -1, -1):
        speed[k] = min(speed[k], math.sqrt(speed[k + 1] ** 2 + 2 * seg_accel[k]))
    dt = 2.0 / (speed[:-1] + speed[1:])
    # the profile holds the limits in the continuum; the finite differences may not quite
    trajectory, _ = slowed_to_limits(lambda c: _with_times(q, dt * c), vmax, amax)
    return trajectory


def slowed_to_limits(
    timed: Callable[[float], JointTrajectory], velocity: FloatArray, acceleration: FloatArray
) -> tuple[JointTrajectory, float]:
    """timed(c) is a trajectory with its times scaled by c; the smallest c >= 1 (within
    0.01 %) whose trajectory holds the velocity and acceleration limits, and that trajectory."""
    factor = 1.0
    trajectory = timed(factor)
    for _ in range(30):  # each pass scales exactly; more than two means rounding noise
        need = trajectory.limit_ratio(velocity, acceleration)
        if need <= 1.0:
            return trajectory, factor
        factor *= need * 1.0001
        trajectory = timed(factor)
    raise AssertionError(f"the slow-down did not converge (factor {factor:.6g})")


def _with_times(q: FloatArray, dt: FloatArray) -> JointTrajectory:
    times = np.concatenate([[0.0], np.cumsum(dt)])
    seg_v = np.diff(q, axis=0) / dt[:, None]
    velocities = np.zeros_like(q)
    velocities[1:-1] = (seg_v[:-1] + seg_v[1:]) / 2
    return JointTrajectory(times, q.copy(), velocities)
