"""The main job (`make demo`): the thesis's system end to end in pybullet, from its task file.

`sequences/thesis/main_job.yaml` says what happens (the HP3JC calibrates the camera, finds
the cube and demonstrates reaching it; the motion is learned as a skill; the UR5 and Baxter
calibrate the camera themselves and reach the cube at nine new places with the skill), and
the task runner does it. What is left here reads the run's outcomes by their step ids and
reports them. Errors are measured against the cube's true place (where place_object put it),
so they include perception and calibration; beside them is the error against the goal the
robot was given (the found cube), which is what the thesis's Tables 5.2 and 5.3 measured
(its Eq. 5.3) and what `robobasis experiments` reproduces on the thesis's own goals.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from datetime import datetime
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from robobasis import (
    BehaviorOutcome,
    ConfigError,
    FloatArray,
    LoadedSequence,
    Recording,
    Robot,
    RobotRegistry,
    StepRecord,
    check_output_folder,
    load_sequence,
    look_at,
    rotation_angle,
    run_sequence,
    se3_from_pose,
    write_replay,
)
from robobasis.schemas.calibrate import CalibrateOutcome
from robobasis.thesis import li2016
from robobasis.thesis._operator import finished
from robobasis.thesis.errors import ThesisRunFailed

TASK_FILE = Path(str(resources.files("robobasis.sequences") / "thesis" / "main_job.yaml"))
"""The main job's task file as shipped (sequences/thesis/main_job.yaml)."""


class CameraCalibration(NamedTuple):
    """A robot's calibration of the camera, against the camera's true pose."""

    outcome: CalibrateOutcome
    position_error_mm: float
    """Recovered camera position against the truth."""
    rotation_error_deg: float
    observations: int


class Goal(NamedTuple):
    label: str
    true_target: FloatArray
    """Where the tool should go for the cube where it really is (world, m)."""
    found_target: FloatArray | None
    """Where the tool was sent: the same point for the cube where the camera saw it."""
    reached: FloatArray | None
    error_mm: float | None
    """Reached against the true target."""
    perception_mm: float | None
    """Found against the true target."""
    status: str
    reason: str
    path: FloatArray | None
    """Executed tool positions (world), for the plots."""
    replay_time: float | None = None
    """When the reach begins in the replay (s)."""

    @property
    def goal_error_mm(self) -> float | None:
        """Reached against the goal the robot was given (the found target): what the
        thesis's Tables 5.2 and 5.3 measured (its Eq. 5.3), perception left out."""
        if self.reached is None or self.found_target is None:
            return None
        return float(np.linalg.norm(self.reached - self.found_target) * 1e3)


class StudentRun(NamedTuple):
    robot: str
    calibration: CameraCalibration
    goals: list[Goal]


class MainJob(NamedTuple):
    teacher: str
    teacher_calibration: CameraCalibration
    demonstration: FloatArray
    """The teacher's tool path (world) while demonstrating."""
    demo_target: FloatArray
    students: list[StudentRun]
    seconds: float
    replay: Path | None = None
    """The run's 3-D replay (replay.html in the run folder)."""


class _Outcomes:
    """The run's last outcome per step id, with the tool paths of recorded motions."""

    def __init__(self, loaded: LoadedSequence) -> None:
        self.loaded = loaded
        self.by_id: dict[str, dict[str, Any]] = {}
        self.paths: dict[str, FloatArray] = {}
        self.robot_of: dict[str, str] = {}

    def keep(self, record: StepRecord, outcome: BehaviorOutcome, robot: Robot) -> None:
        if record.id is None:
            return
        self.by_id[record.id] = outcome.model_dump(mode="json", exclude={"trajectory"})
        self.robot_of[record.id] = record.robot
        trajectory = getattr(outcome, "trajectory", None)
        if trajectory is not None:  # the robot where the file stands it
            self.paths[record.id] = np.array(
                [robot.fk_world(q).translation for q in trajectory.positions]
            )

    def get(self, step_id: str) -> dict[str, Any]:
        if step_id not in self.by_id:
            raise ThesisRunFailed(
                f"{self.loaded.path}: no outcome of a step '{step_id}': the report reads the "
                "steps by their ids (see the file's header)"
            )
        return self.by_id[step_id]


