"""The thesis's application (Li 2016), built only on robobasis's public API.

- `main_job`: the system end to end in pybullet (`make demo`, `robobasis demo`), run from its
  task file sequences/thesis/main_job.yaml, and its report.
- `experiments`: the thesis's sections 5.1 and 5.2 (`robobasis experiments`).

It imports from `robobasis` only (a test checks), finds behaviors through the registry (so an
adapter's override is used) and takes robot names as arguments.
"""

TEACHER = "hp3jc"
"""The thesis's teacher (a plugins.toml robot name); `experiments --teacher` changes it."""
STUDENTS = ("ur5", "baxter")
"""The thesis's students; `experiments --students` changes them."""
