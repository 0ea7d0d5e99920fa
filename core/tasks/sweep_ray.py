"""Sweep points as Ray tasks on an existing cluster (`--ray ADDRESS`, or `auto`).

Ray is an optional extra (`pip install robobasis[ray]`). Each Ray actor is a sweep Worker: it
builds its robots once and runs many points, exactly like a local worker process.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from robobasis.core.errors import ConfigError
from robobasis.core.tasks.sweep_points import Point, Worker


def execute(
    todo: list[Point], args: tuple[Any, ...], workers: int, address: str
) -> Iterator[dict[str, Any]]:
    try:
        import ray
        from ray.util import ActorPool
    except ImportError as exc:
        raise ConfigError("--ray needs Ray: pip install 'robobasis[ray]'") from exc
    started_here = not ray.is_initialized()
    if started_here:
        try:
            ray.init(
                address=None if address == "local" else address,
                include_dashboard=False,
                log_to_driver=False,
                ignore_reinit_error=True,
            )
        except ConnectionError as exc:
            raise ConfigError(
                f"--ray {address}: no Ray cluster to connect to ({exc}); start one with "
                "`ray start --head`, or give --ray local to start Ray for this sweep alone"
            ) from None
    try:
        actor = ray.remote(Worker)
        pool = ActorPool([actor.remote(*args) for _ in range(max(1, workers))])
        yield from pool.map_unordered(lambda a, point: a.run.remote(point), todo)
    finally:
        if started_here:
            ray.shutdown()
