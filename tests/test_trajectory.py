"""Time parameterization: rest to rest, inside the velocity and acceleration limits."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.execution.trajectory import JointTrajectory, time_parameterize
from robobasis.core.kinematics.model import RobotModel


def _curved_path(model: RobotModel, rng: np.random.Generator) -> np.ndarray:
    lim = model.limits
    a, b, c = (rng.uniform(lim.lower * 0.5, lim.upper * 0.5) for _ in range(3))
    s = np.linspace(0, 1, 200)[:, None]
    return (1 - s) ** 2 * a + 2 * s * (1 - s) * b + s**2 * c  # a quadratic Bezier curve


def test_velocity_and_acceleration_stay_within_the_limits(
    model: RobotModel, rng: np.random.Generator
) -> None:
    """Finite differences of the timed trajectory respect both limits on every joint."""
    for _ in range(5):
        trajectory = time_parameterize(_curved_path(model, rng), model.limits)
        assert np.all(np.abs(trajectory.segment_velocities()) <= model.limits.velocity * (1 + 1e-9))
        assert np.all(trajectory.peak_accelerations() <= model.limits.acceleration * (1 + 1e-9))


def test_limits_are_used_not_just_respected(ur5_model: RobotModel) -> None:
    """A long joint move reaches at least 90 % of the binding velocity limit."""
    path = np.linspace(np.zeros(6), np.array([3.0, 0, 0, 0, 0, 0]), 300)
    trajectory = time_parameterize(path, ur5_model.limits)
    peak = np.abs(trajectory.segment_velocities()[:, 0]).max()
    assert peak >= 0.9 * ur5_model.limits.velocity[0]


def test_speed_scale_scales_both_limits(ur5_model: RobotModel) -> None:
    """Half the speed scale: a short (acceleration-bound) move takes sqrt(2) times longer, a
    long (velocity-bound) one nearly twice as long, and peak speed halves."""
    short = np.linspace(np.zeros(6), np.full(6, 0.8), 100)
    ratio = (
        time_parameterize(short, ur5_model.limits, speed_scale=0.5).duration
        / time_parameterize(short, ur5_model.limits).duration
    )
    assert np.isclose(ratio, np.sqrt(2), rtol=0.02)
    long = np.linspace(np.zeros(6), np.full(6, 6.0), 600)
    v, a = ur5_model.limits.velocity[0], ur5_model.limits.acceleration[0]  # joints 1-3 bind
    for scale in (1.0, 0.5):
        trapezoid = 6.0 / (v * scale) + (v * scale) / (a * scale)  # cruise plus both ramps
        timed = time_parameterize(long, ur5_model.limits, speed_scale=scale)
        assert np.isclose(timed.duration, trapezoid, rtol=0.02)
        assert np.abs(timed.segment_velocities()).max() <= v * scale * (1 + 1e-9)


def test_two_point_path_is_rest_to_rest(hp3jc_model: RobotModel) -> None:
    """A bare start-goal pair is timed with a rising and falling profile, ending at the goal."""
    goal = np.array([0.5, -0.3, 0.2, 0.0, 0.1, 0.0])
    trajectory = time_parameterize(np.vstack([np.zeros(6), goal]), hp3jc_model.limits)
    assert np.allclose(trajectory.positions[-1], goal)
    assert np.allclose(trajectory.velocities[0], 0) and np.allclose(trajectory.velocities[-1], 0)


def test_no_motion_is_a_single_waypoint(ur5_model: RobotModel) -> None:
    """A path that does not move gives a zero-length trajectory."""
    trajectory = time_parameterize(np.zeros((5, 6)), ur5_model.limits)
    assert trajectory.duration == 0.0 and trajectory.positions.shape == (1, 6)


def test_trajectory_validates_its_arrays() -> None:
    """Shapes, finiteness and increasing times are checked when a trajectory is made."""
    with pytest.raises(ValueError, match="increase strictly"):
        JointTrajectory(np.array([0.0, 0.0]), np.zeros((2, 2)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="finite"):
        JointTrajectory(np.array([0.0, 1.0]), np.array([[0, np.nan], [0, 0]]), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="shapes do not match"):
        JointTrajectory(np.array([0.0, 1.0]), np.zeros((3, 2)), np.zeros((3, 2)))


def test_sample_interpolates_linearly() -> None:
    """sample(t) interpolates between waypoints and clamps outside the span."""
    trajectory = JointTrajectory(np.array([0.0, 2.0]), np.array([[0.0], [1.0]]), np.zeros((2, 1)))
    assert np.allclose(trajectory.sample(0.5), [0.25]) and np.allclose(
        trajectory.sample(9.0), [1.0]
    )


def test_samples_at_many_times_are_sample_s_exactly(
    ur5_model: RobotModel, rng: np.random.Generator
) -> None:
    """samples(times) equals sample(t) at each time, bit for bit: before the start, after
    the end, at every knot and in between, and for a single-waypoint trajectory."""
    for _ in range(20):
        path = [ur5_model.random_configuration(rng) for _ in range(int(rng.integers(2, 7)))]
        trajectory = time_parameterize(np.array(path), ur5_model.limits, speed_scale=0.7)
        times = np.concatenate(
            [rng.uniform(-1.0, trajectory.duration + 1.0, 100), trajectory.times]
        )
        one_by_one = np.array([trajectory.sample(t) for t in times])
        assert np.array_equal(trajectory.samples(times), one_by_one)
    still = time_parameterize(np.array(path[:1]), ur5_model.limits)
    times = np.array([-1.0, 0.0, 2.0])
    assert np.array_equal(still.samples(times), np.array([still.sample(t) for t in times]))
