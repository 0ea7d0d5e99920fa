"""The seed table: the configurations nearest a target in the task space, and IK restarts
from them instead of from anywhere."""

from __future__ import annotations

import numpy as np
import pytest
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics import ik as ik_module
from robobasis.core.kinematics.seed_table import ROTATION_WEIGHT, SeedTable, seed_table


def test_the_nearest_entries_are_nearest_on_a_separate_model(registry: RobotRegistry) -> None:
    """For poses and positions, the entries returned are, nearest first, the table's
    nearest by tool pose as a separately built Pinocchio model computes it, and inside the
    limits, for a few entries (argmins) and for many (a partition)."""
    model = registry.robot("baxter").model
    table = SeedTable(model, entries=400, seed=3)
    check = IndependentFK(model)
    poses = [check.pose(q) for q in table.configurations]
    rng = np.random.default_rng(9)
    for _ in range(5):
        target = check.pose(model.random_configuration(rng))
        pose_gap = [
            np.sum((p.translation - target.translation) ** 2)
            + ROTATION_WEIGHT**2 * np.sum((p.rotation - target.rotation) ** 2)
            for p in poses
        ]
        position_gap = [np.sum((p.translation - target.translation) ** 2) for p in poses]
        for wanted, gaps in ((target, pose_gap), (target.translation, position_gap)):
            for count in (4, 40):
                found = table.nearest(wanted, count)
                expected = table.configurations[np.argsort(gaps)[:count]]
                assert np.allclose(found, expected)
                assert all(model.within_limits(q) for q in found)


def test_single_precision_keeps_the_ranks_of_a_full_table(registry: RobotRegistry) -> None:
    """On the full table, the 4 entries returned for 100 pose targets are, in order, the
    nearest by distances computed in double precision on a separately built model: the
    single-precision features change no answer."""
    model = registry.robot("baxter").model
    table = seed_table(model)
    check = IndependentFK(model)
    poses = [check.pose(q) for q in table.configurations]
    positions = np.array([p.translation for p in poses])
    rotations = np.array([p.rotation for p in poses])
    rng = np.random.default_rng(21)
    for _ in range(100):
        target = check.pose(model.random_configuration(rng))
        gaps = np.sum((positions - target.translation) ** 2, axis=1) + ROTATION_WEIGHT**2 * (
            np.sum((rotations - target.rotation) ** 2, axis=(1, 2))
        )
        expected = table.configurations[np.argsort(gaps, kind="stable")[:4]]
        assert np.array_equal(table.nearest(target, 4), expected)


def test_the_table_is_not_the_stream_of_a_small_integer_seed(registry: RobotRegistry) -> None:
    """No table configuration is one that default_rng(0..99) draws first: a benchmark or a
    test drawing its targets that way would find them in the table, solved in 1 iteration."""
    model = registry.robot("baxter").model
    table = seed_table(model).configurations
    for seed in range(100):
        drawn = np.random.default_rng(seed).uniform(
            model.limits.lower, model.limits.upper, (50, model.dof)
        )
        gaps = np.abs(table[:, None, :] - drawn[None, :, :]).max(axis=2)
        assert gaps.min() > 1e-6, f"seed {seed}"


def test_every_solver_of_a_model_shares_its_table(registry: RobotRegistry) -> None:
    """seed_table builds a model's table once."""
    model = registry.robot("baxter").model
    assert seed_table(model) is seed_table(model)


def test_restarts_near_the_target_take_fewer_attempts(
    registry: RobotRegistry, monkeypatch: pytest.MonkeyPatch
) -> None:
    """60 Baxter poses from random seeds: all solved with the table's restarts, in fewer
    attempts in all than with the table left out (mid-range, then random restarts)."""
    robot = registry.robot("baxter")
    model, solver = robot.model, robot.ik
    rng = np.random.default_rng(4)
    problems = [
        (model.fk(model.random_configuration(rng)), model.random_configuration(rng))
        for _ in range(60)
    ]

    def attempts() -> int:
        results = [solver.solve_pose(target, seed) for target, seed in problems]
        assert all(r.success for r in results)
        return sum(r.restarts + 1 for r in results)

    with_table = attempts()
    monkeypatch.setattr(ik_module, "TABLE_RESTARTS", 0)
    without = attempts()
    assert with_table < without
