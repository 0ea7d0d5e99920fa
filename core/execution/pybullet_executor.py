"""The pybullet executor: the robot in a physics simulation, replacing the thesis's Gazebo.

The executor interpolates the trajectory itself at the simulation's rate (pybullet's
position control ignores velocity limits), feeds target velocities, commands within the URDF
effort limits, compensates gravity as a robot controller does, and lets the robot settle at
the end. It reports joint and tool tracking errors.

The simulation runs in a supervised child process (simulation_process.py). A motion is one
request whose reply streams the control periods' results, PERIODS_PER_PART at a time. Every
period must end within the watchdog's deadline (the child counts them in shared memory), and
a simulation that misses it is killed and the motion reported as an executor fault naming
the period. A stop raises the simulation's halt flag, which ends the motion at the child's
next period boundary, however far ahead of the parent the child runs.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Generator, Iterator
from typing import Any, ClassVar

import numpy as np
import pinocchio as pin
from robobasis.core.execution._simulation_server import PeriodResult
from robobasis.core.execution.errors import ExecutorError, ExecutorFault
from robobasis.core.execution.executor import (
    CONTROL_PERIOD,
    ExecutionReport,
    Executor,
    JointState,
)
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.execution.simulation_process import SimulationLost, SimulationProcess
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

PERIODS_PER_PART = 5
"""Control periods the child reports in one message (50 ms of motion at 1 kHz, about 1.5 ms
of wall time here). A message per period woke each process every period: with both on one
core (as under a two-worker sweep) the UR5's benchmark motion tracked in 50-77 ms against
36-59 in parts of five, on separate cores in 41-57 against 32-51; the benchmark's best of
five rounds, where the two rarely meet, did not change (38-47 against 40-43 us a step)."""

STATE_WAIT = 0.005
"""Seconds a state read from another thread waits for the simulation's turn before it looks
again whether a motion has taken it."""


class PybulletExecutor(Executor):
    """Runs trajectories on the robot simulated in pybullet (DIRECT, headless)."""

    name: ClassVar[str] = "pybullet"

    def __init__(
        self,
        model: RobotModel,
        *,
        world_T_base: pin.SE3 | None = None,
        time_step: float = 1e-3,
        settle_time: float = 1.0,
        settle_tolerance: float = 1e-5,
        tool_sample_every: int = 10,
        period_deadline: float = 0.5,
        contact_check_every: int = 10,
        world_class: type[PybulletWorld] = PybulletWorld,
    ) -> None:
        super().__init__(model)
        self.time_step = time_step
        self.settle_time = settle_time
        """Longest time (s) to wait at the end for the joints to settle."""
        self.settle_tolerance = settle_tolerance
        """Joint error (rad) and speed (rad/s) below which the robot has settled."""
        self.tool_sample_every = tool_sample_every
        """Steps between the tool positions the tool tracking error is taken at: computed,
        as a robot controller does, from the joints measured there."""
        self.contact_check_every = contact_check_every
        """Steps between checks for an unexpected contact (10: every 10 ms at 1 kHz)."""
        self.period_deadline = period_deadline
        """Watchdog: wall-clock seconds the simulation may take to answer a request during a
        motion (one control period of steps); a simulation that misses it is killed."""
        self.world_T_base = pin.SE3.Identity() if world_T_base is None else world_T_base
        """Where the robot's base stands in the simulated world."""
        self.world_class = world_class
        """The world the child process builds (a subclass injects faults in tests)."""
        self.simulation: SimulationProcess | None = None
        """The supervised simulation while connected: scene objects and renders go through
        its `run` and `pybullet` requests."""
        self._measured = np.zeros(model.dof)
        self._latest: JointState | None = None
        """During a motion, the joints measured at the end of the last period received: what
        a state read from another thread answers."""

    @property
    def steps_per_period(self) -> int:
        """Simulation steps between stop checks (one control period)."""
        return max(1, round(CONTROL_PERIOD / self.time_step))

    def _connect(self, initial: FloatArray) -> None:
        self.simulation = SimulationProcess(
            self.model, self.world_T_base, time_step=self.time_step, world_class=self.world_class
        )
        try:
            rng = np.random.default_rng(0)
            checks = [initial, *(self.model.random_configuration(rng) for _ in range(3))]
            self.simulation.call("check_kinematics", checks)
            self.simulation.call("set_joints", initial)
        except BaseException:
            self._disconnect()
            raise
        self._measured = np.array(initial, dtype=float)

    def _disconnect(self) -> None:
        if self.simulation is not None:
            self.simulation.close()
            self.simulation = None

    def _stop(self) -> None:
        """Hold the joints measured now and let the motors bring the arm to rest there."""
        self._measured = self._call("brake", self.settle_tolerance, during="the stop")

    def _request_stop(self, cause: str) -> None:
        super()._request_stop(cause)
        if self.simulation is not None:  # the child reads it between periods
            self.simulation.halt()

    def _state(self) -> JointState:
        if threading.get_ident() == self._mover:
            reading = self._call("joints", during="a state read")
        else:
            # Another thread never waits behind a motion's stream, which holds the
            # simulation's turn to the motion's end: a read that found the executor idle
            # and then the turn taken (the motion began in between) looks again instead.
            while True:
                if self.moving:  # what the motion streamed last, or where it starts from
                    latest = self._latest
                    return latest or JointState(
                        self._measured, np.zeros(self.model.dof), self._time
                    )
                done, reading = self._try_call("joints", during="a state read")
                if done:
                    break
        positions, velocities = reading
        self._measured = positions
        return JointState(positions, velocities, self._time)

    def _call(self, method: str, *args: Any, during: str) -> Any:
        """A request to the simulation within the watchdog's deadline; a missed one is a
        fault that keeps the last joints measured."""
        with self._watched(during):
            return self._running().call(method, *args, deadline=self.period_deadline)

    def _try_call(self, method: str, *args: Any, during: str) -> tuple[bool, Any]:
        """_call, unless the simulation's turn stays taken for STATE_WAIT seconds: then
        (False, None)."""
        with self._watched(during):
            return self._running().try_call(
                method, *args, wait=STATE_WAIT, deadline=self.period_deadline
            )

    def _running(self) -> SimulationProcess:
        if self.simulation is None:
            raise ExecutorError(f"the pybullet simulation of {self.model.name} is not running")
        return self.simulation

    @contextlib.contextmanager
    def _watched(self, during: str) -> Iterator[None]:
        """A request's missed deadline as the executor's fault, the last joints measured kept."""
        try:
            yield
        except SimulationLost as exc:
            raise ExecutorFault(
                f"watchdog: during {during}, {exc}; motion stopped", self._measured
            ) from exc

    def _stream(
        self, method: str, *args: Any, during: Callable[[int], str]
    ) -> Generator[Any, None, None]:
        """The parts of a streaming request, its periods each within the watchdog's deadline;
        a missed one is a fault that keeps the last joints measured and says during(steps
        the child completed)."""
        simulation = self.simulation
        if simulation is None:
            raise ExecutorError(f"the pybullet simulation of {self.model.name} is not running")
        stream = simulation.stream(method, *args, deadline=self.period_deadline)
        try:
            with contextlib.closing(stream):  # it holds the simulation's turn until closed
                yield from stream
        except SimulationLost as exc:
            steps = simulation.progress
            if steps > 0:  # periods done that the child had not sent yet
                self._measured = np.array(simulation.last_joints)
            raise ExecutorFault(
                f"watchdog: during {during(steps)}, {exc}; motion stopped", self._measured
            ) from exc

    def _run(self, trajectory: JointTrajectory) -> ExecutionReport:
        dt = self.time_step
        n_motion = int(np.ceil(trajectory.duration / dt)) if trajectory.duration > 0 else 0
        goal = trajectory.positions[-1]
        errors: list[float] = []
        tool_errors: list[float] = []
        self._resume()
        # every step's command at once: the child runs ahead while this process reads
        samples = trajectory.samples(np.arange(n_motion + 1) * dt)
        desired, velocity = samples[1:], np.diff(samples, axis=0) / dt
        try:
            end = self._track(desired, velocity, errors, tool_errors)
            if end < n_motion:
                self._halted()
            self._check_stop(end * dt, self._measured)
            settle_steps = self._settle(goal, n_motion * dt)
        finally:
            self._latest = None
        self._measured, _, tool = self._call("reading", during="the final reading")
        elapsed = (n_motion + settle_steps) * dt
        self._time += elapsed
        goal_tool = self.world_T_base * self.model.fk(goal)
        return ExecutionReport(
            final_positions=self._measured,
            duration=elapsed,
            max_tracking_error=max(errors, default=0.0),
            rms_tracking_error=float(np.sqrt(np.mean(np.square(errors)))) if errors else 0.0,
            max_tool_tracking_error=max(tool_errors, default=0.0),
            final_tool_error=float(np.linalg.norm(tool.translation - goal_tool.translation)),
        )

    def _track(
        self,
        desired: FloatArray,
        velocity: FloatArray,
        errors: list[float],
        tool_errors: list[float],
    ) -> int:
        """Servo along desired in the child, collecting the tracking errors; returns the
        number of steps that ran (fewer than desired after a stop); raises at a fault."""
        dt, period, every = self.time_step, self.steps_per_period, self.tool_sample_every
        end = 0
        commanded_tool: FloatArray | None = None  # made once the child has started
        stream = self._stream(
            "track",
            desired,
            velocity,
            period,
            self.contact_check_every,
            PERIODS_PER_PART,
            during=lambda steps: (
                f"control period {steps // period} (t = {steps // period * period * dt:.3f} s)"
            ),
        )
        result: PeriodResult
        # closed however the loop ends: a fault raised mid-stream must give the simulation's
        # turn back at once (not when the garbage collector gets to it), or the stop that
        # follows would wait for it forever
        with contextlib.closing(stream):
            for result in stream:
                first, positions = result.first_step, result.positions
                end = first + len(positions)
                # listeners hear one sample per period, the last joints known in it: a
                # diverged simulation's NaN row ends the motion (a fault) and is no position
                # to report the robot at
                finite = np.isfinite(positions).all(axis=1)
                row = None
                for start in range(0, len(positions), period):
                    known = np.flatnonzero(finite[start : start + period])
                    if known.size:
                        row = start + int(known[-1])
                        self._traced((first + row + 1) * dt, positions[row])
                if row is not None:
                    self._measured = positions[row]
                    self._latest = JointState(self._measured, result.velocities[row], self._time)
                if len(positions):
                    deviation = np.abs(positions - desired[first:end])
                    errors.extend(np.max(deviation, axis=1).tolist())
                # the sampled steps of the part (a multiple of every) whose joints are known
                sampled = np.arange(-(-first // every) * every, end, every)
                sampled = sampled[finite[sampled - first]]
                if sampled.size:
                    if commanded_tool is None:  # while the child steps on
                        commanded_tool = self._tool_positions(desired[::every])
                    actual = self._tool_positions(positions[sampled - first])
                    gaps = np.linalg.norm(actual - commanded_tool[sampled // every], axis=1)
                    tool_errors.extend(gaps.tolist())
                if result.fault is not None:
                    raise ExecutorFault(result.fault, self._measured)
        return end

    def _tool_positions(self, joints: FloatArray) -> FloatArray:
        """World positions (N x 3) of the tool at N configurations."""
        base = self.world_T_base
        positions: FloatArray = self.model.fk_many(joints)[:, :3, 3] @ base.rotation.T
        positions += base.translation
        return positions

    def _settle(self, goal: FloatArray, t: float) -> int:
        """Hold goal until the joints settle (at most settle_time); returns the steps taken."""
        most = int(self.settle_time / self.time_step)
        taken = 0
        stream = self._stream(
            "settle",
            goal,
            most,
            self.settle_tolerance,
            self.steps_per_period,
            PERIODS_PER_PART,
            during=lambda steps: "settling",
        )
        settled = False
        with contextlib.closing(stream):
            for steps, done in stream:
                taken, settled = taken + steps, done
        if not settled and taken < most:
            self._halted()
        self._check_stop(t + taken * self.time_step, self._measured)
        return taken

    def _resume(self) -> None:
        """Lower the simulation's halt flag for this motion, unless a stop already came
        (its halt may have landed before the lowering; a later one raises it again)."""
        if self.simulation is not None:
            self.simulation.resume()
            if self._stop_requested.is_set():
                self.simulation.halt()

    def _halted(self) -> None:
        """A stream that ended short was halted: by a stop, or by an interrupt signal whose
        handler did not ask for one; either way the motion is over (`_check_stop` says so)."""
        if not self._stop_requested.is_set():
            self._request_stop("an interrupt signal")
