"""Regenerates sequences/data/: a recorded colored point cloud and calibration observations.

The cloud is what the simulated Kinect of the main job's cell (its task file's camera) sees
of a red cube (5 cm, centred at 0.36, 0.0, 0.025) on a white table, in the camera frame,
cropped to the neighbourhood of the cube plus a sample of the table (to keep the file small). The
observations pair marker positions in that camera's frame with the same points in the world.

    .venv/bin/python scripts/make_sequence_data.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as p
from robobasis.core.perception.camera import DepthNoise, look_at, render
from robobasis.core.perception.scene import add_object
from robobasis.core.tasks.sequence import load
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

from robobasis.thesis.main_job import TASK_FILE

OUT = Path(__file__).resolve().parent.parent / "sequences" / "data"
CUBE_CENTRE = np.array([0.36, 0.0, 0.025])


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    simulation = load(TASK_FILE).sequence.simulation
    assert simulation is not None and simulation.camera is not None
    camera = look_at(np.array(simulation.camera.eye), np.array(simulation.camera.target))
    client = p.connect(p.DIRECT)
    try:
        add_object(
            client,
            WorldObject(
                pose=Pose(position=(0.35, 0.0, -0.01)),
                shape="box",
                size=(0.9, 1.0, 0.02),
                color="white",
            ),
        )
        add_object(
            client,
            WorldObject(
                pose=Pose(position=tuple(CUBE_CENTRE)), shape="box", size=(0.05,) * 3, color="red"
            ),
        )
        frame = render(client, camera, noise=DepthNoise(seed=42))
    finally:
        p.disconnect(client)
    cloud = frame.cloud()
    world = frame.cloud(world=True)[:, :3]
    near = np.linalg.norm(world - CUBE_CENTRE, axis=1) < 0.15
    rng = np.random.default_rng(0)
    table = rng.choice(np.flatnonzero(~near), size=3000, replace=False)
    keep = np.concatenate([np.flatnonzero(near), table])
    np.save(OUT / "red_cube_cloud.npy", cloud[keep].astype(np.float32))
    # calibration: 10 marker positions (world) and where the camera sees them (0.5 mm noise)
    grid = np.array(
        [
            [x, y, z]
            for z in (0.1, 0.3)
            for x, y in ((0.25, -0.15), (0.25, 0.15), (0.35, 0.0), (0.45, -0.15), (0.45, 0.15))
        ]
    )
    seen = np.array([camera.actInv(q) for q in grid]) + rng.normal(scale=0.0005, size=grid.shape)
    lines = ["# calibration observations: camera frame (m) and world frame (m), 0.5 mm noise"]
    for c, w in zip(seen, grid, strict=True):
        lines.append(
            f"- {{camera_position: [{c[0]:.5f}, {c[1]:.5f}, {c[2]:.5f}], "
            f"tool_position: [{w[0]:.3f}, {w[1]:.3f}, {w[2]:.3f}]}}"
        )
    (OUT / "observations.yaml.txt").write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT / 'red_cube_cloud.npy'} ({len(keep)} points) and the observations")


if __name__ == "__main__":
    main()
