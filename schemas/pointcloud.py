"""A colored point cloud as an N x 6 array: x, y, z (m, camera frame) and r, g, b (0-255)."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from numpy.typing import NDArray
from pydantic import PlainSerializer, PlainValidator, WithJsonSchema


def _to_cloud(value: Any) -> NDArray[np.float64]:
    try:
        cloud = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"point cloud must be numbers in an N x 6 array: {exc}") from exc
    if cloud.ndim != 2 or cloud.shape[1] != 6:
        raise ValueError(f"point cloud must have shape N x 6 (x y z r g b), got {cloud.shape}")
    if not np.isfinite(cloud[:, 3:]).all():
        raise ValueError("point cloud colors must be finite")
    if cloud.size and (cloud[:, 3:].min() < 0 or cloud[:, 3:].max() > 255):
        raise ValueError("point cloud colors r, g, b must lie in 0..255")
    # Rows with a non-finite position are sensor holes (no depth): kept, and skipped later.
    cloud.setflags(write=False)
    return cloud


PointCloudArray = Annotated[
    NDArray[np.float64],
    PlainValidator(_to_cloud),
    PlainSerializer(lambda a: np.asarray(a).tolist(), return_type=list),
    WithJsonSchema(
        {
            "type": "array",
            "items": {"type": "array", "items": {"type": "number"}, "minItems": 6, "maxItems": 6},
            "description": "N x 6 rows: x, y, z (m, camera frame), r, g, b (0-255)",
        }
    ),
]
