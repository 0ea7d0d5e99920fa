"""The thesis's experiments as task files: written from the thesis's tables, committed as
written, and the goals in them the thesis's own."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.frames import quaternion_xyzw_to_matrix
from robobasis.core.tasks.sequence import load

from robobasis.thesis import li2016, task_files
from robobasis.thesis.experiments import TABLES, TASKS


@pytest.fixture(scope="module")
def written(registry: RobotRegistry) -> dict[str, str]:
    return task_files.files(registry)


@pytest.mark.parametrize("name", sorted(TABLES.values()))
def test_the_committed_files_are_what_the_tables_give(written: dict[str, str], name: str) -> None:
    """sequences/thesis/NAME is what robobasis.thesis.task_files writes from the thesis's
    tables (regenerate with `python -m robobasis.thesis.task_files` after changing one)."""
    assert (TASKS / name).read_text() == written[name]


def test_table_5_3_s_goals_are_printed_ones_in_baxters_base_frame() -> None:
    """Moved by Baxter's base pose back into its base frame, each goal of table_5_3.yaml is
    Table 5.3's row, in dm as printed (to 1e-11 m), facing forward in the world."""
    sequence = load(TASKS / "table_5_3.yaml").sequence
    base = np.asarray(sequence.robots["baxter"].base_pose.position)  # type: ignore[union-attr]
    steps = {s.id: s for s in sequence.steps if s.id}
    for k, row in enumerate(li2016.tables().table_5_3.tests, 1):
        given = steps[f"test_{k}"].input
        goal = np.asarray(given["target_position"])
        assert np.allclose(goal - base, np.array(row.goal) * 0.1, atol=1e-11), row.label
        R = quaternion_xyzw_to_matrix(given["orientation"])
        assert np.allclose(R[:, 2], [*(goal[:2] / np.linalg.norm(goal[:2])), 0.0], atol=1e-12)
        assert np.allclose(R[:, 0], [0.0, 0.0, -1.0], atol=1e-12)


def test_table_5_1_s_poses_face_forward_within_the_tilt() -> None:
    """Each taught pose of table_5_1.yaml is at Table 5.1's goal, its tool axis within
    MAX_TILT_DEG of pointing away from the base, tilted up or down but not sideways."""
    sequence = load(TASKS / "table_5_1.yaml").sequence
    steps = {s.id: s for s in sequence.steps if s.id}
    for k, row in enumerate(li2016.tables().table_5_1.rows, 1):
        given = steps[f"taught_{k}"].input
        goal = np.asarray(given["target_position"])
        assert np.allclose(goal, np.array(row.goal) * 0.1, atol=1e-11)
        z = quaternion_xyzw_to_matrix(given["orientation"])[:, 2]
        heading = np.array([*(goal[:2] / np.linalg.norm(goal[:2])), 0.0])
        assert np.degrees(np.arccos(np.clip(z @ heading, -1, 1))) <= task_files.MAX_TILT_DEG + 1e-9
        assert abs(np.cross(z, heading) @ [0, 0, 1]) < 1e-9  # tilted up or down, not sideways
