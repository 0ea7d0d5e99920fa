"""The thesis's experiments (Li 2016, chapter 5), on the kinematic executor by default.

Section 5.1, Reach and Align: the HP3JC teaches a sequence of poses (Table 5.1's goals) with
its tool facing forward; each move is learned as a skill, and the UR5 reproduces the goal
poses with those skills.

Section 5.2, Find Colored Object: the HP3JC demonstrates one reach (Table 5.2's demo goal);
the UR5 and Baxter replay the skill toward the thesis's own 27 goals each: Table 5.2's for the
UR5 (the demonstrated goal scaled by 0.6, 1.0 and 1.4 per coordinate, teacher's frame), Table
5.3's for Baxter ((10.243, 0, 6.326) dm +- 0.5 dm, Baxter's base frame). Errors are measured
against the assigned goal, as the thesis measured them (its Eq. 5.3), and printed beside the
thesis's own figure for the same row (robobasis.thesis.li2016).

Placements follow the thesis's tables (each robot there had a world of its own: the lab for
the teacher, Gazebo for the students): the UR5 stands where the HP3JC stands (Tables 5.1
and 5.2 give its goals in the teacher's numbers), and Baxter stands so that the demonstrated
goal lies at (10.243, 0, 6.326) dm in its base frame, the centre of Table 5.3's grid.
"Facing forward": the tool's z axis horizontal, pointing away from the teacher's base.

The colored-object demonstration starts facing forward too (at DEMO_START, which the teacher
reaches first): a demonstration from the tool-down home would teach a 90-degree wrist turn
along the way, which the students would have to copy through their wrist singularities.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from robobasis import (
    FloatArray,
    Robot,
    RobotRegistry,
    SkillLibrary,
    World,
    densify_waypoints,
    matrix_to_quaternion_xyzw,
    pose_from_se3,
    rotation_angle,
    teach,
)
from robobasis.thesis import STUDENTS, TEACHER, li2016
from robobasis.thesis._operator import end_if_stopped
from robobasis.thesis.errors import ThesisRunFailed
from robobasis.thesis.li2016 import DECIMETRE

# Table 5.2's demonstration row: the colored-object reach's goal (dm).
TABLE_5_2_DEMO_GOAL_DM = tuple(li2016.tables().table_5_2.rows[0].goal)
DEMO_START = (0.40, 0.0, 0.30)
"""Where the colored-object demonstration starts (m, facing forward)."""
GOAL_IN_BASE = {"baxter": (1.0243, 0.0, 0.6326)}
"""Where a student stands: the demonstrated goal at this point of its base frame (m; Baxter:
the centre of Table 5.3's grid). A student not listed stands where the teacher stands."""


class Row(NamedTuple):
    """One line of a results table (world frame, m; errors in mm and rad)."""

    label: str
    goal: FloatArray
    reached: FloatArray | None
    error_mm: float | None
    orientation_error_rad: float | None
    orientation_error_sum: float | None
    """The thesis's Eq. 5.1: sum over the entries of |R_g - R|."""
    status: str
    reason: str
    thesis: li2016.Row | None = None
    """The thesis's row for the same goal (its reached position and errors, dm)."""


class Table(NamedTuple):
    title: str
    student: str
    rows: list[Row]


def facing_forward(position: FloatArray) -> FloatArray:
    """Tool z horizontal and pointing away from the base, tool x pointing down."""
    heading = math.atan2(position[1], position[0])
    z = np.array([math.cos(heading), math.sin(heading), 0.0])
    x = np.array([0.0, 0.0, -1.0])
    return np.column_stack([x, np.cross(z, x), z])


def student_base(name: str, teacher: Robot, demo_goal: FloatArray) -> pin.SE3:
    """Where a student stands in the experiments (see the module docstring)."""
    if name in GOAL_IN_BASE:
        return pin.SE3(np.eye(3), demo_goal - np.asarray(GOAL_IN_BASE[name]))
    return teacher.world_T_base


def _placed(registry: RobotRegistry, name: str, base: pin.SE3, floor: bool = False) -> Robot:
    """The student robot at the given base pose, connected at home, in a world of its own
    (as in the thesis's Gazebo). Self collision is checked; the floor only when asked: the
    thesis's Table 5.1 and 5.2 goals put the UR5's wrist below its own base where it stands
    (at the teacher's base), so the thesis's kinematics are reproduced without a floor, and a
    test counts the goals that a floor at the UR5's base refuses."""
    robot = registry.robot(name)
    collision = robot.config.collision.model_copy(update={"floor": floor})
    placed = robot.reconfigured(base_pose=pose_from_se3(base), collision=collision)
    placed.connect()
    return placed


MAX_TILT_DEG = 30
"""How far a taught pose may tilt from facing forward when the arm cannot face it exactly."""


def _taught_joints(robot: Robot, position: FloatArray, seed: FloatArray) -> FloatArray:
    """The teacher's joints at position, facing forward as closely as the arm allows: the
    tool is tilted up or down by 0, 1, 2, ... degrees until the pose is reachable (a few of
    Table 5.1's poses lie just beyond the corrected model's reach facing exactly forward)."""
    forward = facing_forward(position)
    for degrees in range(MAX_TILT_DEG + 1):
        for sign in (1, -1) if degrees else (1,):
            tilted = forward @ pin.exp3(np.array([0.0, sign * math.radians(degrees), 0.0]))
            result = robot.ik.solve_pose(
                robot.to_base(pin.SE3(tilted, position)), seed, posture=seed
            )
            if result.success:
                return np.asarray(result.joints)
    raise ThesisRunFailed(f"{robot.name} cannot take a forward-facing pose at {position}")


def _row(
    thesis: li2016.Row, goal: FloatArray, goal_R: FloatArray, robot: Robot, outcome: object
) -> Row:
    """Our result for the thesis's row: errors against the assigned goal, as the thesis
    measured them (Eq. 5.1 and 5.3)."""
    status, reason = outcome.status, outcome.reason  # type: ignore[attr-defined]
    if status != "succeeded":
        return Row(thesis.label, goal, None, None, None, None, status, reason, thesis)
    reached = robot.state().tool_in_world
    return Row(
        thesis.label,
        goal,
        reached.translation.copy(),
        float(np.linalg.norm(reached.translation - goal) * 1e3),
        rotation_angle(reached.rotation, goal_R),
        float(np.abs(goal_R - reached.rotation).sum()),
        status,
        reason,
        thesis,
    )


def reach_and_align(
    registry: RobotRegistry,
    library: SkillLibrary,
    student: str = STUDENTS[0],
    teacher_name: str = TEACHER,
) -> Table:
    """Section 5.1: taught poses, one skill per move, reproduced by the student."""
    teacher = registry.robot(teacher_name)
    teacher.executor.disconnect()
    teacher.connect()
    waypoints = [teacher.home]
    thesis_rows = li2016.tables().table_5_1.rows
    for row in thesis_rows:
        waypoints.append(_taught_joints(teacher, np.array(row.goal) * DECIMETRE, waypoints[-1]))
    taught = [teacher.fk_world(q) for q in waypoints[1:]]
    for k in range(len(taught)):  # each pendant move is one movement primitive
        times, joints = densify_waypoints(teacher, np.array([waypoints[k], waypoints[k + 1]]))
        skill, _ = teach(
            teacher, times, joints, f"reach_align_step{k + 1}", source="thesis Table 5.1"
        )
        library.save(skill, replace=True)
    robot = _placed(registry, student, student_base(student, teacher, taught[-1].translation))
    world = World(skill_library=str(library.folder))
    rows = []
    reach = registry.behaviors.for_robot("reach", robot)
    for k, pose in enumerate(taught):  # the student reproduces the taught poses
        outcome = reach.run(
            robot,
            world,
            {
                "target_position": pose.translation.tolist(),
                "orientation": matrix_to_quaternion_xyzw(pose.rotation).tolist(),
                "skill": f"reach_align_step{k + 1}",
            },
        )
        end_if_stopped(outcome)
        rows.append(_row(thesis_rows[k], pose.translation.copy(), pose.rotation, robot, outcome))
    return Table("Reach and Align (thesis Table 5.1)", student, rows)


def find_colored_object(
    registry: RobotRegistry,
    library: SkillLibrary,
    students: tuple[str, ...] = STUDENTS,
    teacher_name: str = TEACHER,
) -> list[Table]:
    """Section 5.2: one demonstrated reach, replayed to the thesis's 27 goals of each
    student (Table 5.2 for the UR5, 5.3 for Baxter)."""
    teacher = registry.robot(teacher_name)
    teacher.executor.disconnect()
    teacher.connect()
    demo_goal = np.array(TABLE_5_2_DEMO_GOAL_DM) * DECIMETRE
    start_q = _taught_joints(teacher, np.array(DEMO_START), teacher.home)
    goal_q = _taught_joints(teacher, demo_goal, start_q)
    times, joints = densify_waypoints(teacher, np.array([start_q, goal_q]))
    skill, _ = teach(teacher, times, joints, "reach_colored_object", source="thesis Table 5.2 demo")
    library.save(skill, replace=True)
    world = World(skill_library=str(library.folder))
    tables = []
    for name in students:
        base = student_base(name, teacher, demo_goal)
        robot = _placed(registry, name, base)
        # another student than the thesis's gets Table 5.2's goals, in the teacher's frame
        number = li2016.STUDENT_TABLES.get(name, "5.2")
        thesis = li2016.result_table(number)
        in_base = number == "5.3"  # Table 5.3's goals are in Baxter's base frame
        rows = []
        home = registry.behaviors.for_robot("home", robot)
        reach = registry.behaviors.for_robot("reach", robot)
        for thesis_row in thesis.tests:
            given = np.array(thesis_row.goal) * DECIMETRE
            goal = base.act(given) if in_base else given
            end_if_stopped(home.run(robot, world, {}))
            R = facing_forward(goal)
            outcome = reach.run(
                robot,
                world,
                {
                    "target_position": goal.tolist(),
                    "orientation": matrix_to_quaternion_xyzw(R).tolist(),
                    "skill": "reach_colored_object",
                },
            )
            end_if_stopped(outcome)
            rows.append(_row(thesis_row, goal, R, robot, outcome))
        frame = f"{name}'s base frame" if in_base else "the teacher's frame"
        tables.append(
            Table(
                f"Find Colored Object, {name} (thesis Table {number}; its goals, in {frame})",
                name,
                rows,
            )
        )
    return tables


def format_table(table: Table) -> str:
    """Markdown in the thesis's layout (goal and reached coordinates side by side, m), our
    error against the assigned goal (what the thesis measured) beside the thesis's own
    figure for the same row, in its unit (dm) and in mm."""
    lines = [
        f"### {table.title}",
        "",
        "| | x_g | x | y_g | y | z_g | z | error (mm) | thesis (dm) | thesis (mm) "
        "| ori error (rad) | sum abs(R_g - R) | thesis sum |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.rows:
        t = r.thesis
        quoted = "| | |" if t is None else f"| {t.error:.4f} | {t.error_mm:.1f} |"
        thesis_sum = "" if t is None or t.orientation_error is None else f"{t.orientation_error:g}"
        if r.reached is None:
            lines.append(
                f"| {r.label} | {r.goal[0]:.4f} | - | {r.goal[1]:.4f} | - | {r.goal[2]:.4f} | - "
                f"| {r.status}: {r.reason} {quoted} | | | {thesis_sum} |"
            )
            continue
        lines.append(
            f"| {r.label} | {r.goal[0]:.4f} | {r.reached[0]:.4f} | {r.goal[1]:.4f} "
            f"| {r.reached[1]:.4f} | {r.goal[2]:.4f} | {r.reached[2]:.4f} | {r.error_mm:.2e} "
            f"{quoted} {r.orientation_error_rad:.1e} | {r.orientation_error_sum:.1e} "
            f"| {thesis_sum} |"
        )
    errors = [r.error_mm for r in table.rows if r.error_mm is not None]
    angles = [r.orientation_error_rad for r in table.rows if r.orientation_error_rad is not None]
    theirs = [r.thesis.error_mm for r in table.rows if r.thesis is not None]
    if errors:
        lines += [
            "",
            f"{len(errors)}/{len(table.rows)} goals reached; largest error {max(errors):.2e} mm, "
            f"{max(angles):.1e} rad"
            + (f" (the thesis: {min(theirs):.0f}-{max(theirs):.0f} mm)." if theirs else "."),
        ]
    return "\n".join(lines)


def run_all(
    registry: RobotRegistry,
    library_folder: Path,
    *,
    teacher: str = TEACHER,
    students: tuple[str, ...] = STUDENTS,
) -> list[Table]:
    """Both experiments; the skills they learn go to library_folder. The robots and the
    folder are checked before anything runs."""
    for name in (teacher, *students):
        registry.robot(name)
    library = SkillLibrary(library_folder)
    library.check_writable()
    return [
        reach_and_align(registry, library, students[0], teacher),
        *find_colored_object(registry, library, students, teacher),
    ]
