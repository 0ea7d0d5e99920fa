"""`robobasis bench vision [--peers]`: colored-cube detection in 640 x 480 RGB-D frames,
and finding a colored object in large unorganized clouds.

Frames: time per frame (the render excluded) and the fitted centre's error over random
placements, with the Kinect depth-noise model on. With peers, the plain OpenCV pipeline
(cvtColor + inRange mask, the masked pixels' 3-D points, their centroid: no blobs, no
outlier rejection, no shape fit) on the same frames, with its error.

Clouds: `detect` (HSV mask, single-linkage blobs at 2 cm, outlier rejection, centroid) on
1e6 red points laid out four ways. Time and memory come from two calls: tracing slows
numpy's allocations (by 1.5-2x here), so the timed call runs untraced. Memory is the
process's peak resident set during the second call (Linux's VmHWM, reset just before it:
it counts the C++ allocations of scipy's k-d trees, which tracemalloc never sees), beside
the resident set before it; elsewhere, tracemalloc's peak, labelled so.
"""

from __future__ import annotations

import gc
import time
import tracemalloc
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from robobasis.core._pybullet import p
from robobasis.core.perception.camera import DepthNoise, RGBDFrame, look_at, render
from robobasis.core.perception.detection import SATURATION, VALUE, detect, detect_in_frame
from robobasis.core.perception.scene import add_object, move_object
from robobasis.schemas.colors import hue_range
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

from .ik import machine


def run(
    frames: int = 50, seed: int = 0, *, peers: bool = False, cloud_points: int = 1_000_000
) -> dict[str, Any]:
    """The report: the frame pipeline's row (and the OpenCV peer's), then one per cloud."""
    rows = _frames(frames, seed, peers)
    return {"benchmark": "vision", "machine": machine(), "results": rows + clouds(cloud_points)}


def _opencv_centroid(frame: RGBDFrame, hue: tuple[float, float]) -> np.ndarray | None:
    """The peer: the color's pixels by cv2.inRange on HSV, and their 3-D centroid."""
    import cv2

    hsv = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2HSV)
    low = np.array([hue[0] / 2, SATURATION[0] * 255, VALUE[0] * 255])
    high = np.array([hue[1] / 2, SATURATION[1] * 255, VALUE[1] * 255])
    mask = cv2.inRange(hsv, low, high) > 0
    if hue[0] > hue[1]:  # red wraps through 0
        mask = (cv2.inRange(hsv, low, np.array([179, high[1], high[2]])) > 0) | (
            cv2.inRange(hsv, np.array([0, low[1], low[2]]), high) > 0
        )
    points = frame.points(mask)
    return points.mean(axis=0) if len(points) else None


def _frames(frames: int, seed: int, peers: bool) -> list[dict[str, Any]]:
    client = p.connect(p.DIRECT)
    try:
        add_object(
            client,
            WorldObject(
                pose=Pose(position=(0.5, 0.0, -0.01)),
                shape="box",
                size=(1.2, 1.2, 0.02),
                color="white",
            ),
        )
        cube = WorldObject(
            pose=Pose(position=(0.5, 0.0, 0.025)), shape="box", size=(0.05,) * 3, color="red"
        )
        body = add_object(client, cube)
        camera = look_at(np.array([1.4, 0.0, 1.0]), np.array([0.45, 0.0, 0.0]))
        rng = np.random.default_rng(seed)
        detect_s, render_s, errors, surface = [], [], [], []
        peer_s, peer_errors = [], []
        for i in range(frames):
            x, y, yaw = rng.uniform(0.25, 0.7), rng.uniform(-0.3, 0.3), rng.uniform(0.0, np.pi)
            move_object(
                client,
                body,
                cube.model_copy(
                    update={
                        "pose": Pose(
                            position=(x, y, 0.025),
                            quaternion_xyzw=(
                                0.0,
                                0.0,
                                float(np.sin(yaw / 2)),
                                float(np.cos(yaw / 2)),
                            ),
                        )
                    }
                ),
            )
            t0 = time.perf_counter()
            frame = render(client, camera, noise=DepthNoise(seed=i))
            render_s.append(time.perf_counter() - t0)
            gc.disable()
            t0 = time.perf_counter()
            found = detect_in_frame(frame, hue_range("red"), shape="cube", size=0.05)
            detect_s.append(time.perf_counter() - t0)
            if peers:
                t0 = time.perf_counter()
                centroid = _opencv_centroid(frame, hue_range("red"))
                peer_s.append(time.perf_counter() - t0)
            gc.enable()
            if found.centre is None or found.surface_centroid is None:
                raise RuntimeError(f"frame {i}: the cube was not found")
            R, t = frame.camera_pose[:3, :3], frame.camera_pose[:3, 3]
            truth = np.array([x, y, 0.025])
            errors.append(float(np.linalg.norm(R @ found.centre + t - truth)))
            surface.append(float(np.linalg.norm(R @ found.surface_centroid + t - truth)))
            if peers:
                if centroid is None:
                    raise RuntimeError(f"frame {i}: the OpenCV peer found no red pixel")
                peer_errors.append(float(np.linalg.norm(R @ centroid + t - truth)))
    finally:
        p.disconnect(client)
    peer_rows = (
        [
            {
                "peer": "OpenCV mask + 3-D centroid",
                "frames": frames,
                "detect_median_ms": float(np.median(peer_s) * 1e3),
                "centre_error_mean_mm": float(np.mean(peer_errors) * 1e3),
                "centre_error_max_mm": max(peer_errors) * 1e3,
            }
        ]
        if peers
        else []
    )
    return [
        {
            "frames": frames,
            "image": "640x480",
            "detect_median_ms": float(np.median(detect_s) * 1e3),
            "detect_p95_ms": float(np.percentile(detect_s, 95) * 1e3),
            "render_median_ms": float(np.median(render_s) * 1e3),
            "centre_error_max_mm": max(errors) * 1e3,
            "centre_error_mean_mm": float(np.mean(errors) * 1e3),
            "surface_centroid_error_mean_mm": float(np.mean(surface) * 1e3),
        },
        *peer_rows,
    ]


