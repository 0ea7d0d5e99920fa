"""The thesis's experiments (Li 2016, chapter 5) written as task files, from its tables.

`robobasis experiments` runs sequences/thesis/table_5_1.yaml, table_5_2.yaml and
table_5_3.yaml through the task runner; this module writes them from the thesis's numbers
(robobasis/thesis/li2016_tables.json), so that a goal is typed in once, and a test checks
that the committed files are what it writes:

    .venv/bin/python -m robobasis.thesis.task_files

Section 5.1, Reach and Align: the HP3JC takes the poses of Table 5.1's goals one after the
other with its tool facing forward (tilted up or down by whole degrees where the arm cannot
face exactly forward); each move is recorded and learned as a skill, and the UR5 reproduces
the taught poses with those skills. Section 5.2, Find Colored Object: the HP3JC demonstrates
one reach, from DEMO_START to Table 5.2's demonstration goal, facing forward; the UR5
(Table 5.2) and Baxter (Table 5.3) go home and replay the skill to each of the thesis's 27
goals. Placements follow the thesis's tables (each robot there had a world of its own): the
UR5 stands where the HP3JC stands (Tables 5.1 and 5.2 give its goals in the teacher's
numbers), and Baxter stands so that the demonstrated goal lies at (10.243, 0, 6.326) dm in
its base frame, the centre of Table 5.3's grid, whose goals are in that frame. Students are
checked for self-collision but not against a floor: the thesis's Table 5.1 and 5.2 goals put
the UR5's wrist below its own base where it stands.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin

from robobasis import FloatArray, Robot, RobotRegistry, matrix_to_quaternion_xyzw
from robobasis.thesis import li2016
from robobasis.thesis.errors import ThesisRunFailed
from robobasis.thesis.li2016 import DECIMETRE

FOLDER = Path(__file__).resolve().parent.parent.parent / "sequences" / "thesis"
"""Where the files go in a source checkout."""
TEACHER, UR5, BAXTER = "hp3jc", "ur5", "baxter"
SHOWN = {UR5: "UR5", BAXTER: "Baxter"}
DEMO_START = (0.40, 0.0, 0.30)
"""Where the colored-object demonstration starts (m, facing forward): a demonstration from
the tool-down home would teach a 90-degree wrist turn that the students would have to copy
through their wrist singularities."""
BAXTER_GOAL_IN_BASE = (1.0243, 0.0, 0.6326)
"""Baxter stands so that the demonstrated goal is here in its base frame (m)."""
MAX_TILT_DEG = 30
"""How far a taught pose may tilt from facing forward when the arm cannot face it exactly."""
SKILL = "reach_colored_object"
HEADER = "# yaml-language-server: $schema=../../schemas/json/sequence.schema.json\n"


def facing_forward(position: FloatArray) -> FloatArray:
    """Tool z horizontal and pointing away from the base, tool x pointing down."""
    heading = math.atan2(position[1], position[0])
    z = np.array([math.cos(heading), math.sin(heading), 0.0])
    x = np.array([0.0, 0.0, -1.0])
    return np.column_stack([x, np.cross(z, x), z])


def taught_pose(robot: Robot, position: FloatArray, seed: FloatArray) -> tuple[pin.SE3, FloatArray]:
    """The pose the teacher takes at position, facing forward as closely as the arm allows
    (tilted by 0, 1, 2, ... degrees), and its joints, by the IK that reach uses (seeded and
    postured at the joints it comes from)."""
    forward = facing_forward(position)
    for degrees in range(MAX_TILT_DEG + 1):
        for sign in (1, -1) if degrees else (1,):
            tilted = forward @ pin.exp3(np.array([0.0, sign * math.radians(degrees), 0.0]))
            pose = pin.SE3(tilted, np.asarray(position, dtype=float))
            result = robot.ik.solve_pose(robot.to_base(pose), seed, posture=seed)
            if result.success:
                return pose, np.asarray(result.joints)
    raise ThesisRunFailed(f"{robot.name} cannot take a forward-facing pose at {position}")


def _numbers(values: FloatArray | tuple[float, ...] | list[float], digits: int = 12) -> str:
    """A flow list of floats rounded to digits decimals (0.0568, not 0.056799999999999996,
    for 0.568 dm): 1e-12 m is far below any tolerance."""
    return "[" + ", ".join(repr(round(float(v), digits) + 0.0) for v in values) + "]"


def _quaternion(rotation: FloatArray) -> str:
    return _numbers(matrix_to_quaternion_xyzw(rotation), 15)


def _teacher_reach(step_id: str, pose: pin.SE3, record: bool) -> str:
    tail = ", record_trajectory: true" if record else ""
    return (
        f"  - id: {step_id}\n    robot: {TEACHER}\n    behavior: reach\n"
        f"    input: {{target_position: {_numbers(pose.translation)}, "
        f"orientation: {_quaternion(pose.rotation)}, path: joint{tail}}}\n"
    )


def _learn(step_id: str, source: str, name: str) -> str:
    return (
        f"  - id: {step_id}\n    robot: {TEACHER}\n    behavior: learn_skill\n"
        f'    input: {{trajectory: "${{{source}.trajectory}}", name: {name}, replace: true}}\n'
    )


def table_5_1(registry: RobotRegistry) -> str:
    """Section 5.1 as a task file."""
    teacher = registry.robot(TEACHER)
    rows = li2016.tables().table_5_1.rows
    lines = [
        HEADER,
        "# The thesis's section 5.1, Reach and Align (Table 5.1), as `robobasis experiments` runs\n"
        "# it. Written by robobasis.thesis.task_files from li2016_tables.json: do not edit.\n"
        "# The HP3JC takes Table 5.1's goals facing forward; each move is learned as a skill and\n"
        "# the UR5, standing where the HP3JC stands, reproduces the taught pose with it.\n",
        f"robots:\n  {UR5}: {{base_pose: {_base(teacher.world_T_base)}, floor: false}}\n",
        "steps:\n",
        f"  - {{robot: {TEACHER}, behavior: home}}\n",
    ]
    joints = teacher.home
    for k, row in enumerate(rows, 1):
        pose, joints = taught_pose(teacher, np.array(row.goal) * DECIMETRE, joints)
        lines.append(f"  # {row.label}: ({', '.join(f'{v:g}' for v in row.goal)}) dm\n")
        lines.append(_teacher_reach(f"taught_{k}", pose, record=True))
        lines.append(_learn(f"learn_{k}", f"taught_{k}", f"reach_align_step{k}"))
    lines.append("  # the UR5 reproduces the taught poses with the skills\n")
    lines.append(f"  - {{robot: {UR5}, behavior: home}}\n")
    for k in range(1, len(rows) + 1):
        lines.append(
            f"  - id: step_{k}\n    robot: {UR5}\n    behavior: reach\n    input:\n"
            f'      target_position: "${{taught_{k}.final_pose.position}}"\n'
            f'      orientation: "${{taught_{k}.final_pose.quaternion_xyzw}}"\n'
            f'      skill: "${{learn_{k}.skill}}"\n    on_failure: continue\n'
        )
    return "".join(lines)


def _base(pose: pin.SE3) -> str:
    return (
        f"{{position: {_numbers(pose.translation)}, quaternion_xyzw: {_quaternion(pose.rotation)}}}"
    )


def _demonstration(teacher: Robot) -> tuple[str, FloatArray]:
    """The teacher's steps of section 5.2, and the demonstrated goal (world, m)."""
    demo_goal = np.array(li2016.tables().table_5_2.rows[0].goal) * DECIMETRE
    start, start_q = taught_pose(teacher, np.array(DEMO_START), teacher.home)
    goal, _ = taught_pose(teacher, demo_goal, start_q)
    text = (
        "steps:\n"
        f"  - {{robot: {TEACHER}, behavior: home}}\n"
        + _teacher_reach("demo_start", start, record=False)
        + _teacher_reach("demonstration", goal, record=True)
        + _learn("skill", "demonstration", SKILL)
    )
    return text, demo_goal


