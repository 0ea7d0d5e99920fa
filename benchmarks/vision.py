"""`robobasis bench vision`: colored-cube detection in 640 x 480 RGB-D frames.

Time per frame (the render excluded) and the fitted centre's error over random placements,
with the Kinect depth-noise model on.
"""

from __future__ import annotations

import gc
import time
from typing import Any

import numpy as np
import pybullet as p
from robobasis.core.perception.camera import DepthNoise, look_at, render
from robobasis.core.perception.detection import detect_in_frame
from robobasis.core.perception.scene import add_object, move_object
from robobasis.schemas.colors import hue_range
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

from .ik import machine


def run(frames: int = 50, seed: int = 0) -> dict[str, Any]:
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
            gc.enable()
            if found.centre is None or found.surface_centroid is None:
                raise RuntimeError(f"frame {i}: the cube was not found")
            R, t = frame.camera_pose[:3, :3], frame.camera_pose[:3, 3]
            truth = np.array([x, y, 0.025])
            errors.append(float(np.linalg.norm(R @ found.centre + t - truth)))
            surface.append(float(np.linalg.norm(R @ found.surface_centroid + t - truth)))
    finally:
        p.disconnect(client)
    return {
        "benchmark": "vision",
        "machine": machine(),
        "results": [
            {
                "frames": frames,
                "image": "640x480",
                "detect_median_ms": float(np.median(detect_s) * 1e3),
                "detect_p95_ms": float(np.percentile(detect_s, 95) * 1e3),
                "render_median_ms": float(np.median(render_s) * 1e3),
                "centre_error_max_mm": max(errors) * 1e3,
                "centre_error_mean_mm": float(np.mean(errors) * 1e3),
                "surface_centroid_error_mean_mm": float(np.mean(surface) * 1e3),
            }
        ],
    }
