"""The thesis's experiments (Li 2016, chapter 5), from their task files, on the kinematic
executor: `robobasis experiments`.

sequences/thesis/table_5_1.yaml (Reach and Align), table_5_2.yaml (Find Colored Object, UR5)
and table_5_3.yaml (Baxter) say what happens, and the task runner does it
(robobasis.thesis.task_files writes them from the thesis's tables and explains the
placements). What is left here reads each run's outcomes by their step ids and prints them in
the thesis's layout: errors against the assigned goal, as the thesis measured them (its Eq.
5.1 and 5.3), each beside the thesis's own figure for the same row (robobasis.thesis.li2016).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from robobasis import (
    BehaviorOutcome,
    FloatArray,
    Robot,
    RobotRegistry,
    SkillLibrary,
    StepRecord,
    load_sequence,
    quaternion_xyzw_to_matrix,
    rotation_angle,
    run_sequence,
)
from robobasis.thesis import li2016
from robobasis.thesis._operator import finished

TASKS = Path(str(resources.files("robobasis.sequences") / "thesis"))
"""The experiments' task files as shipped (sequences/thesis/)."""
TABLES = {"5.1": "table_5_1.yaml", "5.2": "table_5_2.yaml", "5.3": "table_5_3.yaml"}
"""Each thesis table's task file."""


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


def _row(thesis: li2016.Row, goal: FloatArray, goal_R: FloatArray, outcome: dict[str, Any]) -> Row:
    """Our result for the thesis's row: errors against the assigned goal, as the thesis
    measured them (Eq. 5.1 and 5.3)."""
    status, reason = outcome["status"], outcome["reason"]
    if status != "succeeded" or outcome.get("final_pose") is None:
        return Row(thesis.label, goal, None, None, None, None, status, reason, thesis)
    pose = outcome["final_pose"]
    reached = np.asarray(pose["position"], dtype=float)
    R = quaternion_xyzw_to_matrix(pose["quaternion_xyzw"])
    return Row(
        thesis.label,
        goal,
        reached,
        float(np.linalg.norm(reached - goal) * 1e3),
        rotation_angle(R, goal_R),
        float(np.abs(goal_R - R).sum()),
        status,
        reason,
        thesis,
    )


def _run(
    registry: RobotRegistry, path: Path, library: SkillLibrary
) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """Every step's last outcome by id, and the robot each ran on; an operator's stop ends
    the experiments (KeyboardInterrupt)."""
    outcomes: dict[str, dict[str, Any]] = {}
    robots: dict[str, str] = {}

    def keep(record: StepRecord, outcome: BehaviorOutcome, robot: Robot) -> None:
        if record.id is not None:
            outcomes[record.id] = outcome.model_dump(mode="json", exclude={"trajectory"})
            robots[record.id] = record.robot

    result = run_sequence(
        path, registry, skill_library=library.folder, progress=lambda _: None, on_outcome=keep
    )
    finished(result, str(path))  # a teacher's step failed: no skill to test
    return outcomes, robots


def reach_and_align(registry: RobotRegistry, library: SkillLibrary, path: Path) -> Table:
    """Section 5.1: the taught poses, reproduced by the student with one skill per move."""
    outcomes, robots = _run(registry, path, library)
    rows = []
    for k, thesis in enumerate(li2016.tables().table_5_1.rows, 1):
        taught = outcomes[f"taught_{k}"]["final_pose"]
        goal = np.asarray(taught["position"], dtype=float)
        goal_R = quaternion_xyzw_to_matrix(taught["quaternion_xyzw"])
        rows.append(_row(thesis, goal, goal_R, outcomes[f"step_{k}"]))
    return Table("Reach and Align (thesis Table 5.1)", robots["step_1"], rows)


def find_colored_object(
    registry: RobotRegistry, library: SkillLibrary, path: Path, number: str
) -> Table:
    """Section 5.2 on one student: the thesis's 27 goals of Table 5.2 or 5.3."""
    outcomes, robots = _run(registry, path, library)
    steps = {s.id: s for s in load_sequence(path).sequence.steps if s.id}
    rows = []
    for k, thesis in enumerate(li2016.result_table(number).tests, 1):
        given = steps[f"test_{k}"].input
        goal = np.asarray(given["target_position"], dtype=float)
        goal_R = quaternion_xyzw_to_matrix(given["orientation"])
        rows.append(_row(thesis, goal, goal_R, outcomes[f"test_{k}"]))
    name = robots["test_1"]
    frame = f"{name}'s base frame" if number == "5.3" else "the teacher's frame"
    return Table(
        f"Find Colored Object, {name} (thesis Table {number}; its goals, in {frame})", name, rows
    )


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
    tables: tuple[str, ...] = tuple(TABLES),
    folder: Path = TASKS,
) -> list[Table]:
    """The experiments of the thesis's tables (5.1, 5.2, 5.3) from their task files in
    folder; the skills they learn go to library_folder. The library folder and every file's
    structure are checked before anything runs, and each file is validated whole (robots,
    references, reach) before its own run."""
    library = SkillLibrary(library_folder)
    library.check_writable()
    for number in tables:
        load_sequence(folder / TABLES[number])  # SequenceInvalid before any motion
    out = []
    for number in tables:
        path = folder / TABLES[number]
        if number == "5.1":
            out.append(reach_and_align(registry, library, path))
        else:
            out.append(find_colored_object(registry, library, path, number))
    return out
