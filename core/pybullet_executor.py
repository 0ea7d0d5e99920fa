"""The pybullet executor: the robot in a physics simulation, replacing the thesis's Gazebo.

The executor interpolates the trajectory itself at the simulation's rate (pybullet's
position control ignores velocity limits), feeds target velocities, commands within the URDF
effort limits, compensates gravity as a robot controller does, and lets the robot settle at
the end. It reports joint and tool tracking errors.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pinocchio as pin

from .executor import ExecutionReport, Executor, JointState
from .frames import FloatArray
from .model import RobotModel
from .pybullet_world import PybulletWorld
from .trajectory import JointTrajectory


class PybulletExecutor(Executor):
    """Runs trajectories on the robot simulated in pybullet (DIRECT, headless)."""

    name: ClassVar[str] = "pybullet"

    def __init__(
        self,
        model: RobotModel,
        *,
        time_step: float = 1e-3,
        settle_time: float = 1.0,
        settle_tolerance: float = 1e-5,
        tool_sample_every: int = 10,
    ) -> None:
        super().__init__(model)
        self.time_step = time_step
        self.settle_time = settle_time
        """Longest time (s) to wait at the end for the joints to settle."""
        self.settle_tolerance = settle_tolerance
        """Joint error (rad) and speed (rad/s) below which the robot has settled."""
        self.tool_sample_every = tool_sample_every
        self.world_T_base = pin.SE3.Identity()
        """Where the robot stands; the Robot that owns the executor sets it."""
        self.world: PybulletWorld | None = None

    def _connect(self, initial: FloatArray) -> None:
        self.world = PybulletWorld(self.model, self.world_T_base, time_step=self.time_step)
        rng = np.random.default_rng(0)
        checks = [initial, *(self.model.random_configuration(rng) for _ in range(3))]
        self.world.check_kinematics(checks)
        self.world.set_joints(initial)
        self._hold = np.array(initial)

    def _disconnect(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None

    def _stop(self) -> None:
        # hold where the robot is now
        assert self.world is not None
        self._hold, _ = self.world.joints()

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
        for k in range(n_motion):
            t = (k + 1) * dt
            desired = trajectory.sample(t)
            velocity = (desired - trajectory.sample(t - dt)) / dt
            world.command(desired, velocity)
            world.compensate_gravity()
            world.step()
            q, _ = world.joints()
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
        self._hold = goal.copy()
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
