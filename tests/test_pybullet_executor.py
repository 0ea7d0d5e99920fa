"""The pybullet executor: same model as Pinocchio, tracking within the limits, settling."""

from __future__ import annotations

import contextlib
import threading
import time
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from robobasis.behaviors.reach import Reach
from robobasis.core.execution.errors import ExecutorError, MotionStopped, TrajectoryRefused
from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.execution.trajectory import time_parameterize
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.framework.robot import Robot


@pytest.fixture(scope="module")
def simulated(registry: RobotRegistry) -> Any:
    """Factory: the named robot with the pybullet executor, connected at home."""
    made: list[Robot] = []

    def make(name: str) -> Robot:
        robot = registry.robot(name).reconfigured(executor="pybullet")
        robot.connect()
        made.append(robot)
        return robot

    yield make
    for robot in made:
        robot.executor.disconnect()


@pytest.mark.parametrize("name", ["hp3jc", "ur5", "baxter"])
def test_simulator_link_frames_match_pinocchio(simulated: Any, name: str) -> None:
    """The simulated tool frame (link frame, world pose) equals Pinocchio's FK (1e-6 m)."""
    robot = simulated(name)
    simulation = robot.executor.simulation
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = robot.model.random_configuration(rng)
        simulation.call("set_joints", q)
        expected = robot.fk_world(q)
        pose = simulation.call("tool_pose")
        assert np.linalg.norm(pose.translation - expected.translation) < 1e-6
        assert np.linalg.norm(pin.log3(pose.rotation.T @ expected.rotation)) < 1e-6
    simulation.call("set_joints", robot.home)


@pytest.mark.parametrize("name", ["hp3jc", "ur5", "baxter"])
def test_reach_ends_within_half_a_millimetre_after_settling(simulated: Any, name: str) -> None:
    """A reach in physics ends within 0.5 mm of the target; tracking errors are reported."""
    robot = simulated(name)
    out = Reach().run(
        robot, None, {"target_position": [0.35, 0.05, 0.15], "orientation": [1, 0, 0, 0]}
    )
    assert out.status == "succeeded", out.message
    assert out.position_error is not None
    assert out.position_error < 5e-4
    assert out.max_tracking_error is not None and out.max_tracking_error < 0.05
    assert out.max_tool_tracking_error is not None


def test_tool_tracking_error_matches_pybullets_own_tool_link(simulated: Any) -> None:
    """The tool tracking error, taken from the measured joints through Pinocchio, is what
    pybullet's own tool link says at the sampled steps, replayed in a second world."""
    robot = simulated("ur5")
    executor = robot.executor
    start = robot.state().joints
    goal = start + np.array([0.6, -0.3, 0.4, 0.3, 0.5, 0.6])
    trajectory = time_parameterize(np.array([start, goal]), robot.model.limits)
    report = executor.execute(trajectory)
    dt, every = executor.time_step, executor.tool_sample_every
    samples = trajectory.samples(np.arange(int(np.ceil(trajectory.duration / dt)) + 1) * dt)
    world = PybulletWorld(robot.model, robot.world_T_base, time_step=dt)
    gaps = []
    try:
        world.set_joints(start)
        for k, (q, v) in enumerate(zip(samples[1:], np.diff(samples, axis=0) / dt, strict=True)):
            world.command(q, v)
            world.step()
            if k % every == 0:
                commanded = robot.fk_world(q).translation
                gaps.append(float(np.linalg.norm(world.tool_pose().translation - commanded)))
        robot.executor.execute(time_parameterize(np.array([goal, start]), robot.model.limits))
    finally:
        world.close()
    assert max(gaps) > 1e-4  # the tool lags: a figure worth comparing
    assert report.max_tool_tracking_error == pytest.approx(max(gaps), abs=1e-6)


def test_efforts_are_the_urdf_limits(simulated: Any) -> None:
    """Commands use the URDF effort limits, not pybullet's 1e5 N m default: a motion far too
    fast for them lags, and the report shows it."""
    robot = simulated("ur5")
    executor = robot.executor
    start = robot.state().joints
    goal = start + np.array([0.5, 0, 0, 0, 0, 0])
    trajectory = time_parameterize(np.linspace(start, goal, 50), robot.model.limits)
    report = executor.execute(trajectory)
    assert report.final_tool_error < 5e-4 and report.max_tracking_error < 0.05
    assert report.duration >= trajectory.duration


def test_refusal_moves_nothing_in_the_simulator(simulated: Any) -> None:
    """A trajectory beyond the limits is refused and the simulated joints stay put."""
    robot = simulated("hp3jc")
    before = robot.state().joints.copy()
    positions = np.linspace(before, before + np.array([0, 3.0, 0, 0, 0, 0]), 10)
    from robobasis.core.execution.trajectory import JointTrajectory

    with pytest.raises(TrajectoryRefused):
        robot.executor.execute(
            JointTrajectory(np.linspace(0, 20, 10), positions, np.zeros_like(positions))
        )
    assert np.allclose(robot.state().joints, before, atol=1e-9)


