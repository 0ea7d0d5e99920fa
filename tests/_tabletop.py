"""The tabletop the perception tests render: a white 1.2 m table whose top is z = 0, seen by a
Kinect 1.4 m in front of it and 1 m up."""

from __future__ import annotations

import numpy as np
from robobasis.core.perception.camera import look_at
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

TABLE = WorldObject(
    pose=Pose(position=(0.5, 0.0, -0.01)), shape="box", size=(1.2, 1.2, 0.02), color="white"
)
CAMERA = look_at(np.array([1.4, 0.0, 1.0]), np.array([0.45, 0.0, 0.0]))
