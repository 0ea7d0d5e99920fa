"""The pybullet executor: the robot in a physics simulation, replacing the thesis's Gazebo.

The executor interpolates the trajectory itself at the simulation's rate (pybullet's
position control ignores velocity limits), feeds target velocities, commands within the URDF
effort limits, compensates gravity as a robot controller does, and lets the robot settle at
the end. It reports joint and tool tracking errors.
"""

from __future__ import annotations

import time
from typing import ClassVar

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p
from robobasis.core.execution.errors import ExecutorFault
from robobasis.core.execution.executor import ExecutionReport, Executor, JointState
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

RUNAWAY_SPEED = 2.0
"""A joint measured faster than this multiple of its velocity limit stops the motion (the
commands are within the limits; only a fault or a collision drives a joint that fast)."""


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
        step_deadline: float = 0.5,
        contact_check_every: int = 10,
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
        self.step_deadline = step_deadline
        """Watchdog: wall-clock seconds one simulation step may take before the motion stops."""
        self.world_T_base = pin.SE3.Identity() if world_T_base is None else world_T_base
        """Where the robot's base stands in the simulated world."""
        self.world: PybulletWorld | None = None

    def _connect(self, initial: FloatArray) -> None:
        self.world = PybulletWorld(self.model, self.world_T_base, time_step=self.time_step)
        rng = np.random.default_rng(0)
        checks = [initial, *(self.model.random_configuration(rng) for _ in range(3))]
        self.world.check_kinematics(checks)
        self.world.set_joints(initial)

    def _disconnect(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None

    def _stop(self) -> None:
        """Command the motors to hold the joints where they are now, at rest."""
        assert self.world is not None
        q, _ = self.world.joints()
        self.world.command(q, np.zeros(self.model.dof))

    def _state(self) -> JointState:
        assert self.world is not None
        positions, velocities = self.world.joints()
        return JointState(positions, velocities, self._time)

    def _run(self, trajectory: JointTrajectory) -> ExecutionReport:
        world = self.world
        assert world is not None
        dt = self.time_step
        n_motion = int(np.ceil(trajectory.duration / dt)) if trajectory.duration > 0 else 0
        goal = trajectory.positions[-1]
        goal_tool = self.world_T_base * self.model.fk(goal)
        errors: list[float] = []
        tool_errors: list[float] = []
        # what touches at the start (a first link turning on the table it stands on) is the
        # robot's resting contact; any other contact of a moving link stops the motion
        p.performCollisionDetection(physicsClientId=world.client)
        resting = set(world.unexpected_contacts())
        lim = self.model.limits
        for k in range(n_motion):
            t = (k + 1) * dt
            desired = trajectory.sample(t)
            velocity = (desired - trajectory.sample(t - dt)) / dt
            started = time.perf_counter()
            world.command(desired, velocity)
            world.compensate_gravity()
            world.step()
            q, v = world.joints()
            took = time.perf_counter() - started
            if took > self.step_deadline:
                raise ExecutorFault(
                    f"watchdog: segment {k} (t = {t:.3f} s) overran its deadline ({took:.3f} s > "
                    f"{self.step_deadline:.3f} s); motion stopped",
                    q,
                )
            if np.any(q < lim.lower - 1e-3) or np.any(q > lim.upper + 1e-3):
                raise ExecutorFault(
                    f"joints left their limits during the motion at t = {t:.3f} s: "
                    + "; ".join(self.model.limit_violations(q)),
                    q,
                )
            runaway = np.abs(v) > RUNAWAY_SPEED * lim.velocity
            if runaway.any():
                j = int(np.argmax(runaway))
                raise ExecutorFault(
                    f"{self.model.joint_names[j]} ran away at {abs(v[j]):.3f} rad/s (limit "
                    f"{lim.velocity[j]:.3f}) at t = {t:.3f} s; motion stopped",
                    q,
                )
            if k % self.contact_check_every == 0:
                touching = [c for c in world.unexpected_contacts() if c not in resting]
                if touching:
                    link, other = touching[0]
                    raise ExecutorFault(
                        f"unexpected contact: {link} / {other} at t = {t:.3f} s; motion stopped",
                        q,
                    )
            errors.append(float(np.max(np.abs(q - desired))))
            if k % self.tool_sample_every == 0:
                commanded = self.world_T_base * self.model.fk(desired)
                tool_errors.append(
                    float(np.linalg.norm(world.tool_pose().translation - commanded.translation))
                )
        zero = np.zeros(self.model.dof)
        settle_steps = 0
        for settle_steps in range(1, int(self.settle_time / dt) + 1):  # noqa: B007 - counted below
            world.command(goal, zero)
            world.compensate_gravity()
            world.step()
            q, v = world.joints()
            if (
                np.max(np.abs(q - goal)) < self.settle_tolerance
                and np.max(np.abs(v)) < self.settle_tolerance
            ):
                break
        q, _ = world.joints()
        elapsed = (n_motion + settle_steps) * dt
        self._time += elapsed
        final_tool = float(np.linalg.norm(world.tool_pose().translation - goal_tool.translation))
        return ExecutionReport(
            final_positions=q,
            duration=elapsed,
            max_tracking_error=max(errors, default=0.0),
            rms_tracking_error=float(np.sqrt(np.mean(np.square(errors)))) if errors else 0.0,
            max_tool_tracking_error=max(tool_errors, default=0.0),
            final_tool_error=final_tool,
        )
