"""The thesis's experiments (sections 5.1 and 5.2) on the kinematic executor."""

from __future__ import annotations

import pytest
from robobasis.core.framework.registry import RobotRegistry

from robobasis.thesis import experiments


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


@pytest.mark.parametrize("index", [1, 2])
def test_find_colored_object_reaches_all_27_goals(
    tables: list[experiments.Table], index: int
) -> None:
    """Section 5.2: UR5 and Baxter replay the skill to all 27 goals within 1 mm and 1e-3 rad;
    Baxter never fails on joint limits (the thesis's did)."""
    table = tables[index]
    assert len(table.rows) == 27
    for row in table.rows:
        assert row.status == "succeeded", row
        assert row.error_mm is not None and row.orientation_error_rad is not None
        assert row.error_mm < 1.0 and row.orientation_error_rad < 1e-3


def test_tables_are_in_the_thesis_layout(tables: list[experiments.Table]) -> None:
    """The markdown has the thesis's columns, goal and reached side by side."""
    text = experiments.format_table(tables[1])
    assert "| | x_g | x | y_g | y | z_g | z | error (mm) |" in text
    assert text.count("| Test") == 27
