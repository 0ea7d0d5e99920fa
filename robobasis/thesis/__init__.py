"""The thesis's application (Li 2016), built only on robobasis's public API.

- `main_job`: the system end to end in pybullet (`make demo`, `robobasis demo`), run from its
  task file sequences/thesis/main_job.yaml, and its report.
- `experiments`: the thesis's sections 5.1 and 5.2 (`robobasis experiments`).

- `task_files`: writes the experiments' task files from the thesis's tables.

It imports from `robobasis` only (a test checks), and runs its task files through the task
runner, which finds behaviors through the registry (so an adapter's override is used).
"""
