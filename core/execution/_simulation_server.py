"""The simulation's side of the supervised child process (see simulation_process.py).

The child owns one PybulletWorld and answers one request at a time. The servo loop runs
here, next to the physics, with the controller's own checks after every step (joint limits,
runaway speed, unexpected contact): a fault ends the motion at the step that found it, as a
robot controller's servo loop would, instead of a period later.

A motion is one request whose reply streams: `track` and `settle` are generators, and the
child sends what its control periods measured a few periods at a time (a "part"), then the
end of the stream. The parent never waits on a round trip per period (a request cost ~0.3 ms
here, longer than the ten steps of a period), nor wakes for every period: on this 2-core
machine a message per period, when the scheduler put both processes on one core, cost a
context switch each way and made the motion up to ~1.3x slower. The heartbeat is a step
counter in shared memory that the child advances after every period: the parent's watchdog
wants it to move within its deadline, and names the period it stopped in. Between periods
the child reads the shared halt flag, which the parent raises to stop: the stream then ends
at that period's boundary, with the periods it had not sent yet.
"""

from __future__ import annotations

import inspect
import itertools
import math
import operator
import signal
import traceback
from collections.abc import Callable, Iterator
from multiprocessing.connection import Connection
from typing import Any, NamedTuple, Protocol

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p
from robobasis.core.execution.pybullet_world import JointStates, PybulletWorld, Servo
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

RUNAWAY_SPEED = 2.0
"""A joint measured faster than this multiple of its velocity limit stops the motion (the
commands are within the limits; only a fault or a collision drives a joint that fast)."""
LIMIT_SLACK = 1e-3
"""How far (rad or m) a measured joint may overshoot its limit before the motion stops."""
BRAKE_TIME = 0.25
"""Longest simulated time (s) a stop spends bringing the joints to rest."""


class SharedValue(Protocol):
    """A number in memory shared with the parent (multiprocessing's RawValue): the halt
    flag (nonzero asks the running stream to end at the next period's boundary), and the
    progress counter (steps the running stream has completed)."""

    value: int


class SharedJoints(Protocol):
    """The joints measured at the end of the last period, in memory shared with the parent
    (multiprocessing's RawArray of doubles): where the robot stopped, should the child be
    killed before it sends them."""

    def __setitem__(self, index: slice, values: list[float]) -> None: ...


class PeriodResult(NamedTuple):
    """What a part of a tracking stream (consecutive control periods) measured."""

    first_step: int
    """The motion's step number of the part's first step."""
    positions: FloatArray
    """Measured joints after each step that ran, shape (steps, dof)."""
    velocities: FloatArray
    """Measured joint velocities after each step, shape (steps, dof)."""
    fault: str | None
    """Why the controller stopped the motion in the part's last period (None: every step
    ran)."""


def joint_bounds(model: RobotModel) -> list[tuple[float, float, float]]:
    """(lowest position, highest position, fastest speed) of each joint, as floats: a
    measured joint outside them, or not a number, is a fault of the motion."""
    lim = model.limits
    return list(
        zip(
            (lim.lower - LIMIT_SLACK).tolist(),
            (lim.upper + LIMIT_SLACK).tolist(),
            (RUNAWAY_SPEED * lim.velocity).tolist(),
            strict=True,
        )
    )


