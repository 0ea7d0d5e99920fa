"""`robobasis bench kinematics`: RobotModel.fk and .jacobian against the raw Pinocchio calls
they wrap, on the same configurations, in one run.

Protocol: per robot, `samples` configurations drawn inside the limits (fixed seed); each
timing is the median over `rounds` of one pass over them, per call, a wrapper and its raw
calls taking turns round by round. raw fk:
forwardKinematics + updateFramePlacement of the tool frame; raw jacobian:
computeJointJacobians + updateFramePlacement + getFrameJacobian (LOCAL_WORLD_ALIGNED), on a
data of their own. The wrappers add the input check and the base frame's transform (none
when the base is the model's root). Ratios are what to compare: absolute times drift with
the machine's load.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.model import RobotModel

from .ik import machine


def _per_call_us(
    configs: list[np.ndarray], calls: list[Callable[[np.ndarray], object]], rounds: int
) -> list[float]:
    """Per call, the median over rounds of one pass over configs, microseconds per call.
    The calls take turns round by round, so that a drift of the machine's speed weighs on
    each alike (measured one after the other, the ratios moved by up to 0.3)."""
    passes: list[list[float]] = [[] for _ in calls]
    for _ in range(rounds):
        for call, times in zip(calls, passes, strict=True):
            t0 = time.perf_counter()
            for q in configs:
                call(q)
            times.append((time.perf_counter() - t0) / len(configs))
    return [float(np.median(times) * 1e6) for times in passes]


def run(
    registry: RobotRegistry,
    names: list[str],
    *,
    samples: int = 2000,
    rounds: int = 7,
    seed: int = 0,
) -> dict[str, Any]:
    """The report: per robot, fk and jacobian beside the raw calls, and their ratios."""
    return {
        "benchmark": "kinematics",
        "machine": machine(),
        "protocol": {"samples": samples, "rounds": rounds, "seed": seed, "target_ratio": 1.5},
        "results": [_row(registry.robot(n).model, samples, rounds, seed) for n in names],
    }


def _row(model: RobotModel, samples: int, rounds: int, seed: int) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    configs = [model.random_configuration(rng) for _ in range(samples)]
    pm = model.pin_model
    data, tool = pm.createData(), model.tool_frame_id
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def raw_fk(q: np.ndarray) -> object:
        pin.forwardKinematics(pm, data, q)
        return pin.updateFramePlacement(pm, data, tool)

    def raw_jacobian(q: np.ndarray) -> object:
        pin.computeJointJacobians(pm, data, q)
        pin.updateFramePlacement(pm, data, tool)
        return pin.getFrameJacobian(pm, data, tool, frame)

    row: dict[str, Any] = {"robot": model.name, "dof": model.dof}
    for label, ours, raw in (("fk", model.fk, raw_fk), ("jacobian", model.jacobian, raw_jacobian)):
        ours_us, raw_us = _per_call_us(configs, [ours, raw], rounds)
        row |= {
            f"{label}_us": ours_us,
            f"raw_{label}_us": raw_us,
            f"{label}_ratio": ours_us / raw_us,
        }
    return row


__all__ = ["run"]
