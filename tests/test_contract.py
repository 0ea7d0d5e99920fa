"""The adapter contract suite: built-in adapters pass, broken adapters fail the right clause."""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from robobasis.adapters import baxter, hp3jc, ur5
from robobasis.adapters.hp3jc.dh_table import hp3jc_dh_table
from robobasis.adapters.ur5 import UR5Adapter
from robobasis.adapters.ur5.analytic_ik import URAnalyticIK
from robobasis.core.execution.executor import ExecutionReport, KinematicExecutor
from robobasis.core.framework.adapter import DHAdapter, RobotAdapter, UrdfAdapter
from robobasis.core.framework.hookspecs import hookimpl
from robobasis.core.framework.plugins import load_plugins
from robobasis.core.kinematics.ik import IKOptions, IKResult, IKSolver, LevenbergMarquardtIK
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.robot_data import example_robot_urdf

from robobasis.testing import AdapterContract, ContractFailure


@pytest.fixture(scope="module", params=["hp3jc", "ur5", "baxter"])
def builtin(request: pytest.FixtureRequest) -> RobotAdapter:
    return {"hp3jc": hp3jc.make_adapter, "ur5": ur5.UR5Adapter, "baxter": baxter.make_adapter}[
        request.param
    ]()


class TestBuiltinAdaptersPassTheContract(AdapterContract):
    """Every clause, on every built-in adapter."""

    @pytest.fixture
    def adapter(self, builtin: RobotAdapter) -> RobotAdapter:
        return builtin


# deliberately broken adapters -----------------------------------------------------------------


def _degrees_adapter() -> DHAdapter:
    table = hp3jc_dh_table()
    joints = [
        j.model_copy(update={"lower": np.degrees(j.lower), "upper": np.degrees(j.upper)})
        for j in table.joints
    ]
    return DHAdapter(
        "hp3jc_degrees",
        table.model_copy(update={"joints": joints}),
        home=[0.0] * 6,
        description="limits written in degrees",
    )


class _WrongToolFrame(UR5Adapter):
    """Builds the model for ee_link but keeps the closed form derived for tool0."""

    def build_model(self) -> RobotModel:
        return super().build_model().with_tool_frame("ee_link")

    def make_ik_solver(self, model: RobotModel, options: IKOptions | None = None) -> IKSolver:
        return URAnalyticIK(model, options)


class _IgnoresLimits(KinematicExecutor):
    def check(self, trajectory: Any) -> None:  # the bug: no checks at all
        return None

    def _run(self, trajectory: Any) -> ExecutionReport:
        self._positions = np.array(trajectory.positions[-1])
        return ExecutionReport(self._positions.copy(), trajectory.duration, 0.0)


class _LimitIgnoringExecutorAdapter(UrdfAdapter):
    def executor_factories(self) -> dict[str, Any]:
        return {"kinematic": lambda model, context: _IgnoresLimits(model)}


class _RawIK(LevenbergMarquardtIK):
    """Bypasses the template's limits contract and returns joints past the limits."""

    def solve_pose(self, target: Any, seed: Any = None, *, posture: Any = None) -> IKResult:
        q = self.model.limits.upper + 0.3
        return IKResult(True, q, 0.0, 0.0, 1, 0, "converged")

    solve_position = solve_pose  # type: ignore[assignment]


class _OutOfLimitIK(UR5Adapter):
    def make_ik_solver(self, model: RobotModel, options: IKOptions | None = None) -> IKSolver:
        return _RawIK(model, options)


def _ur5_like(cls: type[UrdfAdapter], name: str) -> UrdfAdapter:
    return cls(
        name,
        lambda: example_robot_urdf("ur_description/urdf/ur5_robot.urdf"),
        "base_link",
        "tool0",
        home=ur5.UR5_HOME,
        description="a broken example",
    )


CONTRACT = AdapterContract()


def test_limits_in_degrees_fail_the_si_units_clause() -> None:
    """Limits given in degrees fail 'limits in SI units' with the radians to use; FK agrees."""
    adapter = _degrees_adapter()
    with pytest.raises(ContractFailure, match=r"clause 'limits in SI units' .* look like degrees"):
        CONTRACT.test_limits_are_finite_ordered_and_in_si_units(adapter)
    CONTRACT.test_fk_agrees_with_the_jacobian(adapter)


def test_wrong_tool_frame_fails_the_ik_round_trip() -> None:
    """A closed form for another tool frame fails 'IK round trip' (x/100 reached)."""
    adapter = _WrongToolFrame()
    with pytest.raises(ContractFailure, match=r"clause 'IK round trip' .* got \d+/100"):
        CONTRACT.test_ik_round_trip_on_random_reachable_poses(adapter)
    CONTRACT.test_joint_names_are_unique(adapter)