class SimulationServer:
    """The requests the parent may make, as methods."""

    def __init__(
        self,
        model: RobotModel,
        world_T_base: pin.SE3,
        time_step: float,
        world_class: type[PybulletWorld],
        halt: SharedValue,
        progress: SharedValue,
        joints: SharedJoints,
    ) -> None:
        self.model = model
        self.world = world_class(model, world_T_base, time_step=time_step)
        self._halt = halt
        self._progress = progress
        self._joints = joints
        self.resting: set[tuple[int, int]] = set()
        self._bounds = joint_bounds(model)
        self._fastest = [fastest for _, _, fastest in self._bounds]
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

    def reading(self) -> tuple[FloatArray, FloatArray, pin.SE3]:
        """(positions, velocities, tool pose) in one request: what a motion's end reads."""
        q, v = self.world.joints()
        return q, v, self.world.tool_pose()

    def _note_resting_contacts(self) -> None:
        """Remember what touches now (a first link turning on the table it stands on): the
        robot's resting contact; any other contact of a moving link is unexpected."""
        p.performCollisionDetection(physicsClientId=self.world.client)
        self.resting = set(self.world.unexpected_contacts())

    def track(
        self,
        desired: FloatArray,
        velocity: FloatArray,
        period: int,
        contact_every: int,
        periods_per_part: int = 1,
    ) -> Iterator[PeriodResult]:
        """Servo along desired (steps, dof) with feed-forward velocity, one simulation step
        per row; a result per `periods_per_part` periods of `period` steps (the last part
        shorter); ends early at a fault (the last result says it) or when the halt flag is
        raised. The progress counter holds the steps completed, after every period. The
        contacts the robot starts in are its resting contacts."""
        self._progress.value = 0
        self._note_resting_contacts()
        commands, speeds = desired.tolist(), velocity.tolist()
        # the part being gathered: its first step, readings and periods
        first_of_part, readings, periods = 0, list[JointStates](), 0
        fault = None
        with self.world.fixed_scene() as servo:  # no request changes the scene in a stream
            for first in range(0, len(commands), period):
                if self._halt.value:
                    break
                done = len(readings)
                fault = self._period(
                    servo,
                    first,
                    (commands[first : first + period], speeds[first : first + period]),
                    readings,
                    contact_every,
                )
                self._heartbeat(first_of_part + len(readings), _last_finite(readings[done:]))
                periods += 1
                if fault is not None:
                    break
                if periods == periods_per_part:
                    yield self._part(first_of_part, readings, None)
                    first_of_part += len(readings)
                    readings, periods = [], 0
        if periods:
            yield self._part(first_of_part, readings, fault)

    def _part(
        self,
        first_step: int,
        readings: list[JointStates],
        fault: str | None,
    ) -> PeriodResult:
        """The result of a part of the stream: the periods of the readings from first_step."""
        positions, velocities = _columns(readings, self.model.dof)
        return PeriodResult(first_step, positions, velocities, fault)

    def _period(
        self,
        servo: Servo,
        first_step: int,
        commanded: tuple[list[list[float]], list[list[float]]],
        readings: list[JointStates],
        contact_every: int,
    ) -> str | None:
        """Steps first_step on along the commanded (positions, velocities), adding each
        step's joint reading to readings; returns the fault that ended the period early,
        or None."""
        world = self.world
        bounds = self._bounds
        # Python floats from command to check: numpy arrays of six numbers cost more to make
        # than the arithmetic on them (arrays are made once, for the part)
        for k, command, speed_command in zip(
            range(first_step, first_step + len(commanded[0])), *commanded, strict=True
        ):
            states = servo(command, speed_command)
            readings.append(states)
            # both checks in one pass, written so that a NaN, a diverged simulation, fails
            for (position, speed, _, _), (lowest, highest, fastest) in zip(
                states, bounds, strict=True
            ):
                if not (lowest <= position <= highest and abs(speed) <= fastest):
                    q, v = _columns([states])
                    return self._fault(q[0], v[0], (k + 1) * world.time_step)
            if k % contact_every == 0:
                fault = self._contact_fault((k + 1) * world.time_step)
                if fault is not None:
                    return fault
        return None

    def _fault(self, q: FloatArray, v: FloatArray, t: float) -> str:
        """What is wrong with the joints measured at t (one check failed)."""
        model = self.model
        if not model.within_limits(q, LIMIT_SLACK):
            return f"joints left their limits during the motion at t = {t:.3f} s: " + (
                "; ".join(model.limit_violations(q))
            )
        j = next(
            j
            for j, (speed, bound) in enumerate(zip(v.tolist(), self._fastest, strict=True))
            if not abs(speed) <= bound
        )
        return (
            f"{model.joint_names[j]} ran away at {abs(v[j]):.3f} rad/s (limit "
            f"{model.limits.velocity[j]:.3f}) at t = {t:.3f} s; motion stopped"
        )

    def _contact_fault(self, t: float) -> str | None:
        """The first unexpected contact at t, or None."""
        touching = [c for c in self.world.unexpected_contacts() if c not in self.resting]
        if not touching:
            return None
        link, other = self.world.contact_names(touching[0])
        return f"unexpected contact: {link} / {other} at t = {t:.3f} s; motion stopped"

    def settle(
        self,
        goal: FloatArray,
        max_steps: int,
        tolerance: float,
        period: int,
        periods_per_part: int = 1,
    ) -> Iterator[tuple[int, bool]]:
        """Hold goal for up to max_steps, until the joints are within tolerance of it and
        slower than tolerance; yields (steps taken, settled) per `periods_per_part` periods
        of steps, and ends when settled or when the halt flag is raised. The progress counter
        holds the steps taken, after every period."""
        self._progress.value = 0
        taken = sent = periods = 0
        settled = False
        with self.world.fixed_scene() as servo:
            while taken < max_steps and not settled and not self._halt.value:
                steps, settled, reached = self._hold(
                    servo, goal, min(period, max_steps - taken), tolerance
                )
                taken += steps
                self._heartbeat(taken, reached.tolist() if np.isfinite(reached).all() else None)
                periods += 1
                if periods == periods_per_part:
                    yield taken - sent, settled
                    sent, periods = taken, 0
        if taken > sent:
            yield taken - sent, settled

    def _heartbeat(self, steps: int, joints: list[float] | None) -> None:
        """Tell the parent, through shared memory, the steps done and the last joints known
        (None: none finite since the last beat): the watchdog's heartbeat, and where the
        robot is if it must be killed."""
        if joints is not None:
            self._joints[:] = joints
        self._progress.value = steps

    def _hold(
        self, servo: Servo, goal: FloatArray, max_steps: int, tolerance: float
    ) -> tuple[int, bool, FloatArray]:
        """Hold goal for max_steps (>= 1), or until settled; returns (steps taken, settled,
        the joints measured after the last step)."""
        target, zero = goal.tolist(), [0.0] * self.model.dof
        for steps in range(1, max_steps + 1):
            states = servo(target, zero)
            # a NaN fails the comparisons: a diverged simulation never settles
            if all(
                abs(position - aim) < tolerance and abs(speed) < tolerance
                for (position, speed, _, _), aim in zip(states, target, strict=True)
            ):
                return steps, True, _columns([states])[0][0]
        return max_steps, False, _columns([states])[0][0]

    def brake(self, tolerance: float) -> FloatArray:
        """Stop where the robot is: hold the joints measured now and let the motors bring
        the arm to rest (at most BRAKE_TIME of simulated time); returns the joints at rest,
        which stay commanded."""
        world = self.world
        here, _ = world.joints()
        with world.fixed_scene() as servo:
            brake_steps = max(1, int(BRAKE_TIME / world.time_step))
            _, _, rest = self._hold(servo, here, brake_steps, tolerance)
        world.command(rest, np.zeros(self.model.dof))
        return rest

    def close(self) -> None:
        self.world.close()


