"""The live view: the scene of a run served on localhost by a MeshCat server while it runs.

`LiveView` is a `Recording` (so a replay can be written at the end) that also sends the
scene to MeshCat's own server (meshcat-server, started as a child process, listening on
127.0.0.1): the robots at their places, the objects, the floor and the camera when the run
starts; each motion, once the executor reports it, played at its own pace (times `speed`) as
joint poses; each step's paths and target when it ends, and a collision refusal until the
next step ends. A browser that opens the URL at any time gets the scene as it is then (the
server keeps it).
"""

from __future__ import annotations

import contextlib
import io
import time
from typing import Any

import numpy as np
from robobasis.core.execution.executor import ExecutedMotion
from robobasis.core.framework.robot import Robot
from robobasis.core.replay.errors import ReplayError
from robobasis.core.replay.recording import RecordedRobot, Recording
from robobasis.core.replay.scene import (
    TYPED_ARRAYS,
    Command,
    collision_commands,
    collision_path,
    path_commands,
    pose_commands,
    static_commands,
    target_commands,
    view_commands,
)
from robobasis.core.tasks.runner import StepRecord
from robobasis.core.tasks.sequence import LoadedSequence
from robobasis.schemas.outcome import BehaviorOutcome

FRAME_PERIOD = 0.04
"""Seconds between two poses the live view sends during a motion (25 per second)."""


class LiveView(Recording):
    """A run shown as it goes on a MeshCat server on localhost."""

    def __init__(self, speed: float = 1.0) -> None:
        super().__init__()
        if not speed > 0:
            raise ReplayError(f"the live view's speed must be > 0, got {speed}")
        self.speed = speed
        """Motions play this many times faster than on the executor's clock."""
        try:
            import meshcat

            with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL itself
                self._viewer = meshcat.Visualizer()
        except Exception as exc:  # zmq or tornado failing to bind, the server dying
            raise ReplayError(f"the MeshCat server did not start: {exc}") from exc
        self.url: str = self._viewer.url()
        """Where a browser sees the scene."""
        self.zmq_url: str = self._viewer.window.zmq_url
        self._paths_sent = 0
        self._shown_collision: str | None = None

    def show(self, robots: list[Robot]) -> None:
        """Show robots where they stand, with nothing running (`robobasis view --robot`)."""
        for robot in robots:
            self.robots[robot.name] = RecordedRobot(robot, np.array(robot.standing()))
        self._send_all([*view_commands(self), *static_commands(self)])

    def wait_for_browser(self) -> None:
        """Block until a browser has the page open."""
        self._viewer.wait()

    def close(self) -> None:
        """Stop the MeshCat server."""
        proc = getattr(self._viewer.window, "server_proc", None)
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()

    # RunObserver -----------------------------------------------------------------------

    def run_started(self, loaded: LoadedSequence, robots: dict[str, Robot]) -> None:
        super().run_started(loaded, robots)
        self._send_all([*view_commands(self), *static_commands(self)])

    def step_finished(self, record: StepRecord, outcome: BehaviorOutcome, robot: Robot) -> None:
        moved = {name: poses[-1][1] for name, poses in self.objects.items()}
        super().step_finished(record, outcome, robot)
        commands = path_commands(self, start=self._paths_sent)
        self._paths_sent = len(self.motions)
        commands += target_commands(self.steps, start=len(self.steps) - 1)
        if self._shown_collision is not None:  # a refusal is shown until the next step ends
            commands.append({"type": "delete", "path": self._shown_collision})
            self._shown_collision = None
        if outcome.collision is not None:
            commands += collision_commands(self, start=len(self.steps) - 1)
            self._shown_collision = collision_path(len(self.steps) - 1, self.steps[-1])
        for name, poses in self.objects.items():
            if poses[-1][1] != moved[name]:
                commands += static_commands(self, only_object=name)
        self._send_all(commands)

    def watch(self, robot: Robot) -> None:
        if robot.name in self.robots:
            return
        super().watch(robot)
        self.listen(robot, lambda motion: self._play(robot, motion))

    # sending ---------------------------------------------------------------------------

    def _play(self, robot: Robot, motion: ExecutedMotion) -> None:
        """Send the motion's poses at its own pace (times speed)."""
        started, end = time.monotonic(), float(motion.times[-1])
        t = 0.0
        while True:
            q = np.array(
                [np.interp(t, motion.times, motion.positions[:, j]) for j in range(robot.dof)]
            )
            self._send_all(pose_commands(robot.name, robot, q))
            if t >= end:
                return
            t = min(end, t + FRAME_PERIOD * self.speed)
            time.sleep(max(0.0, started + t / self.speed - time.monotonic()))

    def _send_all(self, commands: list[Command]) -> None:
        for command in commands:
            self._viewer.window.send(_Lowered(command))


class _Lowered:
    """A command in the form meshcat's ViewerWindow.send takes (an object with lower())."""

    def __init__(self, command: Command) -> None:
        self.command = command

    def lower(self) -> dict[str, Any]:
        lowered: dict[str, Any] = _msgpack_ready(self.command)
        return lowered


def _msgpack_ready(value: Any) -> Any:
    """numpy arrays as MeshCat's typed-array extension types (Float32Array, Uint32Array)."""
    import umsgpack

    if isinstance(value, np.ndarray):
        code = TYPED_ARRAYS[str(value.dtype)][1]
        return umsgpack.Ext(code, np.ascontiguousarray(value).tobytes())
    if isinstance(value, dict):
        return {k: _msgpack_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_msgpack_ready(v) for v in value]
    return value


__all__ = ["LiveView"]
