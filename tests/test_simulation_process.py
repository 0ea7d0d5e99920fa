"""The supervised simulation process: requests, streams, and the halt flag."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator

import numpy as np
import pytest
from robobasis.core.execution.simulation_process import SimulationLost, SimulationProcess
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot

from ._faulty_worlds import HangingWorld, SteadyButSlowWorld

PERIOD = 10


@pytest.fixture(scope="module")
def ur5(registry: RobotRegistry) -> Robot:
    return registry.robot("ur5")


@pytest.fixture
def simulation(ur5: Robot) -> Iterator[SimulationProcess]:
    process = SimulationProcess(ur5.model, ur5.world_T_base, time_step=1e-3)
    process.call("set_joints", ur5.home)
    yield process
    process.close()


def _ramp(ur5: Robot, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """desired, velocity of a slow ramp of every joint away from home (0.3 rad/s)."""
    t = np.arange(1, steps + 1)[:, None] * 1e-3
    desired = ur5.home + 0.3 * t
    return desired, np.full_like(desired, 0.3)


def test_a_stream_sends_one_part_per_period_then_ends(
    simulation: SimulationProcess, ur5: Robot
) -> None:
    """track streams a result per control period, numbered by its first step, and the
    request then ends: the next request is answered (the pipe is in step)."""
    desired, velocity = _ramp(ur5, 95)
    parts = list(simulation.stream("track", desired, velocity, PERIOD, 10))
    assert [part.first_step for part in parts] == list(range(0, 95, PERIOD))
    assert [len(part.positions) for part in parts] == [10] * 9 + [5]
    assert all(part.fault is None for part in parts)
    q, _ = simulation.call("joints")
    assert np.allclose(q, parts[-1].positions[-1])
    assert np.abs(q - desired[-1]).max() < 0.01  # it tracked the ramp


def test_closing_a_stream_halts_the_child_at_its_next_period(
    simulation: SimulationProcess, ur5: Robot
) -> None:
    """A stream closed after its first part raises the halt flag: the child stops tracking
    within a few periods of it (not at the end of the 2000 steps), and the next request gets
    its own reply, not a part of the stream."""
    desired, velocity = _ramp(ur5, 2000)
    stream = simulation.stream("track", desired, velocity, PERIOD, 10)
    with contextlib.closing(stream):
        first = next(stream)
    assert first.first_step == 0
    q, _ = simulation.call("joints")
    steps_run = int(np.argmin(np.abs(desired - q).max(axis=1))) + 1
    assert steps_run < 2000 // 4, f"the child ran {steps_run} of 2000 steps after the halt"
    pose = simulation.call("tool_pose")
    assert np.allclose(pose.translation, (ur5.world_T_base * ur5.model.fk(q)).translation)


def test_try_call_answers_when_the_turn_is_free_and_gives_up_behind_a_stream(
    simulation: SimulationProcess, ur5: Robot
) -> None:
    """try_call makes the request when the simulation's turn is free; while a stream holds
    the turn it gives up after `wait` seconds without sending anything (the stream's parts
    and the next request's reply stay in step)."""
    done, (q, _) = simulation.try_call("joints", wait=0.01)
    assert done and np.allclose(q, ur5.home)
    desired, velocity = _ramp(ur5, 2000)
    stream = simulation.stream("track", desired, velocity, PERIOD, 10)
    with contextlib.closing(stream):
        first = next(stream)
        t0 = time.perf_counter()
        assert simulation.try_call("joints", wait=0.01) == (False, None)
        assert time.perf_counter() - t0 < 1.0
        assert next(stream).first_step == first.first_step + PERIOD
    done, (q, _) = simulation.try_call("joints", wait=0.01)
    assert done and np.isfinite(q).all()


def test_the_halt_flag_ends_streams_early_until_resume_lowers_it(
    simulation: SimulationProcess, ur5: Robot
) -> None:
    """halt() during a stream ends it early (its end arrives: the loop finishes on its own);
    the next stream ends at once while the flag stays raised, and runs to its end after
    resume()."""
    desired, velocity = _ramp(ur5, 2000)
    received = 0
    for _ in simulation.stream("track", desired, velocity, PERIOD, 10):
        received += 1
        if received == 2:
            simulation.halt()
    assert 2 <= received < 2000 // PERIOD
    back, still = _ramp(ur5, 30)
    simulation.call("set_joints", ur5.home)
    assert list(simulation.stream("track", back, still, PERIOD, 10)) == []
    simulation.resume()
    parts = list(simulation.stream("track", back, still, PERIOD, 10))
    assert len(parts) == 3


def test_parts_carry_several_periods_and_the_counter_each_one(
    simulation: SimulationProcess, ur5: Robot
) -> None:
    """With three periods per part, the parts start every 30 steps and hold all their
    periods' rows (the last part the rest); the progress counter and the shared joints
    end at the last step, as measured; settling reports its steps four periods at a time."""
    desired, velocity = _ramp(ur5, 95)
    parts = list(simulation.stream("track", desired, velocity, PERIOD, 10, 3))
    assert [part.first_step for part in parts] == [0, 30, 60, 90]
    assert [len(part.positions) for part in parts] == [30, 30, 30, 5]
    assert simulation.progress == 95
    q, _ = simulation.call("joints")
    assert np.allclose(simulation.last_joints, q) and np.allclose(q, parts[-1].positions[-1])
    holding = list(simulation.stream("settle", desired[-1], 200, 0.0, PERIOD, 4))  # never settles
    assert holding == [(40, False)] * 5 and simulation.progress == 200


def test_a_slow_child_that_keeps_advancing_is_not_killed(ur5: Robot) -> None:
    """A part that takes longer than the deadline (three 0.15 s periods against 0.2 s) is
    no missed heartbeat while every period ends within it: the stream runs to its end."""
    process = SimulationProcess(
        ur5.model, ur5.world_T_base, time_step=1e-3, world_class=SteadyButSlowWorld
    )
    try:
        process.call("set_joints", ur5.home)
        desired, velocity = _ramp(ur5, 30)
        parts = list(process.stream("track", desired, velocity, PERIOD, 10, 3, deadline=0.2))
        assert len(parts) == 1 and len(parts[0].positions) == 30 and process.alive
    finally:
        process.close()


def test_a_child_that_stops_advancing_is_killed_at_the_deadline(ur5: Robot) -> None:
    """A step that never returns, in the fifth period of a ten-period part: the child is
    killed about one deadline after its last period, and the progress counter and the
    shared joints say where it stopped (40 steps, the joints then), which it never sent."""
    process = SimulationProcess(
        ur5.model, ur5.world_T_base, time_step=1e-3, world_class=HangingWorld
    )
    try:
        process.call("set_joints", ur5.home)
        desired, velocity = _ramp(ur5, 100)  # step 50 hangs
        began = time.monotonic()
        with pytest.raises(SimulationLost, match=r"did not answer track within its 0\.3 s"):
            list(process.stream("track", desired, velocity, PERIOD, 10, 10, deadline=0.3))
        assert time.monotonic() - began < 3.0 and not process.alive
        assert process.progress == 40
        assert np.abs(np.array(process.last_joints) - desired[39]).max() < 0.01
    finally:
        process.close()
