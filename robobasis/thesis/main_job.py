"""The main job (`make demo`): the thesis's system end to end, in pybullet.

The HP3JC calibrates the Kinect from a marker on its tool, finds the cube in the camera's
images and demonstrates reaching it; the motion is learned as a skill. The UR5 and Baxter,
each in its own simulation at its place in the world, calibrate the camera themselves, find
the cube at new places, and reach it with the learned skill. Errors are measured against the
cube's true position, so they include perception and calibration; the thesis's Tables 5.2
and 5.3 measured the assigned goal against the reached position (its Eq. 5.3), which is what
`robobasis experiments` reproduces. The thesis's ranges are quoted for scale only: the two
are not like for like.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from robobasis import (
    FloatArray,
    Pose,
    Robot,
    RobotRegistry,
    SkillLibrary,
    World,
    WorldObject,
    check_output_folder,
    detect_in_frame,
    hue_range,
    resample,
    se3_from_pose,
    teach,
)
from robobasis.thesis import STUDENTS, TEACHER, li2016
from robobasis.thesis._operator import end_if_stopped
from robobasis.thesis.errors import ThesisRunFailed
from robobasis.thesis.simulation import TOOL_DOWN, CameraCalibration, Cell, calibrate_camera

CUBE = 0.05
"""Side of the cube (m)."""
CUBE_COLOR = "yellow"
"""The thesis's object was red; here Baxter's own meshes are red, so the cube is yellow."""
STANDOFF = 0.05
"""The tool stops this far above the cube's top face (m)."""
DEMO_PLACE = (0.36, 0.0)
"""Where the cube is when the HP3JC demonstrates (x, y on the table, m)."""
NEW_PLACES = [
    (0.36 + dx, dy) for dx, dy in itertools.product((-0.06, 0.0, 0.06), (-0.08, 0.0, 0.08))
]
CLEAR_VIEW = (0.25, 0.30, 0.25)
"""Where a robot holds its tool while the camera looks: beyond the objects as the camera sees
them, so that the arm does not hide them (Baxter's arm at home would)."""
TABLE = WorldObject(
    pose=Pose(position=(0.35, 0.0, -0.01)), shape="box", size=(0.9, 1.0, 0.02), color="white"
)
SKILL = "reach_colored_object"


def cube_at(x: float, y: float) -> WorldObject:
    return WorldObject(
        pose=Pose(position=(x, y, CUBE / 2)), shape="box", size=(CUBE,) * 3, color=CUBE_COLOR
    )


def reach_target(cube_centre: FloatArray) -> FloatArray:
    """Where the tool goes for a cube centred there: above its top face by STANDOFF."""
    return np.asarray(cube_centre + np.array([0.0, 0.0, CUBE / 2 + STANDOFF]))


def describe(calibration: CameraCalibration) -> str:
    """One line on a camera calibration against the truth."""
    rms = calibration.outcome.rms
    residual = "no fit" if rms is None else f"RMS residual {rms * 1e3:.2f} mm"
    return (
        f"{calibration.observations} observations, {residual}; camera within "
        f"{calibration.position_error_mm:.2f} mm and {calibration.rotation_error_deg:.3f} deg of "
        f"the truth ({calibration.outcome.quality})"
    )


class Goal(NamedTuple):
    label: str
    true_target: FloatArray
    found_target: FloatArray | None
    reached: FloatArray | None
    error_mm: float | None
    """Reached against the true target."""
    perception_mm: float | None
    """Found against the true target."""
    status: str
    reason: str
    path: FloatArray | None
    """Executed tool positions (world), for the plots."""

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


def _simulated(registry: RobotRegistry, name: str) -> Robot:
    """The robot on the pybullet executor, connected, and sent home by its home behavior
    (an adapter's override of home is used)."""
    robot = registry.robot(name).reconfigured(executor="pybullet")
    robot.connect()
    _do(registry, robot, "home", None, {}, "go home")
    return robot


