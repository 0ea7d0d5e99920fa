"""`robobasis teach`: a skill learned from a teacher's joint trajectory."""

from __future__ import annotations

import argparse

import numpy as np

from robobasis.cli import _common
from robobasis.cli._common import CommandError


def cmd_teach(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    from robobasis.core.fileio.messages import describe_validation_error
    from robobasis.core.learning.dmp import DMPParameters
    from robobasis.core.learning.skills import SkillLibrary
    from robobasis.core.learning.teach import densify_waypoints, read_joint_file, resample, teach

    teacher = _common.robot(args)
    library = SkillLibrary(args.library)
    library.check_writable()
    times, joints = read_joint_file(args.joints, teacher.dof, degrees=args.deg)
    if args.waypoints:
        times, joints = densify_waypoints(teacher, joints, args.rate)
    elif times is None:
        if args.duration is None:
            raise CommandError(
                f"{args.joints} has no time column: pass --duration S or --waypoints"
            )
        times = np.linspace(0.0, args.duration, len(joints))
    times, joints = resample(times, joints, args.rate)
    try:
        params = DMPParameters(formulation=args.formulation, n_kernels=args.kernels)
    except ValidationError as exc:
        raise CommandError(describe_validation_error(exc, DMPParameters)) from exc
    skill, rms = teach(
        teacher, times, joints, args.name, parameters=params, source=str(args.joints)
    )
    path = library.save(skill, replace=args.force)
    result = {
        "skill": skill.name,
        "file": str(path),
        "teacher": teacher.name,
        "samples": len(times),
        "duration": float(times[-1]),
        "reproduction_rms_m": rms,
    }
    if args.json:
        _common.print_json(result)
    else:
        print(
            f"taught {skill.name} from {teacher.name}: {len(times)} samples over "
            f"{times[-1]:.2f} s, "
            f"reproduction RMS {rms * 1e3:.4f} mm -> {path}"
        )
    return 0