def run(
    registry: RobotRegistry,
    run_dir: Path,
    progress: Callable[[str], None] = print,
    *,
    task: Path = TASK_FILE,
) -> MainJob:
    """The whole job from its task file; skills go to run_dir/skills. The file is validated
    and the run folder checked before anything moves or is written; an operator's stop
    (Ctrl-C) ends it as KeyboardInterrupt."""
    started = time.perf_counter()
    check_output_folder(run_dir, "run folder")
    loaded = load_sequence(task)
    check_report_steps(loaded)
    outcomes = _Outcomes(loaded)
    progress(f"robobasis main job: {task.name} (pybullet, headless)\n")
    recording = Recording()
    try:
        result = run_sequence(
            task,
            registry,
            skill_library=run_dir / "skills",
            progress=progress,
            on_outcome=outcomes.keep,
            observer=recording,
        )
    finally:  # a run that stops early still shows how far it got
        replay = run_dir / "replay.html"
        if recording.robots:
            run_dir.mkdir(parents=True, exist_ok=True)
            write_replay(recording, replay, f"robobasis main job: {task.name}")
    finished(result, "the main job")
    job = _job(loaded, outcomes, time.perf_counter() - started)
    return _with_replay_times(job, recording, replay)


def _with_replay_times(job: MainJob, recording: Recording, replay: Path) -> MainJob:
    """The job with its replay, and each goal with the time its reach begins there."""
    students = []
    for student in job.students:
        goals = []
        for k, goal in enumerate(student.goals, start=1):
            step = recording.step_at(f"test_{student.robot}_{k}")
            goals.append(goal._replace(replay_time=None if step is None else step.start))
        students.append(student._replace(goals=goals))
    return job._replace(students=students, replay=replay)


REPORT_STEPS = ("demonstration", "skill")
"""Step ids the report reads besides calibration_ROBOT and place/found/test_ROBOT_K."""


def check_report_steps(loaded: LoadedSequence) -> None:
    """The file has what the report reads (ConfigError before anything runs, naming what
    is missing): a simulation camera, the demonstration and skill steps, and for every
    calibration_ROBOT of a student its tests, each with place, found and test steps."""
    ids = [s.id for s in loaded.sequence.steps if s.id]
    missing = [i for i in REPORT_STEPS if i not in ids]
    for robot in (i.removeprefix("calibration_") for i in ids if i.startswith("calibration_")):
        tests = [i for i in ids if i.startswith(f"test_{robot}_")]
        for k in range(1, len(tests) + 1):
            missing += [
                f"{kind}_{robot}_{k}"
                for kind in ("place", "found", "test")
                if f"{kind}_{robot}_{k}" not in ids
            ]
    if not any(i.startswith("calibration_") for i in ids):
        missing.append("calibration_ROBOT")
    problems = [f"step '{i}'" for i in missing]
    simulation = loaded.sequence.simulation
    if simulation is None or simulation.camera is None:
        problems.insert(0, "a simulation: camera")
    if problems:
        raise ConfigError(
            f"{loaded.path}: the main job's report reads steps by their ids, and this file "
            f"lacks {', '.join(problems)} (sequences/thesis/main_job.yaml's header lists them)"
        )


def _calibration(outcomes: _Outcomes, robot: str, truth: Any) -> CameraCalibration:
    outcome = CalibrateOutcome.model_validate(outcomes.get(f"calibration_{robot}"))
    if outcome.camera_pose is None:
        return CameraCalibration(outcome, math.inf, math.inf, len(outcome.observations))
    estimate = se3_from_pose(outcome.camera_pose)
    return CameraCalibration(
        outcome,
        float(np.linalg.norm(estimate.translation - truth.translation) * 1e3),
        math.degrees(rotation_angle(estimate.rotation, truth.rotation)),
        len(outcome.observations),
    )


def _offset(loaded: LoadedSequence, step_id: str) -> FloatArray:
    """The target_offset the step's input adds to the found cube (world, m)."""
    step = next(s for s in loaded.sequence.steps if s.id == step_id)
    return np.asarray(step.input.get("target_offset", (0.0, 0.0, 0.0)), dtype=float)


