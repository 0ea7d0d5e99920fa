"""`robobasis experiments` and `robobasis demo`: the thesis's experiments and main job."""

from __future__ import annotations

import argparse

from robobasis.cli import _common


def cmd_experiments(args: argparse.Namespace) -> int:
    from robobasis.thesis import experiments

    registry = _common.registry(args)
    tables = experiments.run_all(registry, args.library, tables=tuple(args.tables))
    if args.json:
        _common.print_json(
            [
                {
                    "title": t.title,
                    "student": t.student,
                    "rows": [
                        {
                            "label": r.label,
                            "goal": r.goal.tolist(),
                            "reached": None if r.reached is None else r.reached.tolist(),
                            "error_mm": r.error_mm,
                            "orientation_error_rad": r.orientation_error_rad,
                            "status": r.status,
                            "reason": r.reason,
                            "thesis": None if r.thesis is None else r.thesis.model_dump(),
                        }
                        for r in t.rows
                    ],
                }
                for t in tables
            ]
        )
    else:
        for table in tables:
            print(experiments.format_table(table) + "\n")
    failed = any(r.status != "succeeded" for t in tables for r in t.rows)
    return 1 if failed else 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: the thesis's system end to end in pybullet, with a report."""
    from robobasis.thesis import main_job

    registry = _common.registry(args)
    run_dir = args.out or main_job.default_run_dir()
    job = main_job.run(registry, run_dir, task=args.task or main_job.TASK_FILE)
    print("\ncamera calibrations, against the camera's true pose:")
    for name, calibration in [
        (job.teacher, job.teacher_calibration),
        *((s.robot, s.calibration) for s in job.students),
    ]:
        print(f"  {name}: {main_job.describe(calibration)}")
    print()
    for student in job.students:
        print(main_job.format_student_table(student) + "\n")
    report = main_job.write_report(job, run_dir)
    print(f"report: {report} (with paths.png and errors.png), {job.seconds:.0f} s")
    if job.replay is not None:
        print(_common.replay_line(job.replay))
    failed = any(g.status != "succeeded" for s in job.students for g in s.goals)
    return 1 if failed else 0
