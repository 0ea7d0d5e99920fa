"""The executor lifecycle and its refusals: nothing moves before connect or out of limits."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from robobasis.core.execution.errors import ExecutorError, TrajectoryRefused
from robobasis.core.execution.executor import KinematicExecutor
from robobasis.core.execution.trajectory import JointTrajectory, time_parameterize
from robobasis.core.kinematics.model import RobotModel


def _move(model: RobotModel, start: np.ndarray, goal: np.ndarray) -> JointTrajectory:
    return time_parameterize(np.linspace(start, goal, 50), model.limits)


def test_no_motion_before_connect(ur5_model: RobotModel) -> None:
    """execute and state raise before connect, naming the fix."""
    executor = KinematicExecutor(ur5_model)
    trajectory = _move(ur5_model, np.zeros(6), np.full(6, 0.1))
    with pytest.raises(ExecutorError, match="not connected \\(call connect first\\)"):
        executor.execute(trajectory)
    with pytest.raises(ExecutorError, match="not connected"):
        executor.state()


def test_stop_is_idempotent(ur5_model: RobotModel) -> None:
    """stop may be called before connect, twice, and after disconnect."""
    executor = KinematicExecutor(ur5_model)
    executor.stop()
    executor.connect(np.zeros(6))
    executor.stop()
    executor.stop()
    executor.disconnect()
    executor.stop()
    assert not executor.connected


def test_connecting_twice_is_refused(ur5_model: RobotModel) -> None:
    """A connected executor must be disconnected before it connects again."""
    executor = KinematicExecutor(ur5_model)
    executor.connect(np.zeros(6))
    with pytest.raises(ExecutorError, match="already connected"):
        executor.connect(np.zeros(6))


def test_reaches_the_commanded_configuration(model: RobotModel) -> None:
    """The kinematic executor ends exactly at the trajectory's last waypoint."""
    executor = KinematicExecutor(model)
    start = (model.limits.lower + model.limits.upper) / 2
    goal = start + 0.3 * (model.limits.upper - start)
    executor.connect(start)
    report = executor.execute(_move(model, start, goal))
    assert np.array_equal(executor.state().positions, goal)
    assert report.duration > 0 and executor.state().time == report.duration


def test_refuses_positions_outside_the_limits(hp3jc_model: RobotModel) -> None:
    """A waypoint beyond a limit is refused before any motion, naming joint and bound."""
    executor = KinematicExecutor(hp3jc_model)
    executor.connect(np.zeros(6))
    positions = np.linspace(np.zeros(6), np.array([0, 2.5, 0, 0, 0, 0]), 20)
    trajectory = JointTrajectory(np.linspace(0, 10, 20), positions, np.zeros_like(positions))
    with pytest.raises(TrajectoryRefused, match=r"puts joint_l at .* outside its limit 1\.91986"):
        executor.execute(trajectory)
    assert np.array_equal(executor.state().positions, np.zeros(6))


def test_refuses_velocities_above_the_limits(ur5_model: RobotModel) -> None:
    """A trajectory too fast for a joint is refused, not slowed or clipped."""
    executor = KinematicExecutor(ur5_model)
    executor.connect(np.zeros(6))
    positions = np.array([np.zeros(6), np.array([1.0, 0, 0, 0, 0, 0])])
    trajectory = JointTrajectory(np.array([0.0, 0.1]), positions, np.zeros((2, 6)))
    with pytest.raises(
        TrajectoryRefused, match=r"moves shoulder_pan_joint at 10 rad/s, above its limit 3\.15"
    ):
        executor.execute(trajectory)
    assert np.array_equal(executor.state().positions, np.zeros(6))


def test_refuses_a_trajectory_that_starts_elsewhere(ur5_model: RobotModel) -> None:
    """A trajectory must start at the current joints."""
    executor = KinematicExecutor(ur5_model)
    executor.connect(np.zeros(6))
    with pytest.raises(TrajectoryRefused, match=r"starts 0\.5 rad away"):
        executor.execute(_move(ur5_model, np.full(6, 0.5), np.full(6, 0.6)))


def test_connect_outside_the_limits_is_refused(hp3jc_model: RobotModel) -> None:
    """The executor cannot start from an out-of-limit configuration."""
    with pytest.raises(
        ExecutorError, match="initial configuration outside the limits: joint_l = 3"
    ):
        KinematicExecutor(hp3jc_model).connect([0, 3, 0, 0, 0, 0])