def find_colored_object(registry: RobotRegistry, number: str) -> str:
    """Section 5.2 on the student of Table 5.2 (UR5) or 5.3 (Baxter), as a task file."""
    teacher = registry.robot(TEACHER)
    steps, demo_goal = _demonstration(teacher)
    table = li2016.result_table(number)
    if number == "5.3":
        student = BAXTER
        base = pin.SE3(np.eye(3), demo_goal - np.array(BAXTER_GOAL_IN_BASE))
        where = (
            "Baxter stands so that the demonstrated goal lies at (10.243, 0, 6.326) dm in its\n"
            "# base frame; the goals are Table 5.3's, given there in that frame (dm), here in\n"
            "# the world (m)."
        )
    else:
        student, base = UR5, teacher.world_T_base
        where = "the UR5 stands where the HP3JC stands; the goals are Table 5.2's (dm), in m."
    lines = [
        HEADER,
        f"# The thesis's section 5.2, Find Colored Object, on the {SHOWN[student]} (Table "
        f"{number}), as\n"
        "# `robobasis experiments` runs it. Written by robobasis.thesis.task_files from\n"
        "# li2016_tables.json: do not edit. The HP3JC demonstrates one reach facing forward;\n"
        f"# the {SHOWN[student]} goes home and replays the skill to each of the thesis's 27 "
        "goals;\n"
        f"# {where}\n",
        f"robots:\n  {student}: {{base_pose: {_base(base)}, floor: false}}\n",
        steps,
        f"  # the {SHOWN[student]}: home, then the skill to the goal, facing forward\n",
    ]
    for k, row in enumerate(table.tests, 1):
        given = np.array(row.goal) * DECIMETRE
        goal = base.act(given) if number == "5.3" else given
        lines.append(f"  # {row.label}: ({', '.join(f'{v:g}' for v in row.goal)}) dm\n")
        lines.append(f"  - {{robot: {student}, behavior: home}}\n")
        lines.append(
            f"  - id: test_{k}\n    robot: {student}\n    behavior: reach\n"
            f"    input:\n      target_position: {_numbers(goal)}\n"
            f"      orientation: {_quaternion(facing_forward(goal))}\n"
            f'      skill: "${{skill.skill}}"\n    on_failure: continue\n'
        )
    return "".join(lines)


def files(registry: RobotRegistry) -> dict[str, str]:
    """Every experiment's task file by name, as this module writes it."""
    return {
        "table_5_1.yaml": table_5_1(registry),
        "table_5_2.yaml": find_colored_object(registry, "5.2"),
        "table_5_3.yaml": find_colored_object(registry, "5.3"),
    }


def main() -> None:
    FOLDER.mkdir(parents=True, exist_ok=True)
    for name, text in files(RobotRegistry.load()).items():
        (FOLDER / name).write_text(text)
        print(f"wrote {FOLDER / name}")


if __name__ == "__main__":
    main()