def serve(
    connection: Connection,
    model: RobotModel,
    world_T_base: pin.SE3,
    time_step: float,
    world_class: type[PybulletWorld],
    halt: SharedValue,
    progress: SharedValue,
    joints: SharedJoints,
) -> None:
    """The child's main loop: (sequence, method, args, kwargs) in; out (sequence, "ok",
    value) or (sequence, "error", exception), after any number of (sequence, "part", item)
    when the method is a generator (a stream)."""
    # Ctrl-C reaches the whole process group; the parent decides what it means
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        server = SimulationServer(
            model, world_T_base, time_step, world_class, halt, progress, joints
        )
    except BaseException as exc:
        connection.send((0, "error", _portable(exc)))
        return
    connection.send((0, "ok", None))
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
                value = getattr(server, method)(*args, **kwargs)
                if inspect.isgenerator(value):
                    for part in value:
                        connection.send((sequence, "part", part))
                    value = None
                reply = (sequence, "ok", value)
            except Exception as exc:
                reply = (sequence, "error", _portable(exc))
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


_POSITION, _SPEED = operator.itemgetter(0), operator.itemgetter(1)
"""A joint state's position and speed (pybullet's fields 0 and 1)."""


def _columns(readings: list[JointStates], dof: int = 0) -> tuple[FloatArray, FloatArray]:
    """(positions, velocities), each (len(readings), dof), of consecutive joint readings
    (dof: the width when there are none)."""
    if not readings:
        return np.zeros((0, dof)), np.zeros((0, dof))
    # the joints' states in one flat list, their fields picked by C-level iteration: less
    # than half the time of nested comprehensions (a part's 50 readings: 38 against 89 us)
    joints = list(itertools.chain.from_iterable(readings))
    count, shape = len(joints), (len(readings), -1)
    return (
        np.fromiter(map(_POSITION, joints), float, count).reshape(shape),
        np.fromiter(map(_SPEED, joints), float, count).reshape(shape),
    )


def _last_finite(readings: list[JointStates]) -> list[float] | None:
    """The positions of the last of the readings whose positions are all finite."""
    for states in reversed(readings):
        positions = [s[0] for s in states]
        if all(map(math.isfinite, positions)):
            return positions
    return None