def _goal(outcomes: _Outcomes, robot: str, k: int) -> Goal:
    """Test k of a student: the cube's true place, where it was seen, where the tool went."""
    offset = _offset(outcomes.loaded, f"test_{robot}_{k}")
    placed = outcomes.get(f"place_{robot}_{k}")
    true_target = np.asarray(placed["pose"]["position"], dtype=float) + offset
    found = outcomes.get(f"found_{robot}_{k}")
    test = outcomes.get(f"test_{robot}_{k}")
    label = f"Test{k}"
    if found["status"] != "succeeded" or found["position_world"] is None:
        why = f"not found ({found['reason']})"
        return Goal(label, true_target, None, None, None, None, "failed", why, None)
    target = np.asarray(found["position_world"], dtype=float) + offset
    perception_mm = float(np.linalg.norm(target - true_target) * 1e3)
    if test["status"] != "succeeded" or test["final_pose"] is None:
        return Goal(
            label, true_target, target, None, None, perception_mm, test["status"],
            test["reason"], None,
        )  # fmt: skip
    reached = np.asarray(test["final_pose"]["position"], dtype=float)
    error_mm = float(np.linalg.norm(reached - true_target) * 1e3)
    return Goal(
        label, true_target, target, reached, error_mm, perception_mm, test["status"],
        test["reason"], outcomes.paths.get(f"test_{robot}_{k}"),
    )  # fmt: skip


def _job(loaded: LoadedSequence, outcomes: _Outcomes, seconds: float) -> MainJob:
    """The run's outcomes as the report's tables: the teacher is the robot of the `skill`
    step, the students every other robot with a calibration_ROBOT step, in file order."""
    camera = loaded.sequence.simulation.camera if loaded.sequence.simulation else None
    if camera is None:
        raise ThesisRunFailed(f"{loaded.path}: the main job needs a simulation: camera")
    truth = look_at(np.array(camera.eye), np.array(camera.target))
    outcomes.get("skill")
    teacher = outcomes.robot_of["skill"]
    students = [
        outcomes.robot_of[s.id]
        for s in loaded.sequence.steps
        if s.id and s.id.startswith("calibration_") and outcomes.robot_of.get(s.id) != teacher
    ]
    runs = []
    for name in students:
        count = sum(1 for s in loaded.sequence.steps if s.id and s.id.startswith(f"test_{name}_"))
        goals = [_goal(outcomes, name, k) for k in range(1, count + 1)]
        runs.append(StudentRun(name, _calibration(outcomes, name, truth), goals))
    demonstration = outcomes.get("demonstration")
    return MainJob(
        teacher,
        _calibration(outcomes, teacher, truth),
        outcomes.paths["demonstration"],
        np.asarray(demonstration["final_pose"]["position"], dtype=float),
        runs,
        seconds,
    )


def describe(calibration: CameraCalibration) -> str:
    """One line on a camera calibration against the truth."""
    rms = calibration.outcome.rms
    residual = "no fit" if rms is None else f"RMS residual {rms * 1e3:.2f} mm"
    return (
        f"{calibration.observations} observations, {residual}; camera within "
        f"{calibration.position_error_mm:.2f} mm and {calibration.rotation_error_deg:.3f} deg of "
        f"the truth ({calibration.outcome.quality})"
    )


