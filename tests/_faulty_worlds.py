"""Simulated worlds with one fault each, for the pybullet executor's fault tests.

They run in the executor's child process (which imports them by name), so the fault happens
where a real one would: inside the simulation, out of the parent's reach.
"""

from __future__ import annotations

import os
import signal
import time

import pybullet as p
from robobasis.core.execution.pybullet_world import JointStates, PybulletWorld


class _Counting(PybulletWorld):
    calls = 0

    def step(self) -> None:
        self.calls += 1
        self.fault(self.calls)
        super().step()

    def fault(self, call: int) -> None:
        """What happens before step number `call`."""


class DroppingWorld(_Counting):
    """pybullet's connection drops at step 100."""

    def fault(self, call: int) -> None:
        if call == 100:
            p.disconnect(self.client)


class SlowWorld(_Counting):
    """Step 50 takes 0.6 s."""

    def fault(self, call: int) -> None:
        if call == 50:
            time.sleep(0.6)


class HangingWorld(_Counting):
    """Step 50 never returns (an hour, longer than any test)."""

    def fault(self, call: int) -> None:
        if call == 50:
            time.sleep(3600)


class FreezingWorld(_Counting):
    """The simulation's process is frozen by the OS (SIGSTOP) before step 30."""

    def fault(self, call: int) -> None:
        if call == 30:
            os.kill(os.getpid(), signal.SIGSTOP)


class _Misreading(PybulletWorld):
    """Measures right for 30 readings, then `misread` what it measures (every reading goes
    through joint_states: `joints` and `servo` included)."""

    readings = 0

    def joint_states(self) -> JointStates:
        states = super().joint_states()
        self.readings += 1
        if self.readings <= 30:
            return states
        q, v = self.misread([s[0] for s in states], [s[1] for s in states])
        return tuple(
            (position, speed, wrench, torque)
            for position, speed, (_, _, wrench, torque) in zip(q, v, states, strict=True)
        )

    def misread(self, q: list[float], v: list[float]) -> tuple[list[float], list[float]]:
        """The reading reported instead of q, v (fresh lists, free to change)."""
        return q, v


class RunawayWorld(_Misreading):
    """After 30 readings, the second joint is measured at ten times its velocity limit."""

    def misread(self, q: list[float], v: list[float]) -> tuple[list[float], list[float]]:
        v[1] = 10 * float(self.model.limits.velocity[1])
        return q, v


class DivergingWorld(_Misreading):
    """After 30 readings, the second joint is measured as NaN (a simulation that diverged)."""

    def misread(self, q: list[float], v: list[float]) -> tuple[list[float], list[float]]:
        q[1] = float("nan")
        return q, v


class SteadyButSlowWorld(PybulletWorld):
    """Every step takes 15 ms: a period of ten steps 0.15 s, alive but slow."""

    def step(self) -> None:
        time.sleep(0.015)
        super().step()
