"""`robobasis bench executor`: the pybullet executor beside a plain pybullet stepping loop.

Protocol: the UR5 moves from home by (0.6, -0.3, 0.4, 0.3, 0.5, 0.6) rad at half its speed
limits (one time-parameterized trajectory); Baxter's arm, seven joints, by the same and
0.4 rad (its goal held inside the limits), for its figures beside the UR5's. The executor
runs it as every behavior does: its simulation in a supervised child process that streams
the 10 ms control periods' results five at a time (the watchdog's heartbeat, a step
counter in shared memory, every period), gravity compensation and the controller's checks
(limits, runaway, contacts) at every step, then settling. The plain loop is the same
PybulletWorld's robot in this process, stepped by bare pybullet calls along the same
trajectory (position control, stepSimulation, nothing else); "with readings" adds the
joint reading of every step that any controller needs: pybullet's getJointStates, its
tuples as the executor reads them (no arrays made of them); "with checks" holds each
reading against the joints' position and speed bounds too, as the executor's check does
every step. Times are per simulated step (the executor's include its settling steps), best
of `rounds`, the four taking turns round by round; the UR5's ratio is the target's (<= 1.3).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from robobasis.core.execution._simulation_server import joint_bounds
from robobasis.core.execution.pybullet_executor import PybulletExecutor
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.execution.trajectory import time_parameterize
from robobasis.core.framework.registry import RobotRegistry

from .ik import machine

MOVE = np.array([0.6, -0.3, 0.4, 0.3, 0.5, 0.6, 0.4])
"""The motion from home, joint by joint (rad): a robot with n joints moves the first n."""
ROBOTS = ("ur5", "baxter")
TARGET_ROBOT = "ur5"
"""The robot the target's ratio is measured on."""


def run(registry: RobotRegistry, rounds: int = 5, robots: Sequence[str] = ROBOTS) -> dict[str, Any]:
    """The report: microseconds per simulated step of the executor and the plain loops, a
    row per robot."""
    return {
        "benchmark": "executor",
        "machine": machine(),
        "results": [_robot(registry, name, rounds) for name in robots],
    }


def _robot(registry: RobotRegistry, name: str, rounds: int) -> dict[str, Any]:
    robot = registry.robot(name).reconfigured(executor="pybullet")
    model = robot.model
    home = robot.adapter.home_configuration(model)
    goal = np.clip(home + MOVE[: model.dof], model.limits.lower, model.limits.upper)
    trajectory = time_parameterize(np.array([home, goal]), model.limits, speed_scale=0.5)
    executor = robot.executor
    if not isinstance(executor, PybulletExecutor):
        raise TypeError(f"the {name}'s pybullet executor is a {type(executor).__name__}")
    dt = executor.time_step
    steps = int(np.ceil(trajectory.duration / dt))
    desired = np.array([trajectory.sample((k + 1) * dt) for k in range(steps)])
    velocity = np.diff(np.vstack([home, desired]), axis=0) / dt
    world = PybulletWorld(model, robot.world_T_base, time_step=dt)
    # the four take turns round by round: this VM's speed drifts by up to 1.6x within a
    # minute, and measured one after the other the ratio moved with it
    bounds = joint_bounds(model)
    executor_us, plain_us, readings_us, checks_us = [], [], [], []
    try:
        for _ in range(rounds):
            executor.disconnect()
            robot.connect(home)
            t0 = time.perf_counter()
            report = executor.execute(trajectory)
            wall = time.perf_counter() - t0
            executor_us.append(wall / (report.duration / dt) * 1e6)
            plain_us.append(_loop(world, home, desired, velocity, readings=False))
            readings_us.append(_loop(world, home, desired, velocity, readings=True))
            checks_us.append(_loop(world, home, desired, velocity, readings=True, checks=bounds))
    finally:
        executor.disconnect()
        world.close()
    plain, with_readings, with_checks = min(plain_us), min(readings_us), min(checks_us)
    best = min(executor_us)
    return {
        "robot": name,
        "time_step_s": dt,
        "motion_steps": steps,
        "executor_us_per_step": best,
        "plain_loop_us_per_step": plain,
        "plain_loop_with_readings_us_per_step": with_readings,
        "plain_loop_with_checks_us_per_step": with_checks,
        "ratio_to_plain_loop": best / plain,
        "ratio_to_loop_with_readings": best / with_readings,
        "ratio_to_loop_with_checks": best / with_checks,
        **({"target_ratio": 1.3} if name == TARGET_ROBOT else {}),
    }


def _loop(
    world: PybulletWorld,
    home: np.ndarray,
    desired: np.ndarray,
    velocity: np.ndarray,
    *,
    readings: bool,
    checks: list[tuple[float, float, float]] | None = None,
) -> float:
    """Microseconds per step of a plain stepping loop along desired, from home; checks
    (readings implied): each reading is held against these bounds (`joint_bounds`), as the
    executor's limit and runaway check holds it, every step."""
    from robobasis.core._pybullet import p

    body, joints, client = world.body, world.joint_indices, world.client
    efforts = world.model.limits.effort.tolist()
    world.set_joints(home)
    t0 = time.perf_counter()
    for q, v in zip(desired, velocity, strict=True):
        p.setJointMotorControlArray(
            body,
            joints,
            p.POSITION_CONTROL,
            targetPositions=q.tolist(),
            targetVelocities=v.tolist(),
            forces=efforts,
            physicsClientId=client,
        )
        p.stepSimulation(physicsClientId=client)
        # pybullet's tuples by the bare call, as the executor's servo reads them (no
        # arrays made per step)
        if checks is not None:
            for (position, speed, _, _), (lowest, highest, fastest) in zip(
                p.getJointStates(body, joints, physicsClientId=client), checks, strict=True
            ):
                if not (lowest <= position <= highest and abs(speed) <= fastest):
                    raise RuntimeError(f"the plain loop left the joint bounds at {position}")
        elif readings:
            p.getJointStates(body, joints, physicsClientId=client)
    return (time.perf_counter() - t0) / len(desired) * 1e6
