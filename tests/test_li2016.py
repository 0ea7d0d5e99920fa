"""The thesis's numbers, typed in once (robobasis/thesis/li2016_tables.json), checked against
themselves and against independent typings: a typo in the data file fails here."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from robobasis.thesis import li2016

from .test_hp3jc_adapter import TABLE_3_2_DEG, TABLE_3_3_DM

TABLES = li2016.tables()
RESULTS = {number: li2016.result_table(number) for number in ("5.1", "5.2", "5.3")}


def test_tables_3_2_and_3_3_match_the_independent_typing() -> None:
    """The data file's Tables 3.2 and 3.3 equal the HP3JC tests' own copies."""
    assert np.array_equal(np.array(TABLES.table_3_2.steps), TABLE_3_2_DEG)
    assert np.array_equal(np.array(TABLES.table_3_3.points), TABLE_3_3_DM)


@pytest.mark.parametrize("number", sorted(RESULTS))
def test_each_printed_error_is_the_distance_of_its_row(number: str) -> None:
    """Eq. 5.3 on each row's goal and reached position gives its printed error, to the
    table's rounding (a mistyped coordinate or error shows up)."""
    for row in RESULTS[number].rows:
        distance = float(np.linalg.norm(np.subtract(row.goal, row.reached)))
        assert distance == pytest.approx(row.error, abs=6e-4), row


def test_table_5_2_goals_scale_the_demonstration_goal() -> None:
    """Table 5.2's 27 goals are the demo goal scaled by 0.6, 1.0, 1.4 per coordinate, x
    slowest (the thesis's row order)."""
    demo, *tests = TABLES.table_5_2.rows
    assert demo.label == "demo" and len(tests) == 27
    expected = [
        np.multiply(demo.goal, scales) for scales in itertools.product((0.6, 1.0, 1.4), repeat=3)
    ]
    assert np.allclose([t.goal for t in tests], expected, atol=6e-5)


def test_table_5_3_goals_surround_its_centre() -> None:
    """Table 5.3's 27 goals are (10.243, 0, 6.326) dm +- 0.5 dm per coordinate."""
    tests = TABLES.table_5_3.tests
    expected = [
        np.add((10.243, 0.0, 6.326), offsets)
        for offsets in itertools.product((-0.5, 0.0, 0.5), repeat=3)
    ]
    assert np.allclose([t.goal for t in tests], expected, atol=1e-9)


@pytest.mark.parametrize(
    ("number", "quoted"), [("5.1", "4-67"), ("5.2", "40-49"), ("5.3", "15-88")]
)
def test_the_quoted_ranges_are_the_tables(number: str, quoted: str) -> None:
    """The ranges the reports and the README quote (mm) come from the tables."""
    assert li2016.quoted_range_mm(RESULTS[number]) == quoted


def test_the_readme_quotes_the_tables() -> None:
    """The README's thesis figures are the data file's."""
    from pathlib import Path

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    ur5, baxter = (li2016.quoted_range_mm(RESULTS[n]) for n in ("5.2", "5.3"))
    assert f"UR5 {ur5} mm, Baxter {baxter} mm" in readme
