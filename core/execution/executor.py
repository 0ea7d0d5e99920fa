"""Executors: what runs a joint trajectory on a robot (ideal, simulated, or real).

The lifecycle is enforced: nothing moves before `connect`, `stop` may be called any number of
times, and `execute` refuses, before any motion, a trajectory that leaves the joint position
or velocity limits or does not start where the robot is. Nothing is ever clipped into the
limits. Subclasses implement `_run`; the checks live in the template methods here.

`stop()` may come from any thread while `execute` runs (and Ctrl-C in the main thread means
the same): `_run` calls `_check_stop` once per control period, which ends the motion; the
executor then holds the robot at rest where it stopped and `execute` raises MotionStopped.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Mapping
from typing import Any, ClassVar, Literal, NamedTuple, NoReturn

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core.execution.errors import (
    ExecutorError,
    ExecutorFault,
    MotionStopped,
    TrajectoryRefused,
)
from robobasis.core.execution.trajectory import JointTrajectory
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.kinematics.model import RobotModel

_log = logging.getLogger("robobasis.executor")

VELOCITY_TOLERANCE = 1e-6
"""Relative slack on velocity limits for rounding in the timing (1 ppm)."""
ACCELERATION_TOLERANCE = 1e-3
"""Relative slack on acceleration limits (the finite-difference estimate is coarser)."""
START_TOLERANCE = 1e-6
"""A trajectory must start within this distance (rad or m) of the current joints."""
CONTROL_PERIOD = 0.01
"""Seconds between an executor's checks for a stop request: a stop ends a motion this soon."""
STOP_WAIT = 5.0
"""Seconds stop() waits for a motion running in another thread to come to rest."""
MAX_DURATION = 300.0
"""Longest trajectory (s) an executor accepts unless told otherwise (`max_duration`)."""


class ExecutorContext(NamedTuple):
    """What an executor factory receives besides the model, from the robot's configuration."""

    world_T_base: pin.SE3  # noqa: N815 (the frames' notation, as everywhere)
    """Where the robot's base stands in the world (a simulator places the robot there)."""
    options: Mapping[str, Any]
    """The robot's `executor_options` table in plugins.toml (a driver's address, rates, ...)."""


ExecutorFactory = Callable[[RobotModel, ExecutorContext], "Executor"]
"""Builds one robot's executor: factory(model, context)."""


class JointState(NamedTuple):
    """What the executor reports of the robot."""

    positions: FloatArray
    """Joint positions (rad or m)."""
    velocities: FloatArray
    """Joint velocities (rad/s or m/s)."""
    time: float
    """Executor clock (s) since connect."""


class ExecutionReport(NamedTuple):
    """What happened when a trajectory ran."""

    final_positions: FloatArray
    """Joints at the end (rad)."""
    duration: float
    """Seconds the motion took on the executor's clock (settling included)."""
    max_tracking_error: float
    """Largest joint deviation from the commanded trajectory (rad); 0 for an ideal executor."""
    rms_tracking_error: float = 0.0
    """RMS over time of the largest joint deviation (rad)."""
    max_tool_tracking_error: float = 0.0
    """Largest distance of the tool from its commanded position during the motion (m)."""
    final_tool_error: float = 0.0
    """Distance of the tool from the trajectory's last commanded position at the end (m)."""


class ExecutedMotion(NamedTuple):
    """One trajectory an executor ran, or began to run, as its listeners receive it."""

    commanded: JointTrajectory
    """What was asked for (checked before anything moved)."""
    times: FloatArray
    """Seconds from the motion's start at which the joints were measured (shape N)."""
    positions: FloatArray
    """The joints measured then (N x dof): for an ideal executor, the commanded waypoints."""
    ended: Literal["completed", "stopped", "fault"]
    """completed: ran to its end; stopped: stop() or Ctrl-C; fault: the executor failed."""


MotionListener = Callable[[ExecutedMotion], None]
"""Called after every motion an executor started (not for a refused trajectory)."""


