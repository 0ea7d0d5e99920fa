"""The thesis's application (Li 2016), built only on robobasis's public API.

- `main_job`: the system end to end in pybullet (`make demo`, `robobasis demo`).
- `experiments`: the thesis's sections 5.1 and 5.2 (`robobasis experiments`).
- `simulation`: the simulated cell (table, cube, Kinect-like camera, tool marker).

It imports from `robobasis` only (a test checks), finds behaviors through the registry (so an
adapter's override is used) and takes robot names as arguments.
"""

TEACHER = "hp3jc"
"""The thesis's teacher (a plugins.toml robot name); `--teacher` changes it."""
STUDENTS = ("ur5", "baxter")
"""The thesis's students; `--students` changes them."""