def test_a_trajectory_longer_than_the_robot_bound_is_refused(registry: Any) -> None:
    """A 1 % speed motion longer than robots.ur5.max_trajectory_duration is refused before
    any motion, naming the duration, the bound and where to raise it."""
    robot = registry.robot("ur5").reconfigured(max_trajectory_duration=5.0)
    robot.connect()
    start = robot.state().joints.copy()
    slow = time_parameterize(
        np.linspace(start, start + 0.5, 20), robot.model.limits, speed_scale=0.01
    )
    with pytest.raises(TrajectoryRefused) as info:
        robot.executor.execute(slow)
    assert f"the trajectory lasts {slow.duration:.6g} s, longer than ur5's bound of 5 s" in str(
        info.value
    )
    assert "raise robots.ur5.max_trajectory_duration in plugins.toml" in str(info.value)
    assert np.array_equal(robot.state().joints, start)


@pytest.mark.parametrize("scale", [1e-300, 1e-6, 0.0099])
def test_speed_scales_below_one_percent_are_refused(connected: Any, scale: float) -> None:
    """speed_scale 1e-300 (a 1e299 s motion) or 1e-6 (40 h) is invalid input naming the field."""
    from robobasis.behaviors.reach import Reach

    robot = connected("ur5")
    out = Reach().run(
        robot,
        None,
        {"target_position": [0.35, 0.05, 0.15], "orientation": [1, 0, 0, 0], "speed_scale": scale},
    )
    assert (out.status, out.reason) == ("refused", "invalid_input")
    assert "speed_scale" in out.message and "greater than or equal to 0.01" in out.message


def test_listeners_hear_each_motion_as_it_ran(ur5_model: RobotModel) -> None:
    """An ideal executor tells its listeners each motion it ran, the commanded waypoints as
    what was executed; a refused trajectory moved nothing and is not told."""
    executor = KinematicExecutor(ur5_model)
    heard: list[Any] = []
    executor.motion_listeners.append(heard.append)
    executor.connect(np.zeros(6))
    trajectory = _move(ur5_model, np.zeros(6), np.full(6, 0.2))
    executor.execute(trajectory)
    with pytest.raises(TrajectoryRefused):
        executor.execute(_move(ur5_model, np.full(6, 0.5), np.full(6, 0.6)))  # not from here
    assert len(heard) == 1
    motion = heard[0]
    assert motion.ended == "completed" and motion.commanded is trajectory
    assert np.array_equal(motion.times, trajectory.times)
    assert np.array_equal(motion.positions, trajectory.positions)


def test_a_stopped_motion_is_told_where_it_rests(ur5_model: RobotModel) -> None:
    """A real-time motion stopped from another thread is told as stopped, its samples
    ending where the robot is held, before the commanded end."""
    import threading

    from robobasis.core.execution.errors import MotionStopped

    executor = KinematicExecutor(ur5_model, real_time=True)
    heard: list[Any] = []
    executor.motion_listeners.append(heard.append)
    executor.connect(np.zeros(6))
    trajectory = _move(ur5_model, np.zeros(6), np.full(6, 1.0))
    threading.Timer(0.15, executor.stop).start()
    with pytest.raises(MotionStopped):
        executor.execute(trajectory)
    (motion,) = heard
    assert motion.ended == "stopped"
    assert 0.1 < motion.times[-1] < trajectory.duration
    assert np.allclose(motion.positions[-1], executor.state().positions)
    assert np.all(np.diff(motion.times) > 0)


def test_a_failing_listener_changes_nothing_the_motion_did(
    ur5_model: RobotModel, caplog: pytest.LogCaptureFixture
) -> None:
    """A listener that raises is logged with its traceback; the motion's report is returned
    and the listeners after it are still told."""
    executor = KinematicExecutor(ur5_model)
    heard: list[Any] = []

    def broken(motion: Any) -> None:
        raise RuntimeError("viewer gone")

    executor.motion_listeners += [broken, heard.append]
    executor.connect(np.zeros(6))
    report = executor.execute(_move(ur5_model, np.zeros(6), np.full(6, 0.2)))
    assert np.allclose(report.final_positions, 0.2) and len(heard) == 1
    assert "a motion listener of the kinematic executor of ur5 failed" in caplog.text
    assert "viewer gone" in caplog.text
