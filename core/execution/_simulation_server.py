"""The simulation's side of the supervised child process (see simulation_process.py).

The child owns one PybulletWorld and answers one request at a time. The servo loop of a
control period runs here, next to the physics, with the controller's own checks after every
step (joint limits, runaway speed, unexpected contact): a fault ends the period at the step
that found it, as a robot controller's servo loop would, instead of a period later.
"""

from __future__ import annotations

import signal
import traceback
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

RUNAWAY_SPEED = 2.0
"""A joint measured faster than this multiple of its velocity limit stops the motion (the
commands are within the limits; only a fault or a collision drives a joint that fast)."""
LIMIT_SLACK = 1e-3
"""How far (rad or m) a measured joint may overshoot its limit before the motion stops."""
BRAKE_TIME = 0.25
"""Longest simulated time (s) a stop spends bringing the joints to rest."""


class PeriodResult(NamedTuple):
    """What one control period of tracking measured."""

    positions: FloatArray
    """Measured joints after each step that ran, shape (steps, dof)."""
    velocities: FloatArray
    """Measured joint velocities after each step, shape (steps, dof)."""
    tool_errors: list[float]
    """Distance (m) of the tool from its commanded position, at the sampled steps."""
    fault: str | None
    """Why the controller stopped the period early (None: every step ran)."""


class SimulationServer:
    """The requests the parent may make, as methods."""

    def __init__(
        self,
        model: RobotModel,
        world_T_base: pin.SE3,
        time_step: float,
        world_class: type[PybulletWorld],
    ) -> None:
        self.model = model
        self.world = world_class(model, world_T_base, time_step=time_step)
        self.resting: set[tuple[str, str]] = set()
        self._fastest = (RUNAWAY_SPEED * model.limits.velocity).tolist()
        """Measured joint speeds above these are a fault (or not a number)."""

    def joints(self) -> tuple[FloatArray, FloatArray]:
        return self.world.joints()

    def tool_pose(self) -> pin.SE3:
        return self.world.tool_pose()

    def set_joints(self, q: FloatArray) -> None:
        self.world.set_joints(q)

    def check_kinematics(self, configurations: list[FloatArray]) -> float:
        return self.world.check_kinematics(configurations)

    def pybullet(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """Any pybullet function, on this world's client."""
        return getattr(p, name)(*args, physicsClientId=self.world.client, **kwargs)

    def run(self, function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """function(client, *args, **kwargs) here, next to the simulation (a render, a scene
        object): its inputs and result travel, not every pybullet call it makes."""
        return function(self.world.client, *args, **kwargs)

    def begin_motion(self) -> None:
        """Remember what touches now (a first link turning on the table it stands on): the
        robot's resting contact; any other contact of a moving link is unexpected."""
        p.performCollisionDetection(physicsClientId=self.world.client)
        self.resting = set(self.world.unexpected_contacts())

    def track(
        self,
        first_step: int,
        desired: FloatArray,
        velocity: FloatArray,
        tool_every: int,
        contact_every: int,
    ) -> PeriodResult:
        """Servo along desired (steps, dof) with feed-forward velocity, one simulation step
        per row, the first being step number first_step of the motion."""
        world, model, lim = self.world, self.model, self.model.limits
        dt = world.time_step
        qs, vs, tool_errors = [], [], []
        fault = None
        fastest = self._fastest
        for row in range(len(desired)):
            k = first_step + row
            t = (k + 1) * dt
            world.command(desired[row], velocity[row])
            world.step()
            q, v = world.joints()
            qs.append(q)
            vs.append(v)
            if k % tool_every == 0:
                commanded = (world.world_T_base * model.fk(desired[row])).translation
                actual = world.tool_pose().translation
                tool_errors.append(float(np.linalg.norm(actual - commanded)))
            # both checks compare Python floats (4 us a step less than numpy's reductions),
            # written so that a NaN, a diverged simulation, fails them
            if not model.within_limits(q, LIMIT_SLACK):
                fault = f"joints left their limits during the motion at t = {t:.3f} s: " + (
                    "; ".join(model.limit_violations(q))
                )
            elif (j := _first_above(v.tolist(), fastest)) is not None:
                fault = (
                    f"{model.joint_names[j]} ran away at {abs(v[j]):.3f} rad/s (limit "
                    f"{lim.velocity[j]:.3f}) at t = {t:.3f} s; motion stopped"
                )
            elif k % contact_every == 0:
                touching = [c for c in world.unexpected_contacts() if c not in self.resting]
                if touching:
                    link, other = touching[0]
                    fault = f"unexpected contact: {link} / {other} at t = {t:.3f} s; motion stopped"
            if fault is not None:
                break
        return PeriodResult(np.array(qs), np.array(vs), tool_errors, fault)

    def settle(self, goal: FloatArray, max_steps: int, tolerance: float) -> tuple[int, bool]:
        """Hold goal for up to max_steps, until the joints are within tolerance of it and
        slower than tolerance; returns (steps taken, settled)."""
        world = self.world
        zero = np.zeros(self.model.dof)
        for steps in range(1, max_steps + 1):
            world.command(goal, zero)
            world.step()
            q, v = world.joints()
            if np.max(np.abs(q - goal)) < tolerance and np.max(np.abs(v)) < tolerance:
                return steps, True
        return max_steps, False

    def brake(self, tolerance: float) -> FloatArray:
        """Stop where the robot is: hold the joints measured now and let the motors bring
        the arm to rest (at most BRAKE_TIME of simulated time); returns the joints at rest,
        which stay commanded."""
        world = self.world
        here, _ = world.joints()
        self.settle(here, max(1, int(BRAKE_TIME / world.time_step)), tolerance)
        rest, _ = world.joints()
        world.command(rest, np.zeros(self.model.dof))
        return rest

    def close(self) -> None:
        self.world.close()


def _first_above(speeds: list[float], fastest: list[float]) -> int | None:
    """The first joint faster than its bound (or not a number), else None."""
    for j, (speed, bound) in enumerate(zip(speeds, fastest, strict=True)):
        if not abs(speed) <= bound:
            return j
    return None


def serve(
    connection: Connection,
    model: RobotModel,
    world_T_base: pin.SE3,
    time_step: float,
    world_class: type[PybulletWorld],
) -> None:
    """The child's main loop: (sequence, method, args, kwargs) in, (sequence, ok, value) out."""
    # Ctrl-C reaches the whole process group; the parent decides what it means
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        server = SimulationServer(model, world_T_base, time_step, world_class)
    except BaseException as exc:
        connection.send((0, False, _portable(exc)))
        return
    connection.send((0, True, None))
    try:
        while True:
            try:
                request = connection.recv()
            except EOFError:  # the parent is gone
                return
            if request is None:
                return
            sequence, method, args, kwargs = request
            try:
                reply = (sequence, True, getattr(server, method)(*args, **kwargs))
            except Exception as exc:
                reply = (sequence, False, _portable(exc))
            connection.send(reply)
    finally:
        server.close()


def _portable(exc: BaseException) -> BaseException:
    """The exception itself if it can travel to the parent, else a RuntimeError saying it."""
    import pickle

    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:
        described = "".join(traceback.format_exception_only(type(exc), exc)).strip()
        return RuntimeError(described)
