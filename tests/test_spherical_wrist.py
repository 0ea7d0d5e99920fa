"""The spherical-wrist closed form: every branch on a separately built model, the HP3JC and
the PUMA 560 (a shoulder offset) solved by it, singular wrists, and tables it refuses."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robobasis.adapters.hp3jc import make_adapter
from robobasis.benchmarks.ik import IndependentFK
from robobasis.core.framework.adapter import DHAdapter
from robobasis.core.kinematics.errors import ModelError
from robobasis.core.kinematics.ik import LevenbergMarquardtIK
from robobasis.core.kinematics.spherical_wrist import (
    SphericalWristIK,
    spherical_wrist_branches,
    spherical_wrist_geometry,
)
from robobasis.schemas.dh import DHTable

from ._closed_form import (
    assert_agrees_with_the_numeric_solver,
    assert_singular_wrists_solved_from_any_seed,
)

PUMA = Path(__file__).parent.parent / "docs" / "puma560.dh.toml"


def _puma() -> DHAdapter:
    return DHAdapter("puma560", DHTable.model_validate(tomllib.loads(PUMA.read_text())))


@pytest.fixture(params=["hp3jc", "puma560"])
def arm(request: pytest.FixtureRequest) -> DHAdapter:
    return make_adapter() if request.param == "hp3jc" else _puma()


def _wrapped_gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs((a - b + math.pi) % (2 * math.pi) - math.pi).max())


def test_every_branch_puts_the_tool_at_the_pose_on_a_separate_model(
    arm: DHAdapter, rng: np.random.Generator
) -> None:
    """Over 200 random configurations: all eight branches reach the pose (1e-9 m, 1e-9 rad
    on a Pinocchio model built separately from the URDF), and the configuration itself is
    one of them."""
    model = arm.model()
    geometry = spherical_wrist_geometry(arm.table)
    check = IndependentFK(model)
    for _ in range(200):
        q = model.random_configuration(rng)
        target = check.pose(q)
        branches = np.array(spherical_wrist_branches(target.homogeneous, geometry, float(q[3])))
        assert len(branches) == 8
        for row in branches:
            reached = check.pose(row)
            assert np.linalg.norm(reached.translation - target.translation) < 1e-9
            assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < 1e-9
        assert min(_wrapped_gap(row, q) for row in branches) < 1e-7


@pytest.mark.parametrize("q5", [0.0, math.pi])
def test_a_singular_wrist_keeps_joint_4_where_the_seed_has_it(
    rng: np.random.Generator, q5: float
) -> None:
    """Joints 4 and 6 aligned (q5 = 0 or pi): every branch still reaches the pose, and the
    ones with the wrist straight keep joint 4 at the hint."""
    arm = make_adapter()
    model = arm.model()
    geometry = spherical_wrist_geometry(arm.table)
    check = IndependentFK(model)
    q = model.random_configuration(rng)
    q[4] = q5
    target = check.pose(q)
    branches = spherical_wrist_branches(target.homogeneous, geometry, 0.4)
    assert branches
    for row in branches:
        reached = check.pose(np.array(row))
        assert np.linalg.norm(reached.translation - target.translation) < 1e-9
        assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < 1e-9
    straight = [row for row in branches if abs(math.sin(row[4])) < 1e-9]
    assert straight and all(abs(row[3] - 0.4) < 1e-12 for row in straight)


def test_the_adapters_use_it_and_agree_with_the_numeric_solver(
    arm: DHAdapter, rng: np.random.Generator
) -> None:
    """A DH adapter with a spherical wrist supplies SphericalWristIK; it and the numeric
    solver both solve 50 random poses, to the same joints when seeded next to them."""
    closed = arm.make_ik_solver(arm.model())
    assert isinstance(closed, SphericalWristIK)
    assert_agrees_with_the_numeric_solver(closed, rng, poses=50)


def test_out_of_reach_and_outside_the_limits_name_the_reason() -> None:
    """A pose 2 m away is out of reach; nothing is returned outside the limits."""
    arm = make_adapter()
    model = arm.model()
    result = arm.make_ik_solver(model).solve_pose(pin.SE3(np.eye(3), np.array([2.0, 0, 0.3])))
    assert not result.success and result.reason == "unreachable: out of reach"
    assert model.within_limits(result.joints)


def test_a_table_without_a_spherical_wrist_is_refused_by_row() -> None:
    """An offset in the wrist (a5 = 1 cm) is named, and the adapter falls back to the
    numeric solver for it."""
    table = make_adapter().table
    joints = list(table.joints)
    joints[4] = joints[4].model_copy(update={"a": 0.01})
    bent = table.model_copy(update={"joints": joints})
    with pytest.raises(ModelError, match=r"the wrist is not spherical \(a4, a5 and d5 must be 0\)"):
        spherical_wrist_geometry(bent)
    adapter = DHAdapter("bent", bent)
    assert type(adapter.make_ik_solver(adapter.model())) is LevenbergMarquardtIK


def test_a_model_that_is_not_the_table_s_is_refused_at_construction() -> None:
    """The solver checks the closed form against the model it is given: the PUMA's model
    with the HP3JC's table is refused when the solver is built, not at a solve."""
    with pytest.raises(ModelError, match="the model is not its DH table's"):
        SphericalWristIK(_puma().model(), make_adapter().table)


def test_another_tool_frame_falls_back_to_the_numeric_solver() -> None:
    """With the tool frame moved to joint 6's link the closed form no longer applies."""
    arm = make_adapter()
    solver = arm.make_ik_solver(arm.model().with_tool_frame("joint_t_link"))
    assert type(solver) is LevenbergMarquardtIK


def test_an_aligned_wrist_is_solved_from_any_seed_with_a_short_joint_6(
    rng: np.random.Generator,
) -> None:
    """The PUMA 560 with joint 6 cut to +-2.5 rad (less than a turn): poses with joint 5 at
    0 (joints 4 and 6 aligned, joint 4 the seed's) are solved from random seeds, checked on
    a separately built model. Where the seed's joint 4 leaves joint 6 outside its limits
    the numeric solver takes the pose (9 of 300 were called out of reach before)."""
    data = tomllib.loads(PUMA.read_text())
    data["joints"][5]["lower"], data["joints"][5]["upper"] = -2.5, 2.5
    adapter = DHAdapter("puma560", DHTable.model_validate(data))
    model = adapter.model()
    solver = adapter.make_ik_solver(model)
    assert isinstance(solver, SphericalWristIK)
    assert_singular_wrists_solved_from_any_seed(solver, rng, 150)
