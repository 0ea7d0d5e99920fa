"""`robobasis bench startup`: a whole `robobasis fk ur5 0 0 0 0 0 0` process beside
`python -c "import numpy, pinocchio"`, the floor any robobasis command stands on.

Protocol: `rounds` runs of each, alternated so that both see the same machine load; wall
time per process, medians; the ratio is the target's (<= 1.5). Beside them, the floor of
every command that reads plugins.toml: numpy and pinocchio with pydantic and the file's
models (robobasis.schemas.plugins_config), which validate it.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from typing import Any

from .ik import machine

FLOOR = [sys.executable, "-c", "import numpy, pinocchio"]
FK = [sys.executable, "-m", "robobasis", "fk", "ur5", "0", "0", "0", "0", "0", "0"]
CONFIG_FLOOR = [
    sys.executable,
    "-c",
    "import numpy, pinocchio, robobasis.schemas.plugins_config",
]


def _seconds(command: list[str], env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def run(rounds: int = 7) -> dict[str, Any]:
    """The report: median seconds of both processes and their ratio."""
    # bytecode compiled (written even where PYTHONDONTWRITEBYTECODE is set, as pip compiles
    # an install) and the disk cache warm, as for a user's second call
    _seconds(FK, {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"})
    floor, fk, config_floor = [], [], []
    for _ in range(rounds):
        floor.append(_seconds(FLOOR))
        fk.append(_seconds(FK))
        config_floor.append(_seconds(CONFIG_FLOOR))
    return {
        "benchmark": "startup",
        "machine": machine(),
        "results": [
            {
                "rounds": rounds,
                "fk_process_s": statistics.median(fk),
                "numpy_pinocchio_import_s": statistics.median(floor),
                "ratio": statistics.median(fk) / statistics.median(floor),
                "target_ratio": 1.5,
                "config_models_import_s": statistics.median(config_floor),
                "config_models_ratio": statistics.median(config_floor) / statistics.median(floor),
            }
        ],
    }
