"""A pybullet simulation in a child process that the executor supervises with deadlines.

pybullet's calls block in C and hold the GIL: a watchdog thread in the same process cannot
even run while a step hangs, let alone end it. A robot controller trusts a watchdog that is
independent of what it watches, so the simulation runs in its own process. Every request has
a deadline; a child that misses it (hung, stopped, or just too slow) is killed, which freezes
the simulated robot where it was, and the request raises SimulationLost. The parent keeps the
last joints the child measured, so the fault can say where the robot stopped.

Children are forked from a forkserver (started once per parent process, with robobasis
preloaded), so a child starts in a few hundred milliseconds and never inherits the parent's
threads or locks.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable, Generator, Iterator
from types import FrameType
from typing import Any, Literal

import pinocchio as pin
from robobasis.core.execution._simulation_server import serve
from robobasis.core.execution.errors import ExecutorError
from robobasis.core.execution.pybullet_world import PybulletWorld
from robobasis.core.kinematics.model import RobotModel

START_DEADLINE = 60.0
"""Seconds a new child may take to load the robot (the first start imports robobasis)."""
REQUEST_DEADLINE = 30.0
"""Seconds any request without its own deadline may take (a camera render, a scene object)."""
HEARTBEAT_FRACTION = 0.1
"""A stream's watchdog reads the child's progress counter this often (of its deadline)."""

_context = multiprocessing.get_context("forkserver")
_context.set_forkserver_preload(["robobasis.core.execution._simulation_server"])


def _forget_parents_forkserver() -> None:
    """A process forked from one that started the forkserver (a sweep's worker after a
    one-worker pybullet sweep in the same process) must start its own: multiprocessing checks
    the inherited server with waitpid, which fails (ChildProcessError) in a process that is
    not the server's parent."""
    from multiprocessing import forkserver

    server: Any = getattr(forkserver, "_forkserver", None)
    if server is None or getattr(server, "_forkserver_pid", None) is None:
        return
    alive = getattr(server, "_forkserver_alive_fd", None)
    if alive is not None:
        os.close(alive)  # our copy only: the parent's keeps its server alive
    server._forkserver_alive_fd = None
    server._forkserver_address = None
    server._forkserver_pid = None


os.register_at_fork(after_in_child=_forget_parents_forkserver)


INTERRUPTS = (signal.SIGINT, signal.SIGTERM)
"""Signals whose Python handlers wait for the end of a request (`_interrupts_deferred`)."""


@contextlib.contextmanager
def _interrupts_deferred(on_interrupt: Callable[[], None]) -> Iterator[None]:
    """Ctrl-C (and a SIGTERM that a command turns into an exit) held back until the block
    ends, then handled as it would have been; on_interrupt() runs at once (it raises the
    halt flag, so that a motion streaming meanwhile ends at its next period). A request and
    its reply are one message each way: a KeyboardInterrupt between the bytes of one left
    the pipe unreadable, the simulation lost and the robot no longer stoppable (found by
    Ctrl-C between two motions of the main job). Only Python handlers raise mid-read, and
    only in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    handlers = {int(s): h for s in INTERRUPTS if callable(h := signal.getsignal(s))}
    if not handlers:
        yield
        return
    caught: list[tuple[int, FrameType | None]] = []

    def catch(signum: int, frame: FrameType | None) -> None:
        on_interrupt()
        caught.append((signum, frame))

    for number in handlers:
        signal.signal(number, catch)
    try:
        yield
    finally:
        for number, handler in handlers.items():
            signal.signal(number, handler)
        for signum, frame in caught:  # KeyboardInterrupt, or the executor's stop request
            handlers[signum](signum, frame)


class SimulationLost(ExecutorError):
    """The simulation's process missed a deadline or died; it is gone (killed if needed)."""


Reply = tuple[Literal["ok", "part"], Any]
"""A message of the child for the current request: its end ("ok", value) or, while it
streams, one ("part", item)."""


