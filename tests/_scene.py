"""The main job's cell, as test fixtures: its table, yellow cube and Kinect-like camera, read
from sequences/thesis/main_job.yaml (so that the tests see the scene `make demo` runs)."""

from __future__ import annotations

from robobasis.core.tasks.sequence import load
from robobasis.schemas.scene import Scene

from robobasis.thesis.main_job import TASK_FILE


def _scene() -> Scene:
    scene = load(TASK_FILE).sequence.simulation
    assert scene is not None and scene.camera is not None
    return scene


SCENE = _scene()
CUBE_CENTRE = SCENE.objects["cube"].pose.position
"""Where the cube starts (world, m)."""
