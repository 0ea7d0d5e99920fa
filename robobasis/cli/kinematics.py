"""`robobasis fk` and `robobasis ik`: a robot's tool pose, and the joints for a pose."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np
from pydantic import TypeAdapter, ValidationError

from robobasis.cli import _common
from robobasis.cli._common import CommandError
from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw, se3
from robobasis.schemas._types import UnitQuaternionXYZW


def _pose_json(pose: Any) -> dict[str, Any]:
    return {
        "position": [float(v) for v in pose.translation],
        "quaternion_xyzw": [float(v) for v in matrix_to_quaternion_xyzw(pose.rotation)],
        "rotation": [[float(v) for v in row] for row in pose.rotation],
    }


def cmd_fk(args: argparse.Namespace) -> int:
    robot = _common.robot(args)
    q = np.radians(args.joints) if args.deg else np.asarray(args.joints, dtype=float)
    q = robot.model.joint_vector(q)
    violations = robot.model.limit_violations(q)
    pose = robot.model.fk(q)
    out = _pose_json(pose)
    if args.json:
        _common.print_json({**out, "within_limits": not violations})
        return 0
    x, y, z = out["position"]
    qx, qy, qz, qw = out["quaternion_xyzw"]
    print(f"{robot.name} tool {robot.model.tool_frame} in {robot.model.base_frame}:")
    print(f"  position        {x:+.6f} {y:+.6f} {z:+.6f} m")
    print(f"  quaternion_xyzw {qx:+.6f} {qy:+.6f} {qz:+.6f} {qw:+.6f}")
    if violations:
        print(f"  note: outside the joint limits: {'; '.join(violations)}")
    return 0


def cmd_ik(args: argparse.Namespace) -> int:
    robot = _common.robot(args)
    seed = None if args.seed is None else robot.model.joint_vector(args.seed)
    if args.quaternion_xyzw is None:
        result = robot.ik.solve_position(args.position, seed)
    else:
        try:
            TypeAdapter(UnitQuaternionXYZW).validate_python(args.quaternion_xyzw)
            target = se3(args.position, args.quaternion_xyzw)
        except ValidationError as exc:  # the rule task files follow: refused, not normalised
            detail = exc.errors(include_url=False)[0]["msg"].removeprefix("Value error, ")
            raise CommandError(f"--quaternion-xyzw: {detail}") from exc
        except ValueError as exc:
            raise CommandError(f"--quaternion-xyzw: {exc}") from exc
        result = robot.ik.solve_pose(target, seed)
    out = {
        "success": result.success,
        "joints": [float(v) for v in result.joints],
        "position_error": float(result.position_error),
        "rotation_error": float(result.rotation_error),
        "iterations": result.iterations,
        "restarts": result.restarts,
        "reason": result.reason,
    }
    if args.json:
        _common.print_json(out)
    else:
        status = "solved" if result.success else "FAILED"
        print(f"{robot.name}: {status} ({result.reason})")
        for name, value in zip(robot.model.joint_names, result.joints, strict=True):
            print(f"  {name:<20} {value:+.6f} rad  {math.degrees(value):+9.3f} deg")
        print(
            f"  position error {result.position_error * 1e3:.6f} mm, "
            f"rotation error {result.rotation_error:.3e} rad"
        )
    return 0 if result.success else 1