def format_student_table(run: StudentRun, replay: str | None = None) -> str:
    """The thesis's Table 5.2 / 5.3 layout: goal and reached side by side (m), error (mm).
    replay: the replay file's name, to link each goal to its reach there (markdown)."""
    number = li2016.STUDENT_TABLES.get(run.robot)
    lines = [
        f"### Find Colored Object, {run.robot} in pybullet (thesis Table {number or '5.2/5.3'})",
        "",
        "| | x_g | x | y_g | y | z_g | z | error (mm) | vs given goal (mm) | perception (mm) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for g in run.goals:
        t = g.true_target
        label = g.label
        if replay is not None and g.replay_time is not None:
            label = f"[{g.label}]({replay}#t={g.replay_time:.3f})"
        if g.reached is None:
            lines.append(
                f"| {label} | {t[0]:.4f} | - | {t[1]:.4f} | - | {t[2]:.4f} | - "
                f"| {g.status}: {g.reason} | | |"
            )
            continue
        r = g.reached
        lines.append(
            f"| {label} | {t[0]:.4f} | {r[0]:.4f} | {t[1]:.4f} | {r[1]:.4f} | {t[2]:.4f} "
            f"| {r[2]:.4f} | {g.error_mm:.2f} | {g.goal_error_mm:.2g} | {g.perception_mm:.2f} |"
        )
    errors = [g.error_mm for g in run.goals if g.error_mm is not None]
    thesis = None if number is None else li2016.quoted_range_mm(li2016.result_table(number))
    if errors:
        lines += [
            "",
            f"{len(errors)}/{len(run.goals)} reached; error median {np.median(errors):.2f} mm, "
            f"largest {max(errors):.2f} mm, against the true cube, perception and calibration "
            f"included; against the given goal (the thesis's measure) largest "
            f"{max(g.goal_error_mm or 0.0 for g in run.goals):.2g} mm"
            + (
                f" (the thesis: {thesis} mm against its assigned goals, without perception)."
                if thesis
                else "."
            ),
        ]
    return "\n".join(lines)


def write_report(job: MainJob, run_dir: Path) -> Path:
    """report.md and PNG plots in run_dir."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, (i, j, label) in zip(axes, ((0, 1, "y"), (0, 2, "z")), strict=True):
        ax.plot(
            job.demonstration[:, i],
            job.demonstration[:, j],
            "k-",
            lw=2.5,
            label=f"{job.teacher} demonstration",
        )
        styles = (("tab:blue", "-"), ("tab:orange", "--"))  # dashed: the paths coincide
        for student, (color, style) in zip(job.students, styles, strict=True):
            paths = [g.path for g in student.goals if g.path is not None]
            for n, tool_path in enumerate(paths):
                ax.plot(
                    tool_path[:, i],
                    tool_path[:, j],
                    color=color,
                    ls=style,
                    lw=1.0,
                    label=f"{student.robot} with the skill" if n == 0 else None,
                )
        ax.set_xlabel("x (m, world)")
        ax.set_ylabel(f"{label} (m, world)")
        ax.axis("equal")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle("Demonstrated and transferred tool paths")
    fig.tight_layout()
    fig.savefig(run_dir / "paths.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.4
    for n, student in enumerate(job.students):
        errors = [g.error_mm if g.error_mm is not None else np.nan for g in student.goals]
        ax.bar(np.arange(len(errors)) + n * width, errors, width, label=student.robot)
    tests = max((len(s.goals) for s in job.students), default=0)
    ax.set_xticks(np.arange(tests) + width / 2, [f"T{k + 1}" for k in range(tests)])
    ax.set_ylabel("final error against the true target (mm)")
    ax.set_title("Errors per goal (perception + calibration + motion)")
    ax.legend()
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(run_dir / "errors.png", dpi=110)
    plt.close(fig)
    cal_lines = [
        "| robot | observations | RMS residual (mm) | camera position error (mm) "
        "| rotation error (deg) | quality |",
        "|---|---|---|---|---|---|",
    ]
    for name, cal in [
        (job.teacher, job.teacher_calibration),
        *((s.robot, s.calibration) for s in job.students),
    ]:
        rms = "-" if cal.outcome.rms is None else f"{cal.outcome.rms * 1e3:.2f}"
        cal_lines.append(
            f"| {name} | {cal.observations} | {rms} | {cal.position_error_mm:.2f} "
            f"| {cal.rotation_error_deg:.3f} | {cal.outcome.quality} |"
        )
    replay_file = job.replay if job.replay is not None and job.replay.is_file() else None
    replay = None if replay_file is None else replay_file.name
    replay_lines = []
    if replay_file is not None:
        size = replay_file.stat().st_size / 1e6
        replay_lines = [
            "## Replay",
            "",
            f"[{replay}]({replay}) ({size:.1f} MB, opens offline in a browser): every robot at "
            "its place, the table, the cube and the camera's field of view, the run as an "
            "animation (Open Controls, Animations: play, pause, time, timeScale), commanded and "
            "executed tool paths, each step's target. A test's label above opens it at that "
            "reach.",
            "",
        ]
    text = "\n".join(
        [
            f"# robobasis main job: skill transfer {job.teacher} -> "
            f"{', '.join(s.robot for s in job.students)} (pybullet)",
            "",
            f"Run {run_dir.name}, {job.seconds:.0f} s. Kinematic and physics models: the same "
            "URDFs (Pinocchio, pybullet DIRECT); camera: 640 x 480 Kinect-like, TinyRenderer, "
            "depth noise on.",
            "",
            "## Camera calibration (marker on the tool, SVD fit), against the camera's true pose",
            "",
            *cal_lines,
            "",
            *(format_student_table(s, replay) + "\n" for s in job.students),
            *replay_lines,
            "## Plots",
            "",
            "![paths](paths.png)",
            "",
            "![errors](errors.png)",
            "",
        ]
    )
    path = run_dir / "report.md"
    path.write_text(text)
    return path


def default_run_dir(root: Path = Path("runs")) -> Path:
    return root / datetime.now().strftime("%Y%m%d-%H%M%S")


__all__ = ["MainJob", "default_run_dir", "format_student_table", "run", "write_report"]
