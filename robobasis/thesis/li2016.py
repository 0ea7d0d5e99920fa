"""The thesis's own numbers (Li 2016), typed in once from its tables as printed, with their
units (li2016_tables.json): the reports quote them from here, and tests check that they do."""

from __future__ import annotations

import functools
import json
from importlib import resources

from pydantic import BaseModel, ConfigDict

DECIMETRE = 0.1
"""The thesis's tables give lengths in dm."""


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Row(_Frozen):
    """One line of Tables 5.1-5.3: assigned goal, reached position (dm), and the errors."""

    label: str
    goal: tuple[float, float, float]
    reached: tuple[float, float, float]
    error: float
    """Distance from the reached position to the goal (dm; Eq. 5.3)."""
    orientation_error: float | None = None
    """Table 5.1 only: Eq. 5.1, the sum of |R_g - R| over the matrix entries."""

    @property
    def error_mm(self) -> float:
        return self.error * DECIMETRE * 1e3


class ResultTable(_Frozen):
    caption: str
    rows: list[Row]

    @property
    def tests(self) -> list[Row]:
        """The rows of new goals (the demonstration's row left out)."""
        return [r for r in self.rows if r.label != "demo"]

    def error_range_mm(self) -> tuple[float, float]:
        """The smallest and largest error of the tests (mm)."""
        errors = [r.error_mm for r in self.tests]
        return min(errors), max(errors)


class JointTable(_Frozen):
    caption: str
    steps: list[tuple[float, float, float, float, float, float]]
    """Table 3.2: the HP3JC's joint angles per step (deg)."""


class PointTable(_Frozen):
    caption: str
    points: list[tuple[float, float, float]]
    """Table 3.3: the tool positions of Table 3.2's steps in the robot frame (dm)."""


class Li2016(_Frozen):
    source: str
    units: dict[str, str]
    table_3_2: JointTable
    table_3_3: PointTable
    table_5_1: ResultTable
    table_5_2: ResultTable
    table_5_3: ResultTable


@functools.cache
def tables() -> Li2016:
    """The thesis's Tables 3.2, 3.3, 5.1, 5.2 and 5.3, as printed."""
    text = resources.files("robobasis.thesis").joinpath("li2016_tables.json").read_text()
    return Li2016.model_validate(json.loads(text))


STUDENT_TABLES = {"ur5": "5.2", "baxter": "5.3"}
"""The thesis's results table of each of its students (Table 5.3 gives Baxter's goals in its
base frame; Table 5.2 the UR5's in the teacher's)."""


def result_table(number: str) -> ResultTable:
    """Table 5.1, 5.2 or 5.3 by its number."""
    every = tables()
    return {"5.1": every.table_5_1, "5.2": every.table_5_2, "5.3": every.table_5_3}[number]


def quoted_range_mm(table: ResultTable) -> str:
    """The table's error range as the reports quote it: '40-49' (mm, whole numbers)."""
    low, high = table.error_range_mm()
    return f"{low:.0f}-{high:.0f}"