def test_an_executor_that_ignores_limits_fails_the_refusal_clause() -> None:
    """An executor without the limit check fails 'executor refuses out-of-limit trajectories'."""
    adapter = _ur5_like(_LimitIgnoringExecutorAdapter, "ur5_no_limits")
    with pytest.raises(
        ContractFailure, match="clause 'executor refuses out-of-limit trajectories'"
    ):
        CONTRACT.test_executor_refuses_out_of_limit_trajectories(adapter)
    CONTRACT.test_executor_reaches_a_commanded_configuration(adapter)


def test_ik_returning_out_of_limit_joints_fails_the_limits_clause() -> None:
    """An IK that skips the template's contract fails 'IK never leaves the limits'."""
    adapter = _OutOfLimitIK()
    with pytest.raises(ContractFailure, match="clause 'IK never leaves the limits'"):
        CONTRACT.test_ik_round_trip_on_random_reachable_poses(adapter)


def test_a_missing_capability_is_skipped_with_the_reason() -> None:
    """An adapter without 'pybullet' skips the executor-model clause, saying why."""

    class NoSimulator(UR5Adapter):
        def capabilities(self) -> frozenset[str]:
            return frozenset({"orientation"})

    with pytest.raises(pytest.skip.Exception, match="does not declare the capability 'pybullet'"):
        CONTRACT.test_fk_agrees_with_the_executor_model(NoSimulator())


def test_registration_check_rejects_a_broken_plugin_with_the_fix() -> None:
    """A plugin providing the degrees adapter is reported at load with the fix; others load."""

    class Plugin:
        @hookimpl
        def robobasis_adapters(self) -> list[RobotAdapter]:
            return [_degrees_adapter()]

    loaded = load_plugins(extra=[Plugin()])
    failure = next(f for f in loaded.failures if f.name == "hp3jc_degrees")
    assert "look like degrees: give radians" in failure.reason
    assert "hp3jc_degrees" not in loaded.adapters and "ur5" in loaded.adapters


def test_contract_command_runs_the_suite_on_an_installed_adapter() -> None:
    """`robobasis contract ur5` runs every clause and prints the summary, with robobasis's
    own pytest plugin only: the environment's entry-point plugins (here the dev extra's
    hypothesis and anyio) are not loaded, and the variable that keeps them out is restored."""
    from importlib import metadata

    installed = {e.value.split(":")[0] for e in metadata.entry_points(group="pytest11")}
    assert installed  # the check below means something
    probe = (
        "import os, sys\n"
        "from robobasis.cli import main\n"
        "code = main(['contract', 'ur5'])\n"
        f"print('loaded:', sorted(m for m in {sorted(installed)!r} if m in sys.modules))\n"
        "print('variable:', os.environ.get('PYTEST_DISABLE_PLUGIN_AUTOLOAD'))\n"
        "sys.exit(code)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "contract of adapter 'ur5':" in done.stdout
    assert done.stdout.count("PASSED") == 14
    assert "loaded: []" in done.stdout and "variable: None" in done.stdout


def _with_override(monkeypatch: pytest.MonkeyPatch, name: str, broken: Any) -> None:
    """The contract's behaviors, with a plugin overriding behavior name by broken for ur5."""
    from robobasis.core.framework.behaviors_registry import Behaviors

    from robobasis.testing import contract

    class Plugin:
        @hookimpl
        def robobasis_behavior_override(self, adapter: RobotAdapter, behavior: Any) -> Any:
            return broken if adapter.name == "ur5" and behavior.name == name else None

    loaded = load_plugins(extra=[Plugin()])
    monkeypatch.setattr(contract, "_behaviors", lambda: Behaviors(loaded.behaviors, loaded.manager))


def test_an_align_that_misses_fails_the_behavior_clause(monkeypatch: pytest.MonkeyPatch) -> None:
    """An align override that stops 2 cm short fails 'align matches the reference'."""
    from robobasis.behaviors import Align

    class ShortAlign(Align):
        def _run(self, robot: Any, world: Any, inputs: Any) -> Any:
            return super()._run(robot, world, inputs.model_copy(update={"standoff": 0.07}))

    _with_override(monkeypatch, "align", ShortAlign())
    with pytest.raises(
        ContractFailure, match=r"clause 'align matches the reference' .* 20\.0\d+ mm off"
    ):
        CONTRACT.test_each_basis_behavior_runs_and_matches_the_reference(ur5.UR5Adapter())


def test_a_find_that_answers_wrong_fails_the_behavior_clause(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A find_colored_object override that looks for green finds nothing: the clause fails."""
    from robobasis.behaviors import FindColoredObject

    class GreenFind(FindColoredObject):
        def _run(self, robot: Any, world: Any, inputs: Any) -> Any:
            return super()._run(robot, world, inputs.model_copy(update={"color": "green"}))

    _with_override(monkeypatch, "find_colored_object", GreenFind())
    with pytest.raises(ContractFailure, match="clause 'find_colored_object matches the reference'"):
        CONTRACT.test_each_basis_behavior_runs_and_matches_the_reference(ur5.UR5Adapter())
