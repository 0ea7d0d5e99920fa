"""Faults during motion: the robot stops, the outcome says why, a rerun starts cleanly."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pybullet as p
import pytest
from robobasis.behaviors.reach import Reach
from robobasis.core.execution.errors import ExecutorFault
from robobasis.core.execution.executor import ExecutionReport, KinematicExecutor
from robobasis.core.framework.registry import RobotRegistry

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


def test_a_simulator_disconnect_mid_trajectory_fails_cleanly(
    simulated: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """pybullet's connection dropping during the motion: failed with the reason; reconnect works."""
    world = simulated.executor.world
    calls = {"n": 0}
    step = world.step

    def dropping() -> None:
        calls["n"] += 1
        if calls["n"] == 100:
            p.disconnect(world.client)
        step()

    monkeypatch.setattr(world, "step", dropping)
    out = Reach().run(simulated, None, TARGET)
    assert out.status == "failed" and out.reason == "executor_fault"
    assert "failed during the motion" in out.message and not simulated.executor.connected
    simulated.connect()
    assert Reach().run(simulated, None, TARGET).status == "succeeded"


def test_the_watchdog_stops_an_overrunning_segment(
    simulated: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A simulation step slower than its deadline stops the motion and says which segment."""
    simulated.executor.step_deadline = 0.05
    world = simulated.executor.world
    step = world.step
    calls = {"n": 0}

    def slow() -> None:
        calls["n"] += 1
        if calls["n"] == 50:
            time.sleep(0.2)
        step()

    monkeypatch.setattr(world, "step", slow)
    out = Reach().run(simulated, None, TARGET)
    assert out.status == "failed" and out.reason == "executor_fault"
    assert "watchdog: segment 49" in out.message and "overran its deadline" in out.message
    assert out.final_joints is not None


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


def test_a_runaway_joint_stops_the_motion(simulated: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    """A joint measured far above its velocity limit (a fault, a collision) stops the motion."""
    world = simulated.executor.world
    joints = world.joints
    calls = {"n": 0}

    def runaway() -> Any:
        q, v = joints()
        calls["n"] += 1
        if calls["n"] > 30:
            v = v.copy()
            v[1] = 10 * simulated.model.limits.velocity[1]
        return q, v

    monkeypatch.setattr(world, "joints", runaway)
    out = Reach().run(simulated, None, TARGET)
    assert (
        out.status == "failed"
        and out.reason == "executor_fault"
        and "joint_l ran away" in out.message
    )