def _do(
    registry: RobotRegistry,
    robot: Robot,
    behavior: str,
    world: World | None,
    inputs: dict[str, Any],
    what: str,
) -> Any:
    """Run a behavior as it runs on this robot; ThesisRunFailed says what could not be done."""
    out = end_if_stopped(registry.behaviors.for_robot(behavior, robot).run(robot, world, inputs))
    if out.status != "succeeded":
        raise ThesisRunFailed(f"{robot.name} could not {what}: {out.reason}: {out.message}")
    return out


def _clear_view(registry: RobotRegistry, robot: Robot, world: World) -> None:
    inputs = {"target_position": list(CLEAR_VIEW), "orientation": list(TOOL_DOWN), "path": "joint"}
    _do(registry, robot, "reach", world, inputs, "clear the camera's view")


def _find_cube(cell: Cell, calibration: CameraCalibration) -> FloatArray | None:
    frame = cell.capture()
    found = detect_in_frame(frame, hue_range(CUBE_COLOR), shape="cube", size=CUBE)
    if found.centre is None or len(found.blobs) != 1 or calibration.outcome.camera_pose is None:
        return None
    return np.asarray(se3_from_pose(calibration.outcome.camera_pose).act(found.centre))


def _tool_path(robot: Robot, positions: list[list[float]]) -> FloatArray:
    return np.array([robot.fk_world(q).translation for q in positions])


def _calibrated_cell(
    registry: RobotRegistry, robot: Robot, progress: Callable[[str], None]
) -> tuple[Cell, CameraCalibration]:
    """The robot's cell with the table and the cube at the demonstration place, and the
    camera calibrated by the robot from the marker on its tool."""
    cell = Cell(robot, {"table": TABLE, "cube": cube_at(*DEMO_PLACE)})
    progress(f"[{robot.name}] calibrating the camera from the marker on its tool ...")
    calibration = calibrate_camera(cell, registry.behaviors)
    progress(f"[{robot.name}] {describe(calibration)}")
    return cell, calibration


class _Teaching(NamedTuple):
    calibration: CameraCalibration
    demonstration: FloatArray
    target: FloatArray


def _teach(
    registry: RobotRegistry,
    name: str,
    library: SkillLibrary,
    world: World,
    progress: Callable[[str], None],
) -> _Teaching:
    """The teacher calibrates the camera, finds the cube, demonstrates reaching it, and the
    demonstration is learned as the skill."""
    teacher = _simulated(registry, name)
    try:
        cell, calibration = _calibrated_cell(registry, teacher, progress)
        _clear_view(registry, teacher, world)
        found = _find_cube(cell, calibration)
        if found is None:
            raise ThesisRunFailed(f"the teacher {name} could not find the {CUBE_COLOR} cube")
        target = reach_target(found)
        progress(
            f"[{name}] found the cube; demonstrating the reach to {np.round(target, 4).tolist()} m"
        )
        inputs = {
            "target_position": target.tolist(),
            "orientation": list(TOOL_DOWN),
            "path": "joint",
            "record_trajectory": True,
        }
        demo = _do(registry, teacher, "reach", world, inputs, "demonstrate the reach")
        times, joints = resample(
            np.array(demo.trajectory.times), np.array(demo.trajectory.positions)
        )
        skill, rms = teach(teacher, times, joints, SKILL, source="main job demonstration")
        library.save(skill, replace=True)
        progress(
            f"[{name}] learned '{SKILL}' ({len(times)} samples, {times[-1]:.2f} s, "
            f"reproduction RMS {rms * 1e3:.3f} mm)"
        )
        return _Teaching(calibration, _tool_path(teacher, demo.trajectory.positions), target)
    finally:
        teacher.executor.disconnect()