class SimulationProcess:
    """One robot's PybulletWorld in a supervised child process.

    Requests are serialised: one at a time, from any thread (a stream holds its turn until
    it ends or is closed)."""

    def __init__(
        self,
        model: RobotModel,
        world_T_base: pin.SE3,
        *,
        time_step: float,
        world_class: type[PybulletWorld] = PybulletWorld,
    ) -> None:
        self.model = model
        self._lock = threading.Lock()
        self._sequence = 0
        self._halt = _context.RawValue("b", 0)
        """Shared with the child: nonzero ends the stream running there at its next period
        (a plain byte of shared memory, safe to set from a signal handler)."""
        self._progress = _context.RawValue("q", 0)
        """Shared with the child: the steps its running stream has completed (the stream's
        heartbeat; it survives the child, for the message that names where it stopped)."""
        self._joints = _context.RawArray("d", model.dof)
        """Shared with the child: the joints at the end of its last period (likewise)."""
        self._connection, child = _context.Pipe()
        shared = (self._halt, self._progress, self._joints)
        self._process = _context.Process(
            target=serve,
            args=(child, model, world_T_base, time_step, world_class, *shared),
            name=f"robobasis-simulation-{model.name}",
            daemon=True,
        )
        self._process.start()
        child.close()
        try:
            self._receive(0, "start", START_DEADLINE)
        except BaseException:
            self.kill()
            raise

    @property
    def alive(self) -> bool:
        """True while the child runs."""
        return self._process.is_alive()

    @property
    def progress(self) -> int:
        """Steps the child's current (or last) stream has completed."""
        return int(self._progress.value)

    @property
    def last_joints(self) -> list[float]:
        """The joints the child measured at the end of its stream's last period (zeros
        before any stream)."""
        return list(self._joints)

    @property
    def pid(self) -> int | None:
        """The child's process id (for an operator, or a test that freezes it)."""
        return self._process.pid

    def call(
        self, method: str, *args: Any, deadline: float = REQUEST_DEADLINE, **kwargs: Any
    ) -> Any:
        """The child's SimulationServer.method(*args, **kwargs), within deadline seconds."""
        with self._lock:
            return self._request(method, args, kwargs, deadline)

    def try_call(
        self,
        method: str,
        *args: Any,
        wait: float,
        deadline: float = REQUEST_DEADLINE,
        **kwargs: Any,
    ) -> tuple[bool, Any]:
        """(True, call(...)'s value), or (False, None) without sending anything when the
        simulation's turn stays taken for `wait` seconds (a stream holds it to its end)."""
        if not self._lock.acquire(timeout=wait):
            return False, None
        try:
            return True, self._request(method, args, kwargs, deadline)
        finally:
            self._lock.release()

    def _request(
        self, method: str, args: tuple[Any, ...], kwargs: dict[str, Any], deadline: float
    ) -> Any:
        """One request and its reply; the caller holds the turn."""
        with _interrupts_deferred(self.halt):
            self._send(method, args, kwargs)
            kind, value = self._receive(self._sequence, method, deadline)
            while kind == "part":  # a generator called as a request: its parts are dropped
                kind, value = self._receive(self._sequence, method, deadline)
            return value

    def stream(
        self, method: str, *args: Any, deadline: float = REQUEST_DEADLINE, **kwargs: Any
    ) -> Generator[Any, None, None]:
        """The items of the child's generator SimulationServer.method(*args, **kwargs). The
        watchdog's heartbeat is the child's progress counter: the child is killed when it
        stops advancing for deadline seconds (an item may take longer, while the counter
        moves), and SimulationLost raised; `progress` then says where it stopped. `halt()` ends
        it at the child's next period, as does a flag raised before it started (`resume()`
        lowers it: the caller does, where its motion begins). The stream holds the
        simulation's turn until it ends: a caller that may leave it early closes it
        (contextlib.closing), which raises the halt flag (the child's items still on their
        way are dropped by the next request)."""
        with self._lock:
            ended = False
            try:
                self._progress.value = 0  # > 0 only once this stream's child has done a period
                with _interrupts_deferred(self.halt):
                    self._send(method, args, kwargs)
                while True:
                    with _interrupts_deferred(self.halt):
                        kind, value = self._receive(
                            self._sequence, method, deadline, heartbeat=True
                        )
                    if kind == "ok":
                        ended = True
                        return
                    yield value
            finally:
                if not ended:
                    self.halt()

    def halt(self) -> None:
        """Ask the stream running in the child to end at its next period (from any thread,
        or a signal handler); streams end at once until `resume()`."""
        self._halt.value = 1

    def resume(self) -> None:
        """Lower the halt flag (an interrupt or a stream closed early leaves it raised)."""
        self._halt.value = 0

    def _send(self, method: str, args: tuple[Any, ...], kwargs: dict[str, Any]) -> None:
        if not self._process.is_alive():
            raise SimulationLost(f"the simulation of {self.model.name} is not running")
        self._sequence += 1
        try:
            self._connection.send((self._sequence, method, args, kwargs))
        except (BrokenPipeError, OSError) as exc:
            self.kill()
            raise SimulationLost(f"the simulation of {self.model.name} is gone: {exc}") from exc

    def run(self, function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """function(client, *args, **kwargs) in the child, on its pybullet client: for scene
        objects and renders (function must be importable: it travels by name)."""
        return self.call("run", function, *args, **kwargs)

    def pybullet(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """pybullet.name(*args, physicsClientId=the child's client, **kwargs) in the child."""
        return self.call("pybullet", name, *args, **kwargs)

    def close(self) -> None:
        """Ask the child to close its world and end; kill it if it does not within a second."""
        with self._lock:
            if self._process.is_alive():
                try:
                    self._connection.send(None)
                    self._process.join(1.0)
                except OSError:
                    pass
            self.kill()

    def kill(self) -> None:
        """End the child now (a missed deadline); idempotent."""
        if self._process.is_alive():
            self._process.kill()
        self._process.join(5.0)
        self._connection.close()

    def _receive(
        self, sequence: int, method: str, deadline: float, *, heartbeat: bool = False
    ) -> Reply:
        """The next message for request `sequence` (those of older requests, whose caller
        gave up, are dropped), or SimulationLost after killing the child at the deadline: no
        message within deadline seconds, or with heartbeat, no advance of the progress
        counter for deadline seconds (it is read every HEARTBEAT_FRACTION of the deadline).
        An exception the request raised in the child is raised here."""
        slice_ = deadline * HEARTBEAT_FRACTION if heartbeat else deadline
        ends = time.monotonic() + deadline
        seen = self._progress.value
        while True:
            left = ends - time.monotonic()
            try:
                ready = left > 0 and self._connection.poll(min(left, slice_))
                reply = self._connection.recv() if ready else None
            except (EOFError, OSError) as exc:
                self.kill()
                code = self._process.exitcode
                raise SimulationLost(
                    f"the simulation of {self.model.name} died during {method} (exit code {code})"
                ) from exc
            if reply is None:
                if heartbeat and self._progress.value != seen:  # slow, but moving
                    seen = self._progress.value
                    ends = time.monotonic() + deadline
                    continue
                if time.monotonic() < ends:  # a slice of the deadline, not all of it
                    continue
                self.kill()
                raise SimulationLost(
                    f"the simulation of {self.model.name} did not answer {method} within its "
                    f"{deadline:g} s deadline; it was killed"
                )
            number, kind, value = reply
            if number != sequence:
                continue
            if kind == "error":
                raise value
            return kind, value
