"""Faults during motion: the robot stops, the outcome says why, a rerun starts cleanly."""

from __future__ import annotations

import os
import signal
import threading
import time
from typing import Any

import numpy as np
import pytest
from robobasis.behaviors.reach import Reach
from robobasis.core.execution.errors import ExecutorFault
from robobasis.core.execution.executor import ExecutionReport, KinematicExecutor
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.framework.registry import RobotRegistry

from ._faulty_worlds import (
    DivergingWorld,
    DroppingWorld,
    FreezingWorld,
    HangingWorld,
    RunawayWorld,
    SlowWorld,
)

TARGET = {"target_position": [0.35, 0.05, 0.15], "orientation": [1, 0, 0, 0]}


def test_an_exception_mid_trajectory_fails_cleanly(
    connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The executor raising during a motion gives failed/executor_fault with the last known
    joints; the executor is left disconnected and a reconnect starts cleanly."""
    robot = connected("ur5")
    start = robot.state().joints.copy()

    def broken(self: KinematicExecutor, trajectory: Any) -> ExecutionReport:
        self._positions = np.array(trajectory.positions[len(trajectory.positions) // 2])
        raise RuntimeError("servo amplifier tripped")

    monkeypatch.setattr(KinematicExecutor, "_run", broken)
    out = Reach().run(robot, None, TARGET)
    assert out.status == "failed" and out.reason == "executor_fault"
    assert "RuntimeError: servo amplifier tripped" in out.message
    assert out.final_joints is not None and not np.allclose(out.final_joints, start)
    assert not robot.executor.connected
    monkeypatch.undo()
    robot.connect()
    assert Reach().run(robot, None, TARGET).status == "succeeded"


@pytest.fixture
def simulated(registry: RobotRegistry) -> Any:
    robot = registry.robot("hp3jc").reconfigured(executor="pybullet")
    robot.connect()
    yield robot
    robot.executor.disconnect()


def _faulty(robot: Any, world_class: type) -> Any:
    """The robot reconnected on a simulated world that injects one fault."""
    robot.executor.disconnect()
    robot.executor.world_class = world_class
    robot.connect()
    return robot


def test_a_simulator_disconnect_mid_trajectory_fails_cleanly(simulated: Any) -> None:
    """pybullet's connection dropping during the motion: failed with the reason; reconnect works."""
    _faulty(simulated, DroppingWorld)
    out = Reach().run(simulated, None, TARGET)
    assert out.status == "failed" and out.reason == "executor_fault"
    assert "failed during the motion" in out.message and not simulated.executor.connected
    simulated.executor.world_class = PybulletWorld
    simulated.connect()
    assert Reach().run(simulated, None, TARGET).status == "succeeded"


def test_the_watchdog_stops_an_overrunning_step(simulated: Any) -> None:
    """A simulation step slower than the deadline stops the motion and says which period."""
    _faulty(simulated, SlowWorld).executor.period_deadline = 0.2
    out = Reach().run(simulated, None, TARGET)
    assert out.status == "failed" and out.reason == "executor_fault"
    assert "watchdog: during control period 4 (t = 0.040 s)" in out.message
    assert "did not answer track within its 0.2 s deadline; it was killed" in out.message
    assert out.final_joints is not None and not simulated.executor.connected


def test_the_watchdog_ends_a_hung_step_within_its_deadline(simulated: Any) -> None:
    """A step that never returns: the simulation is killed at the deadline, the outcome is
    executor_fault with the joints measured last, and a reconnect starts cleanly."""
    _faulty(simulated, HangingWorld).executor.period_deadline = 0.5
    start = simulated.state().joints.copy()
    began = time.monotonic()
    out = Reach().run(simulated, None, TARGET)
    assert time.monotonic() - began < 30.0  # the step would hang for an hour
    assert (out.status, out.reason) == ("failed", "executor_fault")
    assert "did not answer track within its 0.5 s deadline; it was killed" in out.message
    assert out.final_joints is not None and not np.allclose(out.final_joints, start)
    simulated.executor.world_class = PybulletWorld
    simulated.connect()
    assert Reach().run(simulated, None, TARGET).status == "succeeded"


def test_the_watchdog_ends_a_frozen_simulation_process(simulated: Any) -> None:
    """The simulation's process frozen by the OS (SIGSTOP) mid-motion: the watchdog kills it
    and the motion fails with executor_fault instead of waiting for it."""
    # frozen at a known step, not after a wall-clock wait: a reach simulated faster than
    # real time could end before a timer fires
    _faulty(simulated, FreezingWorld).executor.period_deadline = 0.5
    out = Reach().run(simulated, None, TARGET)
    assert (out.status, out.reason) == ("failed", "executor_fault"), out.message
    assert "watchdog: during control period 2 (t = 0.020 s)" in out.message
    assert "did not answer track within its 0.5 s deadline; it was killed" in out.message
    assert not simulated.executor.connected


def during_motion(executor: Any, action: Any, moved: float = 0.05) -> threading.Thread:
    """A thread that calls action() once the executor's joints have moved `moved` rad from
    where the motion started: a point of the motion, not a wall-clock delay (the simulation
    runs tens of times faster than real time; a motion may be over in 0.1 s)."""

    def wait_then_act() -> None:
        deadline = time.monotonic() + 60.0
        while not executor.moving:
            if time.monotonic() > deadline:
                return
            time.sleep(0.001)
        start = executor.state().positions
        while np.abs(executor.state().positions - start).max() < moved:
            if not executor.moving or time.monotonic() > deadline:
                return
            time.sleep(0.0002)
        action()

    thread = threading.Thread(target=wait_then_act, daemon=True)
    thread.start()
    return thread


def test_executor_fault_carries_the_last_state() -> None:
    """ExecutorFault keeps the last known joints for the outcome."""
    fault = ExecutorFault("x", np.array([1.0, 2.0]))
    assert fault.last_positions is not None
    assert np.array_equal(fault.last_positions, [1.0, 2.0])


def test_a_sequence_records_the_fault_and_a_rerun_starts_cleanly(
    registry: RobotRegistry, connected: Any, monkeypatch: pytest.MonkeyPatch, tmp_path: Any
) -> None:
    """A fault in step 2 stops the sequence there with the reason; run again, it completes."""
    from robobasis.core.tasks.runner import run_sequence

    path = tmp_path / "task.yaml"
    path.write_text(
        "robot: ur5\nsteps:\n  - behavior: home\n  - id: go\n    behavior: reach\n"
        "    input: {target_position: [0.35, 0.05, 0.15], orientation: [1, 0, 0, 0]}\n"
        "  - behavior: home\n"
    )
    connected("ur5")
    original = KinematicExecutor._run
    calls = {"n": 0}

    def flaky(self: KinematicExecutor, trajectory: Any) -> ExecutionReport:
        calls["n"] += 1
        if calls["n"] == 2:
            raise ConnectionError("controller link lost")
        return original(self, trajectory)

    monkeypatch.setattr(KinematicExecutor, "_run", flaky)
    result = run_sequence(path, registry, progress=lambda _: None)
    assert result.status == "failed" and result.stopped_at == "go"
    assert "executor_fault" in result.reason and "controller link lost" in result.reason
    monkeypatch.undo()
    again = run_sequence(path, registry, progress=lambda _: None)
    assert again.status == "succeeded" and len(again.steps) == 3


def test_a_runaway_joint_stops_the_motion(simulated: Any) -> None:
    """A joint measured far above its velocity limit (a fault, a collision) stops the motion."""
    _faulty(simulated, RunawayWorld)
    out = Reach().run(simulated, None, TARGET)
    assert (
        out.status == "failed"
        and out.reason == "executor_fault"
        and "joint_l ran away" in out.message
    )


FAR = {"target_position": [0.30, -0.25, 0.35], "orientation": [1, 0, 0, 0], "speed_scale": 0.2}


def test_a_joint_measured_as_nan_stops_the_motion(simulated: Any) -> None:
    """A joint measured as NaN (a diverged simulation) fails the controller's limit check,
    which names it, instead of passing every comparison."""
    _faulty(simulated, DivergingWorld)
    out = Reach().run(simulated, None, TARGET)
    assert (out.status, out.reason) == ("failed", "executor_fault"), out.message
    assert "joints left their limits" in out.message
    assert "joint_l = nan, not a position" in out.message


def test_stop_from_another_thread_ends_a_simulated_motion(simulated: Any) -> None:
    """stop() from another thread mid-motion: the behavior fails with reason stopped and the
    joints it rests at, short of the target; the robot is held at rest, still connected,
    within a control period and the brake of where the stop came."""
    executor = simulated.executor
    when: dict[str, Any] = {}

    def stop() -> None:
        when["q"] = executor.state().positions
        executor.stop()
        when["moving"] = executor.moving

    stopper = during_motion(executor, stop)
    out = Reach().run(simulated, None, FAR)
    stopper.join()
    assert (out.status, out.reason) == ("failed", "stopped"), out.message
    assert "stop() was called" in out.message and when["moving"] is False
    assert out.final_joints is not None
    assert executor.connected
    state = executor.state()
    assert np.allclose(state.positions, out.final_joints) and np.abs(state.velocities).max() < 1e-3
    # a 0.327 rad overrun was the bug; one period at full speed plus braking is far less
    assert np.abs(state.positions - when["q"]).max() < 0.05
    assert Reach().run(simulated, None, FAR).status == "succeeded"


def test_stop_from_another_thread_ends_a_real_time_kinematic_motion(
    connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The kinematic executor playing in real time stops where it is on stop() from another
    thread: failed/stopped with joints strictly between the start and the goal."""
    robot = connected("ur5")
    # through monkeypatch: the session's robot goes back to instant motions after the test,
    # whatever its end (the other tests' UR5 motions ran on the wall clock after a failure)
    monkeypatch.setattr(robot.executor, "real_time", True)
    start = robot.state().joints.copy()
    stopper = during_motion(robot.executor, robot.executor.stop)
    out = Reach().run(robot, None, FAR)
    stopper.join()
    assert (out.status, out.reason) == ("failed", "stopped"), out.message
    assert out.final_joints is not None
    assert not np.allclose(out.final_joints, start) and robot.executor.connected
    assert np.allclose(robot.state().joints, out.final_joints)
    robot.executor.real_time = False
    assert Reach().run(robot, None, FAR).status == "succeeded"


def test_ctrl_c_during_a_motion_stops_it_and_restores_the_handler(simulated: Any) -> None:
    """Ctrl-C (SIGINT to this process) mid-motion is a stop: failed/stopped naming Ctrl-C,
    the robot held; Python's own handler is back afterwards."""
    before = signal.getsignal(signal.SIGINT)
    interrupter = during_motion(simulated.executor, lambda: os.kill(os.getpid(), signal.SIGINT))
    out = Reach().run(simulated, None, FAR)
    interrupter.join()
    assert (out.status, out.reason) == ("failed", "stopped"), out.message
    assert "(Ctrl-C)" in out.message and simulated.executor.connected
    assert signal.getsignal(signal.SIGINT) is before


def test_the_watchdog_stops_a_real_time_kinematic_motion_that_stalls(
    connected: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A control period of the real-time kinematic executor ending 0.8 s late (a stall) stops
    the motion with executor_fault and the joints it had reached."""
    robot = connected("ur5")
    # through monkeypatch, undone after the test: set on the session's robot directly, they
    # made every later UR5 motion of the suite play on the wall clock (the learned-skill
    # reach took 13.5 s instead of 0.6) under a 0.25 s watchdog
    monkeypatch.setattr(robot.executor, "real_time", True)
    monkeypatch.setattr(robot.executor, "period_deadline", 0.25)
    original = JointTrajectory.sample
    calls = {"n": 0}

    def stalling(self: JointTrajectory, t: float) -> Any:
        calls["n"] += robot.executor.moving
        if calls["n"] == 20:
            time.sleep(0.8)
        return original(self, t)

    monkeypatch.setattr(JointTrajectory, "sample", stalling)
    out = Reach().run(robot, None, FAR)
    assert (out.status, out.reason) == ("failed", "executor_fault"), out.message
    assert "watchdog: the control period ending at" in out.message
    assert "late, beyond its 0.25 s deadline" in out.message


def test_a_ctrl_c_as_a_motion_ends_is_not_lost(registry: RobotRegistry) -> None:
    """Ctrl-C arriving after the motion's last stop check (here: as the executor returns)
    interrupts once the motion has ended (KeyboardInterrupt), instead of being swallowed by
    the stop request nothing will read; the robot rests at the end, connected, and Python's
    handler is back. (A one-worker sweep under load once ran to its end through a Ctrl-C.)"""
    from robobasis.core.execution.executor import KinematicExecutor
    from robobasis.core.execution.trajectory import time_parameterize

    class LateCtrlC(KinematicExecutor):
        def _run(self, trajectory: Any) -> Any:
            report = super()._run(trajectory)
            signal.raise_signal(signal.SIGINT)  # handled here, before execute() returns
            return report

    model = registry.robot("ur5").model
    executor = LateCtrlC(model)
    executor.connect(registry.robot("ur5").home)
    start = executor.state().positions
    path = np.linspace(start, start + 0.1, 5)
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        executor.execute(time_parameterize(path, model.limits))
    assert executor.connected and np.allclose(executor.state().positions, path[-1])
    assert signal.getsignal(signal.SIGINT) is before


def _press(number: int, go: threading.Event, delay: float, sent: threading.Event) -> None:
    """Signal `number` to this process delay seconds after go, then sent."""
    go.wait()
    time.sleep(delay)
    os.kill(os.getpid(), number)
    sent.set()


class _Terminated(Exception):
    """What the SIGTERM handler below raises (robobasis view's exits)."""


def _terminate(signum: int, frame: Any) -> None:
    raise _Terminated


@pytest.mark.parametrize(
    ("number", "handler", "interrupt"),
    # Ctrl-C as Python's own handler raises it, installed here: a suite started in the
    # background (`make test &`, nohup) inherits SIGINT ignored, and no press would land
    [
        (signal.SIGINT, signal.default_int_handler, KeyboardInterrupt),
        (signal.SIGTERM, _terminate, _Terminated),
    ],
    ids=["ctrl-c", "sigterm-handled"],
)
def test_an_interrupt_between_motions_leaves_the_simulation_stoppable(
    simulated: Any,
    number: int,
    handler: Any,
    interrupt: type[BaseException],
) -> None:
    """Ctrl-C (or a SIGTERM that a handler turns into an exception, as `robobasis view`
    does) landing at any moment of the requests to the simulation (state reads between
    motions) interrupts once the reply is in: the pipe is never left mid-message, so the same
    simulation answers afterwards and the robot can still be held (an interrupt between a
    reply's bytes cost the simulation: the main job's Ctrl-C test then ended in 'the
    simulation of hp3jc is not running')."""
    import random

    original = signal.signal(number, handler)
    installed = signal.getsignal(number)
    executor = simulated.executor
    pid = executor.simulation.pid
    rng = random.Random(0)
    during_reads = 0
    try:
        for _ in range(150):
            go, sent = threading.Event(), threading.Event()
            presser = threading.Thread(
                target=_press, args=(number, go, rng.uniform(0.0, 0.002), sent)
            )
            presser.start()
            read = False
            try:
                go.set()
                for _ in range(20):
                    executor.state()
                read = True
                sent.wait()  # a signal that came after the reads lands here, or in the sleep
                time.sleep(0.05)
            except interrupt:
                during_reads += not read
            presser.join()
            executor.state()  # answers: the pipe is in step
        assert signal.getsignal(number) is installed  # back after every request
    finally:
        if original is not None:
            signal.signal(number, original)
    assert during_reads >= 100  # most came in the middle of the requests
    assert executor.simulation.pid == pid and executor.connected
    executor.stop()


def test_a_disconnect_whose_stop_fails_still_releases(registry: RobotRegistry) -> None:
    """disconnect() with a stop that fails raises that failure, but the executor is released:
    connect starts afresh (a run's cleanup must not leave it half connected)."""

    class Unstoppable(KinematicExecutor):
        def _stop(self) -> None:
            raise ExecutorFault("the connection is lost", None)

    robot = registry.robot("ur5")
    executor = Unstoppable(robot.model)
    executor.connect(robot.home)
    with pytest.raises(ExecutorFault, match="the connection is lost"):
        executor.disconnect()
    assert not executor.connected
    executor.connect(robot.home)
    assert executor.connected
