"""The pybullet executor: the robot in a physics simulation, replacing the thesis's Gazebo.

The executor interpolates the trajectory itself at the simulation's rate (pybullet's
position control ignores velocity limits), feeds target velocities, commands within the URDF
effort limits, compensates gravity as a robot controller does, and lets the robot settle at
the end. It reports joint and tool tracking errors.

The simulation runs in a supervised child process (simulation_process.py), one control period
of steps per request: every request has a deadline, and a simulation that misses it is killed
and the motion reported as an executor fault. Between periods the executor honours stop().
"""

from __future__ import annotations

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

    def _state(self) -> JointState:
        positions, velocities = self._call("joints", during="a state read")
        self._measured = positions
        return JointState(positions, velocities, self._time)

    def _call(self, method: str, *args: Any, during: str) -> Any:
        """A request to the simulation within the watchdog's deadline; a missed one is a
        fault that keeps the last joints measured."""
        if self.simulation is None:
            raise ExecutorError(f"the pybullet simulation of {self.model.name} is not running")
        try:
            return self.simulation.call(method, *args, deadline=self.period_deadline)
        except SimulationLost as exc:
            raise ExecutorFault(
                f"watchdog: during {during}, {exc}; motion stopped", self._measured
            ) from exc

    def _run(self, trajectory: JointTrajectory) -> ExecutionReport:
        dt, period = self.time_step, self.steps_per_period
        n_motion = int(np.ceil(trajectory.duration / dt)) if trajectory.duration > 0 else 0
        goal = trajectory.positions[-1]
        errors: list[float] = []
        tool_errors: list[float] = []
        self._call("begin_motion", during="the start of the motion")
        for first in range(0, n_motion, period):
            self._check_stop(first * dt, self._measured)
            # the period's steps end at times[1:]; times[0] is where it starts (for the velocity)
            times = np.arange(first, min(first + period, n_motion) + 1) * dt
            samples = trajectory.samples(times)
            desired, velocity = samples[1:], np.diff(samples, axis=0) / dt
            result: PeriodResult = self._call(
                "track",
                first,
                desired,
                velocity,
                self.tool_sample_every,
                self.contact_check_every,
                during=f"control period {first // period} (t = {times[0]:.3f} s)",
            )
            # the last joints known: a diverged simulation's NaN row ends the period (a
            # fault) and is no position to report the robot at
            finite = np.flatnonzero(np.isfinite(result.positions).all(axis=1))
            if len(finite):
                self._measured = result.positions[finite[-1]]
                self._traced((first + finite[-1] + 1) * dt, self._measured)
            if len(result.positions):
                deviation = np.abs(result.positions - desired[: len(result.positions)])
                errors.extend(np.max(deviation, axis=1).tolist())
            tool_errors.extend(result.tool_errors)
            if result.fault is not None:
                raise ExecutorFault(result.fault, self._measured)
        settle_steps, settled = 0, False
        while not settled and settle_steps < int(self.settle_time / dt):
            self._check_stop(n_motion * dt, self._measured)
            steps, settled = self._call(
                "settle",
                goal,
                min(period, int(self.settle_time / dt) - settle_steps),
                self.settle_tolerance,
                during="settling",
            )
            settle_steps += steps
        state = self._state()
        elapsed = (n_motion + settle_steps) * dt
        self._time += elapsed
        tool = self._call("tool_pose", during="the final tool reading")
        goal_tool = self.world_T_base * self.model.fk(goal)
        return ExecutionReport(
            final_positions=state.positions,
            duration=elapsed,
            max_tracking_error=max(errors, default=0.0),
            rms_tracking_error=float(np.sqrt(np.mean(np.square(errors)))) if errors else 0.0,
            max_tool_tracking_error=max(tool_errors, default=0.0),
            final_tool_error=float(np.linalg.norm(tool.translation - goal_tool.translation)),
        )
