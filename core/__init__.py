"""robobasis.core: the robot-independent machinery, one sub-package per concept.

Layers, lowest first (each may import only those below it; `make test` checks this with
import-linter, contracts in pyproject.toml):

- `errors`: the root of the error hierarchy (RobobasisError) and the cross-cutting errors.
- `fileio`: files on disk: atomic writes, readable messages for pydantic validation errors.
- `kinematics`: frames, the Pinocchio model, IK, DH -> URDF, robot data, rigid fits.
- `execution` | `perception` (independent of each other): executors, trajectories and the
  pybullet world | the RGB-D camera, color detection, scene objects.
- `framework`: adapters and their checks, hook specifications, plugin loading, configured
  robots and the registry, the Behavior base class.
- `learning`: DMPs, skills and the motion library, teaching, transfer.
- `tasks`: task files (sequences), their validation and runner, sweeps (local and Ray),
  JSON Schema export.

core never imports robobasis.behaviors, robobasis.adapters, robobasis.benchmarks, the thesis
application or the CLI: it finds behaviors and robots through the plugin registries.
"""
