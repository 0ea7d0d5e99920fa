"""The thesis's experiments (sections 5.1 and 5.2) from their task files, on the kinematic
executor."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry

from robobasis.thesis import experiments, li2016


@pytest.fixture(scope="module")
def tables(
    registry: RobotRegistry, tmp_path_factory: pytest.TempPathFactory
) -> list[experiments.Table]:
    return experiments.run_all(registry, tmp_path_factory.mktemp("skills"))


def test_reach_and_align_reproduces_every_taught_pose(tables: list[experiments.Table]) -> None:
    """Section 5.1: the UR5 ends within 1 mm and 1e-3 rad of the taught poses (the thesis:
    4-67 mm), except step 1, refused before motion: along that skill its wrist_2 passes 4-5 mm
    from its own forearm, inside the 5 mm collision padding."""
    table = tables[0]
    assert table.student == "ur5" and len(table.rows) == 10
    assert (table.rows[0].status, table.rows[0].reason) == ("refused", "collision")
    for row in table.rows[1:]:
        assert row.status == "succeeded", row
        assert row.error_mm is not None and row.orientation_error_rad is not None
        assert row.error_mm < 1.0 and row.orientation_error_rad < 1e-3


def test_the_ur5_reaches_table_5_2_s_goals_or_refuses_before_it_hits_itself(
    tables: list[experiments.Table],
) -> None:
    """Section 5.2, UR5, the thesis's 27 goals (Table 5.2): 21 within 1 mm and 1e-3 rad of
    the assigned goal (the thesis: 40-49 mm); 6 of the 9 nearest (x scaled by 0.6, all but
    the three highest, z scaled by 1.4) are refused before motion: along the skill the
    wrist_2 passes within the 5 mm padding of the forearm. The thesis's UR5, unchecked,
    drove on."""
    table = tables[1]
    assert table.student == "ur5" and [r.label for r in table.rows] == [
        f"Test{k}" for k in range(1, 28)
    ]
    for row in table.rows:
        if row.label in {f"Test{k}" for k in (1, 2, 4, 5, 7, 8)}:
            assert (row.status, row.reason) == ("refused", "collision"), row
            continue
        assert row.status == "succeeded", row
        assert row.error_mm is not None and row.orientation_error_rad is not None
        assert row.error_mm < 1.0 and row.orientation_error_rad < 1e-3


def test_baxter_reaches_all_27_of_table_5_3_s_goals(tables: list[experiments.Table]) -> None:
    """Section 5.2, Baxter, Table 5.3's 27 goals in its base frame: all within 1 mm and 1e-3
    rad; Baxter never fails on joint limits (the thesis's did)."""
    table = tables[2]
    assert table.student == "baxter" and len(table.rows) == 27
    for row in table.rows:
        assert row.status == "succeeded", row
        assert row.error_mm is not None and row.orientation_error_rad is not None
        assert row.error_mm < 1.0 and row.orientation_error_rad < 1e-3


def test_the_goals_are_the_thesis_s_own(
    tables: list[experiments.Table], registry: RobotRegistry
) -> None:
    """Table 5.2's goals are the UR5's in the teacher's frame, Table 5.3's Baxter's in its
    base frame (dm, as printed): row by row, the same numbers."""
    thesis = li2016.tables()
    for row, printed in zip(tables[1].rows, thesis.table_5_2.tests, strict=True):
        assert np.allclose(row.goal, np.array(printed.goal) * 0.1, atol=1e-12)
    baxter_rows = tables[2].rows
    for row, printed in zip(baxter_rows, thesis.table_5_3.tests, strict=True):
        assert row.thesis == printed
    # the goals, moved back into Baxter's base frame, are the printed ones
    offsets = (
        np.array([r.goal for r in baxter_rows])
        - np.array([p.goal for p in thesis.table_5_3.tests]) * 0.1
    )
    assert np.allclose(offsets, offsets[0], atol=1e-12)


def test_tables_are_in_the_thesis_layout(tables: list[experiments.Table]) -> None:
    """The markdown has the thesis's columns, goal and reached side by side."""
    text = experiments.format_table(tables[1])
    assert "| | x_g | x | y_g | y | z_g | z | error (mm) | thesis (dm) | thesis (mm) |" in text
    assert text.count("| Test") == 27


@pytest.mark.parametrize("index", [0, 1, 2])
def test_every_row_quotes_the_thesis_s_figure(tables: list[experiments.Table], index: int) -> None:
    """Each printed row carries the thesis's error for the same row, from the data file, in
    dm (as printed) and mm; the summary quotes the table's range."""
    table = tables[index]
    text = experiments.format_table(table)
    printed = [li2016.result_table(number) for number in ("5.1", "5.2", "5.3")]
    for row, thesis in zip(table.rows, printed[index].tests, strict=True):
        line = next(line for line in text.splitlines() if line.startswith(f"| {row.label} |"))
        assert f"| {thesis.error:.4f} | {thesis.error_mm:.1f} |" in line
    assert f"(the thesis: {li2016.quoted_range_mm(printed[index])} mm)" in text