class Executor(ABC):
    """Runs joint trajectories for one robot model."""

    name: ClassVar[str] = "executor"

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self._connected = False
        self._positions = np.zeros(model.dof)
        self._time = 0.0
        self._stop_requested = threading.Event()
        self._stop_cause = ""
        self._idle = threading.Event()
        self._idle.set()
        self._mover: int | None = None
        self.max_duration = MAX_DURATION
        """Longest trajectory (s) this executor accepts; the robot sets it from its config."""
        self.max_duration_setting = "the executor's max_duration"
        """Where a user changes max_duration, for the refusal's message."""
        self.motion_listeners: list[MotionListener] = []
        """Told of every motion this executor starts, once it has ended (replays, live
        views); a refused trajectory moves nothing and is not told."""
        self._trace: list[tuple[float, FloatArray]] = []

    @property
    def connected(self) -> bool:
        """True between connect and disconnect."""
        return self._connected

    def connect(self, initial: ArrayLike) -> None:
        """Start the executor with the robot at `initial` (inside the limits)."""
        if self._connected:
            raise ExecutorError(
                f"the {self.name} executor of {self.model.name} is already connected; "
                "disconnect it first"
            )
        q = self.model.joint_vector(initial)
        violations = self.model.limit_violations(q)
        if violations:
            raise ExecutorError(
                f"{self.name} executor of {self.model.name}: initial configuration outside the "
                f"limits: {'; '.join(violations)}"
            )
        self._connect(q)
        self._positions, self._time, self._connected = q.copy(), 0.0, True

    def disconnect(self) -> None:
        """Stop and release the executor; safe to call when not connected. A stop that
        fails (the connection lost) is raised once the executor is released: connect starts
        afresh either way."""
        if not self._connected:
            return
        try:
            self.stop()
        finally:
            try:
                self._disconnect()
            finally:
                self._connected = False

    def state(self) -> JointState:
        """Current joints; raises ExecutorError before connect."""
        self._require_connected("read the state")
        return self._state()

    @property
    def moving(self) -> bool:
        """True while `execute` runs (in any thread)."""
        return not self._idle.is_set()

    def stop(self) -> None:
        """Bring the robot to rest where it is, from any thread. Idempotent; a no-op when not
        connected. During a motion in another thread it ends that motion within one control
        period and returns once the robot is held (ExecutorError after STOP_WAIT seconds)."""
        if not self._connected:
            return
        if self.moving:
            self._request_stop("stop() was called")
            if threading.get_ident() == self._mover:
                return  # from the moving thread itself (a callback): the loop stops next period
            if not self._idle.wait(STOP_WAIT):
                raise ExecutorError(
                    f"the {self.name} executor of {self.model.name} did not stop within "
                    f"{STOP_WAIT:g} s of stop()"
                )
            return
        self._stop()

    def execute(self, trajectory: JointTrajectory) -> ExecutionReport:
        """Run a trajectory after checking it; TrajectoryRefused leaves the robot unmoved.

        stop() from another thread, or Ctrl-C, ends the motion within one control period:
        the robot is held at rest where it stopped, the executor stays connected, and
        MotionStopped carries the joints it rests at. A failure during the motion stops the
        robot and raises ExecutorFault with the last known joints; the executor is then
        disconnected, and a rerun starts from connect.
        """
        self._require_connected("execute a trajectory")
        self.check(trajectory)
        self._stop_requested.clear()
        self._mover = threading.get_ident()
        self._idle.clear()
        self._trace = [(0.0, np.array(trajectory.positions[0]))]
        ended, end, rest = "fault", 0.0, None
        try:
            try:
                with self._ctrl_c_stops():
                    report = self._run(trajectory)
                ended, end, rest = "completed", report.duration, report.final_positions
                return report
            except MotionStopped as stopped:
                ended = "stopped"
                self._held(stopped)
            except KeyboardInterrupt:  # a second Ctrl-C, or one outside the main thread's
                ended = "stopped"  # handler
                with contextlib.suppress(Exception):
                    self._stop()
                raise
            except ExecutorFault as fault:
                rest = fault.last_positions
                self._fault()
                raise
            except Exception as exc:  # a simulator disconnect, a driver error, a bug: say why
                rest = self._fault()
                raise ExecutorFault(
                    f"the {self.name} executor of {self.model.name} failed during the motion: "
                    f"{type(exc).__name__}: {exc}",
                    rest,
                ) from exc
        except MotionStopped as held:
            rest = held.last_positions
            raise
        finally:
            self._mover = None
            self._idle.set()
            self._tell_listeners(trajectory, ended, end, rest)

    def _traced(self, t: float, positions: ArrayLike) -> None:
        """For `_run`: the joints measured t seconds into the motion, what listeners see of
        it. An executor that traces nothing is taken to have followed the command exactly."""
        if self.motion_listeners and t > self._trace[-1][0]:  # nobody listening: no copies
            self._trace.append((float(t), np.array(positions, dtype=float)))

    def _tell_listeners(
        self, commanded: JointTrajectory, ended: str, end: float, rest: ArrayLike | None
    ) -> None:
        """Tell the listeners of a motion that ended `end` s in, at rest at `rest` (None:
        not known; the last joints traced)."""
        trace, self._trace = self._trace, []
        if not self.motion_listeners:
            return
        if ended == "completed" and len(trace) == 1:  # untraced: it followed the command
            trace = [*zip(commanded.times.tolist(), commanded.positions, strict=True)]
        if rest is not None:
            at = max(end, trace[-1][0] + CONTROL_PERIOD * (ended != "completed"))
            if at > trace[-1][0]:
                trace.append((at, np.array(rest, dtype=float)))
        motion = ExecutedMotion(
            commanded,
            np.array([t for t, _ in trace]),
            np.array([q for _, q in trace]),
            ended,  # type: ignore[arg-type]
        )
        for listener in list(self.motion_listeners):
            try:
                listener(motion)
            except Exception:  # a viewer's failure must not change what the motion did
                _log.exception(
                    "a motion listener of the %s executor of %s failed", self.name, self.model.name
                )

    def _check_stop(self, t: float, positions: FloatArray) -> None:
        """For `_run`, once per control period: raise MotionStopped if a stop was requested
        (t: seconds into the trajectory; positions: the joints measured last)."""
        if self._stop_requested.is_set():
            raise MotionStopped(
                f"the motion was stopped at t = {t:.3f} s ({self._stop_cause}); the robot is "
                "held at rest where it stopped",
                positions,
            )

    def _request_stop(self, cause: str) -> None:
        self._stop_cause = cause
        self._stop_requested.set()

    def _held(self, stopped: MotionStopped) -> NoReturn:
        """Hold the robot after a stop, then raise the stop with the joints it rests at."""
        try:
            self._stop()
            rest = self._state().positions
        except Exception as exc:  # could not hold: that is a fault, not a stop
            last = self._fault()
            raise ExecutorFault(
                f"{stopped}, but holding the robot failed: {type(exc).__name__}: {exc}", last
            ) from exc
        self._positions = np.asarray(rest, dtype=float)
        raise MotionStopped(str(stopped), rest) from None

    @contextlib.contextmanager
    def _ctrl_c_stops(self) -> Iterator[None]:
        """In the main thread, make Ctrl-C a stop request for the duration (a second Ctrl-C
        interrupts as usual, should the stop itself hang). A Ctrl-C that comes after the
        motion's last stop check (as it ends) is not lost: KeyboardInterrupt once it has."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        pressed = False

        def on_ctrl_c(signum: int, frame: Any) -> None:
            nonlocal pressed
            if self._stop_requested.is_set():
                raise KeyboardInterrupt
            pressed = True
            self._request_stop("Ctrl-C")

        previous = signal.signal(signal.SIGINT, on_ctrl_c)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)
        if pressed:  # the motion ended without meeting the stop: the Ctrl-C still interrupts
            raise KeyboardInterrupt

    def _fault(self) -> FloatArray | None:
        """Stop as well as possible after a failure, keep the last known joints, disconnect."""
        last = None
        try:
            last = self._state().positions
            self._stop()
        except Exception:  # the connection itself may be what failed
            pass
        with contextlib.suppress(Exception):
            self._disconnect()
        self._connected = False
        if last is not None:
            self._positions = np.asarray(last, dtype=float)
        return last

    def check(self, trajectory: JointTrajectory) -> None:
        """Raise TrajectoryRefused unless the trajectory is safe to start from here."""
        m = self.model
        if trajectory.dof != m.dof:
            raise TrajectoryRefused(f"trajectory has {trajectory.dof} joints, {m.name} has {m.dof}")
        start_gap = float(np.max(np.abs(trajectory.positions[0] - self._state().positions)))
        if start_gap > START_TOLERANCE:
            raise TrajectoryRefused(
                f"trajectory starts {start_gap:.3g} rad away from the current joints; "
                "plan it from the current state"
            )
        if trajectory.duration > self.max_duration:
            raise TrajectoryRefused(
                f"the trajectory lasts {trajectory.duration:.6g} s, longer than {m.name}'s "
                f"bound of {self.max_duration:g} s; check the speed_scale or the skill's "
                f"duration, or raise {self.max_duration_setting}"
            )
        lim = m.limits
        low = trajectory.positions < lim.lower
        high = trajectory.positions > lim.upper
        if low.any() or high.any():
            k, j = np.argwhere(low | high)[0]
            value = trajectory.positions[k, j]
            bound = lim.lower[j] if low[k, j] else lim.upper[j]
            raise TrajectoryRefused(
                f"waypoint {k} (t = {trajectory.times[k]:.3f} s) puts {m.joint_names[j]} at "
                f"{value:.6g}, outside its limit {bound:.6g}"
            )
        velocities = np.abs(trajectory.segment_velocities())
        over = velocities > lim.velocity * (1 + VELOCITY_TOLERANCE)
        if over.any():
            k, j = np.argwhere(over)[0]
            raise TrajectoryRefused(
                f"segment {k} (t = {trajectory.times[k]:.3f} s) moves {m.joint_names[j]} at "
                f"{velocities[k, j]:.6g} rad/s, above its limit {lim.velocity[j]:.6g}"
            )
        accelerations = trajectory.peak_accelerations()
        too_fast = accelerations > lim.acceleration * (1 + ACCELERATION_TOLERANCE)
        if too_fast.any():
            j = int(np.argmax(too_fast))
            raise TrajectoryRefused(
                f"the trajectory accelerates {m.joint_names[j]} at {accelerations[j]:.6g} rad/s^2, "
                f"above its limit {lim.acceleration[j]:.6g}; time it with time_parameterize"
            )

    def _require_connected(self, action: str) -> None:
        if not self._connected:
            raise ExecutorError(
                f"cannot {action}: the {self.name} executor of {self.model.name} is not "
                "connected (call connect first)"
            )

    # what subclasses provide -------------------------------------------------------------

    @abstractmethod
    def _run(self, trajectory: JointTrajectory) -> ExecutionReport:
        """Move along a checked trajectory."""

    def _connect(self, initial: FloatArray) -> None:  # noqa: B027 - an optional hook, empty by default
        """Hook: set up (e.g. start a simulation) with the robot at initial."""

    def _disconnect(self) -> None:  # noqa: B027 - an optional hook, empty by default
        """Hook: release resources."""

    def _stop(self) -> None:  # noqa: B027 - an optional hook, empty by default
        """Hook: halt motion."""

    def _state(self) -> JointState:
        return JointState(self._positions.copy(), np.zeros(self.model.dof), self._time)


class KinematicExecutor(Executor):
    """Ideal executor: follows every checked trajectory exactly, instantly or (real_time)
    at the trajectory's own pace on the wall clock, a dry run that stop() can interrupt."""

    name = "kinematic"

    def __init__(
        self, model: RobotModel, *, real_time: bool = False, period_deadline: float = 0.5
    ) -> None:
        super().__init__(model)
        self.real_time = real_time
        """Play each trajectory in wall-clock time, one control period at a time."""
        self.period_deadline = period_deadline
        """Watchdog in real time: a control period that ends this many seconds late (the
        process starved or stalled) stops the motion. It runs in the same process, so it acts
        when the stall ends, not during it."""

    def _run(self, trajectory: JointTrajectory) -> ExecutionReport:
        if not self.real_time:
            self._check_stop(0.0, self._positions)
            self._positions = np.array(trajectory.positions[-1])
            self._time += trajectory.duration
            return ExecutionReport(self._positions.copy(), trajectory.duration, 0.0)
        started, t = time.monotonic(), 0.0
        try:
            while t < trajectory.duration:
                self._check_stop(t, self._positions)
                t = min(trajectory.duration, t + CONTROL_PERIOD)
                time.sleep(max(0.0, started + t - time.monotonic()))
                late = time.monotonic() - (started + t)
                if late > self.period_deadline:
                    raise ExecutorFault(
                        f"watchdog: the control period ending at t = {t:.3f} s ran {late:.3f} s "
                        f"late, beyond its {self.period_deadline:g} s deadline; motion stopped",
                        self._positions.copy(),
                    )
                self._positions = trajectory.sample(t)
                self._traced(t, self._positions)
        finally:
            self._time += t
        self._positions = np.array(trajectory.positions[-1])
        return ExecutionReport(self._positions.copy(), trajectory.duration, 0.0)
