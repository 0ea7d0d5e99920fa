"""The thesis's experiments (Li 2016, chapter 5), on the kinematic executor by default.

Section 5.1, Reach and Align: the HP3JC teaches a sequence of poses (Table 5.1's goals) with
its tool facing forward; each move is learned as a skill, and the UR5 reproduces the goal
poses with those skills.

Section 5.2, Find Colored Object: the HP3JC demonstrates one reach (Table 5.2's demo goal);
the UR5 and Baxter replay the skill toward a 3 x 3 x 3 grid of new goals, +-20 % of the
reach length around the demonstrated goal.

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

import itertools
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
from robobasis.thesis import STUDENTS, TEACHER
from robobasis.thesis._operator import end_if_stopped
from robobasis.thesis.errors import ThesisRunFailed

DECIMETRE = 0.1
# Table 5.1: the goals the HP3JC was taught (x_g, y_g, z_g in dm).
TABLE_5_1_GOALS_DM = (
    (0.568, 5.249, 1.4115),
    (4.301, 4.371, 1.331),
    (6.652, 0.164, 1.304),
    (5.170, -3.739, 1.334),
    (1.397, -5.264, 1.435),
    (1.384, -3.804, 5.216),
    (3.773, -2.953, 5.24),
    (5.190, 0.036, 5.255),
    (3.521, 3.183, 5.206),
    (1.519, 3.788, 5.162),
)
# Table 5.2: the demonstrated colored-object reach's goal (dm).
TABLE_5_2_DEMO_GOAL_DM = (6.437, -0.187, 1.709)
DEMO_START = (0.40, 0.0, 0.30)
"""Where the colored-object demonstration starts (m, facing forward)."""
GOAL_IN_BASE = {"baxter": (1.0243, 0.0, 0.6326)}
"""Where a student stands: the demonstrated goal at this point of its base frame (m; Baxter:
the centre of Table 5.3's grid). A student not listed stands where the teacher stands."""
THESIS_TABLE = {"ur5": "5.2", "baxter": "5.3"}
"""The thesis's table for each of its students."""
GRID_FRACTION = 0.2
"""New goals lie +- this fraction of the demonstrated reach length from its goal."""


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


def _row(label: str, goal: FloatArray, goal_R: FloatArray, robot: Robot, outcome: object) -> Row:
    status, reason = outcome.status, outcome.reason  # type: ignore[attr-defined]
    if status != "succeeded":
        return Row(label, goal, None, None, None, None, status, reason)
    reached = robot.state().tool_in_world
    return Row(
        label,
        goal,
        reached.translation.copy(),
        float(np.linalg.norm(reached.translation - goal) * 1e3),
        rotation_angle(reached.rotation, goal_R),
        float(np.abs(goal_R - reached.rotation).sum()),
        status,
        reason,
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
    for goal in TABLE_5_1_GOALS_DM:
        waypoints.append(_taught_joints(teacher, np.array(goal) * DECIMETRE, waypoints[-1]))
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
        rows.append(_row(f"step{k + 1}", pose.translation.copy(), pose.rotation, robot, outcome))
    return Table("Reach and Align (thesis Table 5.1)", student, rows)


def find_colored_object(
    registry: RobotRegistry,
    library: SkillLibrary,
    students: tuple[str, ...] = STUDENTS,
    teacher_name: str = TEACHER,
) -> list[Table]:
    """Section 5.2: one demonstrated reach, replayed to a 3 x 3 x 3 grid of goals."""
    teacher = registry.robot(teacher_name)
    teacher.executor.disconnect()
    teacher.connect()
    demo_goal = np.array(TABLE_5_2_DEMO_GOAL_DM) * DECIMETRE
    start_q = _taught_joints(teacher, np.array(DEMO_START), teacher.home)
    goal_q = _taught_joints(teacher, demo_goal, start_q)
    times, joints = densify_waypoints(teacher, np.array([start_q, goal_q]))
    skill, _ = teach(teacher, times, joints, "reach_colored_object", source="thesis Table 5.2 demo")
    library.save(skill, replace=True)
    reach_length = float(np.linalg.norm(demo_goal - teacher.fk_world(start_q).translation))
    offsets = (-GRID_FRACTION * reach_length, 0.0, GRID_FRACTION * reach_length)
    grid = [demo_goal + np.array(o) for o in itertools.product(offsets, repeat=3)]
    world = World(skill_library=str(library.folder))
    tables = []
    for name in students:
        robot = _placed(registry, name, student_base(name, teacher, demo_goal))
        rows = []
        home = registry.behaviors.for_robot("home", robot)
        reach = registry.behaviors.for_robot("reach", robot)
        for k, goal in enumerate(grid):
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
            rows.append(_row(f"Test{k + 1}", goal, R, robot, outcome))
        tables.append(
            Table(
                f"Find Colored Object, {name} (thesis Table {THESIS_TABLE.get(name, '5.2')})",
                name,
                rows,
            )
        )
    return tables


def format_table(table: Table) -> str:
    """Markdown in the thesis's layout (goal and reached coordinates side by side), in m."""
    lines = [
        f"### {table.title}",
        "",
        "| | x_g | x | y_g | y | z_g | z | error (mm) | ori error (rad) | sum abs(R_g - R) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.rows:
        if r.reached is None:
            lines.append(
                f"| {r.label} | {r.goal[0]:.4f} | - | {r.goal[1]:.4f} | - | {r.goal[2]:.4f} | - "
                f"| {r.status}: {r.reason} | | |"
            )
            continue
        lines.append(
            f"| {r.label} | {r.goal[0]:.4f} | {r.reached[0]:.4f} | {r.goal[1]:.4f} "
            f"| {r.reached[1]:.4f} | {r.goal[2]:.4f} | {r.reached[2]:.4f} | {r.error_mm:.2e} "
            f"| {r.orientation_error_rad:.1e} | {r.orientation_error_sum:.1e} |"
        )
    errors = [r.error_mm for r in table.rows if r.error_mm is not None]
    angles = [r.orientation_error_rad for r in table.rows if r.orientation_error_rad is not None]
    if errors:
        lines += [
            "",
            f"{len(errors)}/{len(table.rows)} goals reached; largest error {max(errors):.2e} mm, "
            f"{max(angles):.1e} rad.",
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