def test_wrong_model_is_caught_at_connect(registry: RobotRegistry) -> None:
    """If pybullet ran another model than Pinocchio, connect says so (here: a moved base)."""
    model = registry.robot("ur5").model
    world = PybulletWorld(model, pin.SE3.Identity())
    try:
        world.world_T_base = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.01]))  # Pinocchio's view
        with pytest.raises(ExecutorError, match=r"disagree on ur5.s tool position by 10\.000 mm"):
            world.check_kinematics([np.zeros(6)])
    finally:
        world.close()


def test_executor_is_selectable_by_name(registry: RobotRegistry) -> None:
    """'pybullet' is a registered executor name; unconnected it refuses to run."""
    assert "pybullet" in registry.plugins.executors
    executor = PybulletExecutor(registry.robot("ur5").model)
    with pytest.raises(ExecutorError, match="not connected"):
        executor.state()


def test_an_unexpected_contact_stops_the_motion_and_names_the_pair(
    registry: RobotRegistry,
) -> None:
    """A box in the simulation that the behavior's world does not know (so the collision
    check before motion cannot see it) stops the motion at the first contact with an
    ExecutorFault naming the link; the robot stays short of the target."""
    from robobasis.core.perception.scene import add_object
    from robobasis.schemas.pose import Pose
    from robobasis.schemas.world import WorldObject

    robot = registry.robot("ur5").reconfigured(executor="pybullet")
    robot.connect()
    try:
        down = [1.0, 0.0, 0.0, 0.0]
        start = {"target_position": [0.36, -0.10, 0.15], "orientation": down, "path": "joint"}
        assert Reach().run(robot, None, start).status == "succeeded"
        executor = robot.executor
        assert isinstance(executor, PybulletExecutor) and executor.simulation is not None
        box = WorldObject(pose=Pose(position=(0.36, 0.0, 0.13)), size=(0.04, 0.04, 0.04))
        executor.simulation.run(add_object, box)
        out = Reach().run(robot, None, {"target_position": [0.36, 0.10, 0.15], "orientation": down})
        assert (out.status, out.reason) == ("failed", "executor_fault"), out.message
        assert "unexpected contact:" in out.message and "motion stopped" in out.message
        assert out.final_joints is not None
        y = robot.fk_world(out.final_joints).translation[1]
        assert y < 0.0  # stopped at the box, short of its far side
    finally:
        robot.executor.disconnect()


def test_listeners_hear_the_joints_the_simulation_measured(simulated: Any) -> None:
    """In physics the told motion is the measured joints, one sample per control period,
    within the tracking error of the command and ending at the reported final joints."""
    robot = simulated("ur5")
    heard: list[Any] = []
    robot.executor.motion_listeners.append(heard.append)
    try:
        start = robot.executor.state().positions
        trajectory = time_parameterize(np.linspace(start, start + 0.3, 20), robot.model.limits)
        report = robot.executor.execute(trajectory)
    finally:
        robot.executor.motion_listeners.remove(heard.append)
    (motion,) = heard
    assert motion.ended == "completed"
    assert np.all(np.diff(motion.times) > 0)
    periods = np.diff(motion.times[:-1])
    assert np.allclose(periods[1:-1], 0.01, atol=1e-9)  # each control period
    assert motion.times[-1] == pytest.approx(report.duration)
    assert np.allclose(motion.positions[-1], report.final_positions)
    inside = motion.times <= trajectory.duration
    commanded = np.array([trajectory.sample(t) for t in motion.times[inside]])
    deviation = np.max(np.abs(motion.positions[inside] - commanded))
    assert 0 < deviation <= report.max_tracking_error + 1e-12


def test_a_state_read_that_began_as_a_motion_started_does_not_wait_for_its_end(
    simulated: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A read from another thread that found the executor idle, just before a motion took the
    simulation's turn, answers within milliseconds with the streamed joints (it waited for
    the whole motion before: the contract's stop test then stopped a finished motion)."""
    robot = simulated("ur5")
    lim = robot.model.limits
    goal = robot.home + 0.3 * (np.clip(robot.home + 1.0, lim.lower, lim.upper) - robot.home)
    # ~50 s simulated: seconds of wall time, which a read waiting for its end would show
    slow = time_parameterize(np.linspace(robot.home, goal, 20), lim, speed_scale=0.002)
    worker = threading.Thread(target=lambda: _stopped_or_done(robot, slow), daemon=True)
    worker.start()
    while np.array_equal(robot.executor.state().positions, robot.home):
        time.sleep(0.001)  # until the motion's stream (holding the turn) has sent joints
    real = type(robot.executor).moving
    reader, told = threading.get_ident(), list[bool]()

    def idle_at_first_look(executor: PybulletExecutor) -> bool:
        if threading.get_ident() == reader and not told:  # the look before the motion began
            told.append(True)
            return False
        return bool(real.fget(executor))

    monkeypatch.setattr(type(robot.executor), "moving", property(idle_at_first_look))
    t0 = time.perf_counter()
    state = robot.executor.state()
    waited = time.perf_counter() - t0
    monkeypatch.undo()
    robot.executor.stop()
    worker.join(30.0)
    assert told and waited < 0.1, f"the read waited {waited:.3f} s"
    assert np.abs(state.positions - robot.home).max() > 0  # the motion's streamed joints


def _stopped_or_done(robot: Robot, trajectory: Any) -> None:
    with contextlib.suppress(MotionStopped):
        robot.executor.execute(trajectory)