def clouds(points: int = 1_000_000, seed: int = 0) -> list[dict[str, Any]]:
    """detect() on red clouds of `points` points: dense (a 1 m x 1 m surface, a 30 cm
    volume), uniform in 1 m^3, and sparse (5 m^3: blobs of a few points, none kept). Each
    is timed on its first call, after one detection on a small cloud."""
    rng = np.random.default_rng(seed)
    n = points
    layouts = {
        "dense surface 1 m^2": np.column_stack(
            [rng.uniform(0, 1, n), rng.uniform(0, 1, n), rng.normal(0, 0.001, n)]
        ),
        "dense volume 0.3 m cube": rng.uniform(0, 0.3, (n, 3)),
        "uniform 1 m cube": rng.uniform(0, 1, (n, 3)),
        "sparse 5 m cube": rng.uniform(0, 5, (n, 3)),
    }
    red = np.tile([220.0, 30.0, 30.0], (n, 1))

    def find(cloud: np.ndarray) -> int:
        found = detect(
            cloud,
            hue_range("red"),
            SATURATION,
            VALUE,
            cluster_distance=0.02,
            outlier_mad=3.0,
            min_points=30,
        )
        return len(found.blobs)

    # warm-up: the first detection imports scipy.spatial and scipy.sparse (0.3-1 s here),
    # which would land in the first cloud's time
    find(np.hstack([rng.uniform(0, 0.1, (1000, 3)), np.tile([220.0, 30.0, 30.0], (1000, 1))]))
    rows = []
    for name, xyz in layouts.items():
        cloud = np.hstack([xyz, red])
        t0 = time.perf_counter()
        blobs = find(cloud)
        seconds = time.perf_counter() - t0
        rows.append(
            {
                "cloud": name,
                "points": n,
                "seconds": seconds,
                **_peak_memory(partial(find, cloud)),
                "blobs": blobs,
                "target_seconds": 2.0,
                "target_gb": 2.0,
            }
        )
    return rows


_STATUS = Path("/proc/self/status")


def _peak_memory(call: Callable[[], object]) -> dict[str, Any]:
    """The peak memory of one call: resident (all allocations) where Linux lets the peak be
    reset, else traced by tracemalloc (numpy's and Python's allocations only)."""
    gc.collect()
    try:
        Path("/proc/self/clear_refs").write_text("5")  # resets VmHWM to the current VmRSS
    except OSError:
        tracemalloc.start()
        try:
            call()
            return {
                "memory": "tracemalloc peak",
                "peak_gb": tracemalloc.get_traced_memory()[1] / 1e9,
            }
        finally:
            tracemalloc.stop()
    before = _status_kb("VmRSS")
    call()
    return {
        "memory": "peak resident set (VmHWM)",
        "peak_gb": _status_kb("VmHWM") / 1e6,
        "resident_before_gb": before / 1e6,
    }


def _status_kb(field: str) -> int:
    for line in _STATUS.read_text().splitlines():
        if line.startswith(f"{field}:"):
            return int(line.split()[1])
    raise RuntimeError(f"{_STATUS} has no {field}")