def _goal(
    registry: RobotRegistry, robot: Robot, world: World, cell: Cell, cal: CameraCalibration, k: int
) -> Goal:
    """Test k: the cube at its new place, found by the camera, reached with the skill."""
    label, (x, y) = f"Test{k + 1}", NEW_PLACES[k]
    _clear_view(registry, robot, world)
    cell.place("cube", cube_at(x, y))
    true_target = reach_target(np.array([x, y, CUBE / 2]))
    found = _find_cube(cell, cal)
    if found is None:
        return Goal(label, true_target, None, None, None, None, "failed", "not found", None)
    target = reach_target(found)
    perception_mm = float(np.linalg.norm(target - true_target) * 1e3)
    inputs = {
        "target_position": target.tolist(),
        "orientation": list(TOOL_DOWN),
        "skill": SKILL,
        "record_trajectory": True,
    }
    out = end_if_stopped(registry.behaviors.for_robot("reach", robot).run(robot, world, inputs))
    if out.status != "succeeded" or out.final_pose is None:
        return Goal(
            label, true_target, target, None, None, perception_mm, out.status, out.reason, None
        )
    reached = np.array(robot.state().tool_in_world.translation)
    path = _tool_path(robot, out.trajectory.positions) if out.trajectory else None
    error_mm = float(np.linalg.norm(reached - true_target) * 1e3)
    return Goal(
        label, true_target, target, reached, error_mm, perception_mm, out.status, out.reason, path
    )


def _student(
    registry: RobotRegistry, name: str, world: World, progress: Callable[[str], None]
) -> StudentRun:
    """The student calibrates the camera itself and reaches the cube at every new place."""
    robot = _simulated(registry, name)
    try:
        cell, calibration = _calibrated_cell(registry, robot, progress)
        goals = []
        for k in range(len(NEW_PLACES)):
            goal = _goal(registry, robot, world, cell, calibration, k)
            goals.append(goal)
            if goal.error_mm is not None:
                x, y = NEW_PLACES[k]
                progress(
                    f"[{name}] {goal.label}: cube at ({x:.3f}, {y:.3f}); reached within "
                    f"{goal.error_mm:.2f} mm of the true target"
                )
        return StudentRun(name, calibration, goals)
    finally:
        robot.executor.disconnect()


def run(
    registry: RobotRegistry,
    run_dir: Path,
    progress: Callable[[str], None] = print,
    *,
    teacher: str = TEACHER,
    students: tuple[str, ...] = STUDENTS,
) -> MainJob:
    """The whole job; skills go to run_dir/skills. The robots and the run folder are checked
    before anything runs or is written."""
    started = time.perf_counter()
    for name in (teacher, *students):
        registry.robot(name)
    check_output_folder(run_dir, "run folder")
    progress(
        f"robobasis main job: {teacher} teaches, {', '.join(students)} learn (pybullet, headless)\n"
    )
    library = SkillLibrary(run_dir / "skills")
    world = World(skill_library=str(library.folder))
    taught = _teach(registry, teacher, library, world, progress)
    runs = [_student(registry, name, world, progress) for name in students]
    return MainJob(
        teacher,
        taught.calibration,
        taught.demonstration,
        taught.target,
        runs,
        time.perf_counter() - started,
    )


def format_student_table(run: StudentRun) -> str:
    """The thesis's Table 5.2 / 5.3 layout: goal and reached side by side (m), error (mm)."""
    number = li2016.STUDENT_TABLES.get(run.robot)
    lines = [
        f"### Find Colored Object, {run.robot} in pybullet (thesis Table {number or '5.2/5.3'})",
        "",
        "| | x_g | x | y_g | y | z_g | z | error (mm) | vs given goal (mm) | perception (mm) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for g in run.goals:
        t = g.true_target
        if g.reached is None:
            lines.append(
                f"| {g.label} | {t[0]:.4f} | - | {t[1]:.4f} | - | {t[2]:.4f} | - "
                f"| {g.status}: {g.reason} | | |"
            )
            continue
        r = g.reached
        lines.append(
            f"| {g.label} | {t[0]:.4f} | {r[0]:.4f} | {t[1]:.4f} | {r[1]:.4f} | {t[2]:.4f} "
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
    ax.set_xticks(
        np.arange(len(NEW_PLACES)) + width / 2, [f"T{k + 1}" for k in range(len(NEW_PLACES))]
    )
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
            *(format_student_table(s) + "\n" for s in job.students),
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
