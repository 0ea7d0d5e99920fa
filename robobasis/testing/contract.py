"""The clauses of the adapter contract, as one pytest class with one required fixture.

Each clause is a test whose name says what it checks, and takes only the `adapter` fixture,
so that a clause can also be called directly. A failure names the clause, the adapter, the
expected against the actual value with units, and a hint. A clause that needs a capability
the adapter does not declare is skipped with the reason, never passed.
"""

from __future__ import annotations

import functools
import threading
import time
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from robobasis.core.execution.errors import ExecutorError, MotionStopped, TrajectoryRefused
from robobasis.core.execution.trajectory import JointTrajectory, time_parameterize
from robobasis.core.framework.adapter import ADAPTER_API_VERSION, RobotAdapter
from robobasis.core.framework.adapter_checks import limits_problems
from robobasis.core.framework.behaviors_registry import Behaviors
from robobasis.core.framework.plugins import load_plugins
from robobasis.core.framework.robot import Robot
from robobasis.core.kinematics.frames import matrix_to_quaternion_xyzw
from robobasis.core.kinematics.ik import IKOptions
from robobasis.schemas.plugins_config import RobotConfig
from robobasis.testing.collision_oracle import self_collision_agreement

IK_SAMPLES = 100
IK_SUCCESS = 0.99
TOLERANCE_M = 1e-4
"""Behavior outcomes must end within this of the reference (m)."""
ALIGN_STANDOFF = 0.05
"""How far before the part align stops in the clause (m)."""
CUBE_HALF = 0.02
"""Half the side of the red cube whose cloud find_colored_object gets (m)."""
FIND_TOLERANCE_M = 3e-3
"""find_colored_object's centre of 400 points spread over a 4 cm cube: its sampling error
is about 0.6 mm per axis, so 3 mm is five standard deviations."""


class ContractFailure(AssertionError):
    """A clause of the contract does not hold."""


def fail(clause: str, adapter: RobotAdapter, expected: str, actual: str, hint: str) -> None:
    """Fail a clause with a message a plugin author can act on."""
    raise ContractFailure(
        f"contract clause '{clause}' fails for adapter '{adapter.name}': expected {expected}, "
        f"got {actual}. Hint: {hint}"
    )


@functools.cache
def _behaviors() -> Behaviors:
    loaded = load_plugins()
    return Behaviors(loaded.behaviors, loaded.manager)


def _stop_from_another_thread(robot: Robot, goal: Any) -> tuple[BaseException | None, float]:
    """Run a slow motion to goal in a worker thread and stop() it from this one once the
    robot has covered a tenth of the way; returns what execute raised (None: it finished)
    and how far (rad) the robot is from goal at the end."""
    start = robot.state().joints
    trajectory = time_parameterize(
        np.linspace(start, goal, 20), robot.model.limits, speed_scale=0.05
    )
    raised: list[BaseException | None] = [None]

    def move() -> None:
        try:
            robot.executor.execute(trajectory)
        except BaseException as exc:
            raised[0] = exc

    worker = threading.Thread(target=move, daemon=True)
    worker.start()
    way = float(np.abs(goal - start).max())
    while worker.is_alive():
        moved = float(np.abs(robot.executor.state().positions - start).max())
        if moved > 0.1 * way:
            break
        time.sleep(0.002)
    robot.executor.stop()
    worker.join(30.0)
    return raised[0], float(np.abs(robot.state().joints - goal).max())


def _robot(adapter: RobotAdapter) -> Robot:
    """A fresh robot of the adapter at the world origin, connected at home."""
    robot = Robot(adapter.name, adapter, RobotConfig(adapter=adapter.name))
    robot.connect()
    return robot


def _needs(adapter: RobotAdapter, capability: str) -> None:
    if capability not in adapter.capabilities():
        pytest.skip(f"adapter '{adapter.name}' does not declare the capability '{capability}'")


class AdapterContract:
    """Subclass in a test module and provide the `adapter` fixture."""

    @pytest.fixture
    def adapter(self) -> RobotAdapter:
        raise NotImplementedError("provide an `adapter` fixture returning your RobotAdapter")

    # metadata and limits -------------------------------------------------------------------

    def test_declares_metadata_and_api_version(self, adapter: RobotAdapter) -> None:
        if adapter.api_version != ADAPTER_API_VERSION:
            fail(
                "metadata",
                adapter,
                f"api_version {ADAPTER_API_VERSION}",
                str(adapter.api_version),
                "write the adapter for this robobasis's adapter API",
            )
        if not adapter.description:
            fail("metadata", adapter, "a description", "an empty one", "say which robot this is")

    def test_joint_names_are_unique(self, adapter: RobotAdapter) -> None:
        names = adapter.model().joint_names
        if len(set(names)) != len(names):
            fail(
                "joint names unique",
                adapter,
                "distinct names",
                str(names),
                "rename the repeated joints",
            )

    def test_limits_are_finite_ordered_and_in_si_units(self, adapter: RobotAdapter) -> None:
        problems = limits_problems(adapter.model())
        if problems:
            fail(
                "limits in SI units",
                adapter,
                "finite, ordered limits in rad and rad/s",
                "; ".join(problems),
                "URDF limits are radians and rad/s; convert degrees at the edge",
            )

    # collision -----------------------------------------------------------------------------

    def test_collision_model_covers_the_robot_and_agrees_with_pybullet(
        self, adapter: RobotAdapter
    ) -> None:
        _needs(adapter, "pybullet")
        robot = _robot(adapter)
        missing = robot.collision_geometry.missing
        if missing:
            fail(
                "collision shapes",
                adapter,
                "a <collision> on every moving link that has mass",
                f"none on {', '.join(missing)}",
                "add collision geometry to the URDF (a primitive is enough)",
            )
        hit = robot.collision_checker().contact(robot.home)
        if hit is not None:
            fail(
                "collision-free home",
                adapter,
                "home clear of the robot itself and the floor by the padding",
                str(hit),
                "pick another home, or list a pair the design makes touch in allowed_collisions",
            )
        result = self_collision_agreement(robot)
        share = (result.agreed + result.base_hull) / max(result.checked, 1)
        if result.worst is not None or share < 0.99:
            fail(
                "collision verdicts agree with pybullet",
                adapter,
                "the same verdict as pybullet's closest-point query on 99 % of link pairs",
                f"{share:.1%} (first disagreement: {result.worst})",
                "check the URDF's collision meshes and their scale",
            )

    # kinematics ----------------------------------------------------------------------------

    def test_fk_agrees_with_the_jacobian(self, adapter: RobotAdapter) -> None:
        model = adapter.model()
        rng = np.random.default_rng(0)
        for _ in range(5):
            q = model.random_configuration(rng)
            gaps = np.abs(model.jacobian(q) - model.numeric_jacobian(q)).max(axis=0)
            worst = int(np.argmax(gaps))
            if gaps[worst] > 1e-5:
                fail(
                    "FK agrees with the Jacobian",
                    adapter,
                    "column differences < 1e-5 (m/rad, rad/rad)",
                    f"{gaps[worst]:.3g} at joint {model.joint_names[worst]}",
                    "check joint axes and the base frame",
                )

    def test_fk_agrees_with_the_executor_model(self, adapter: RobotAdapter) -> None:
        _needs(adapter, "pybullet")
        from robobasis.core.execution.pybullet_world import PybulletWorld

        model = adapter.model()
        world = PybulletWorld(model, pin.SE3.Identity())
        try:
            rng = np.random.default_rng(1)
            try:
                world.check_kinematics([model.random_configuration(rng) for _ in range(5)])
            except ExecutorError as exc:
                fail(
                    "FK agrees with the executor's model",
                    adapter,
                    "the simulator's tool pose = FK (1e-6 m)",
                    str(exc),
                    "load the same URDF, and make the tool frame a link",
                )
        finally:
            world.close()

    def test_ik_round_trip_on_random_reachable_poses(self, adapter: RobotAdapter) -> None:
        model = adapter.model()
        # the solver the behaviors get, with the default options: bounded by attempts
        # (IKOptions.max_attempts), not by the clock, so that a solver that needs 40 ms for a
        # pose (the UR10 of docs/adding-a-robot.md) passes on a loaded CI machine too
        ik = adapter.make_ik_solver(model)
        rng = np.random.default_rng(2)
        solved = 0
        for _ in range(IK_SAMPLES):
            target = model.fk(model.random_configuration(rng))
            result = (
                ik.solve_pose(target, model.random_configuration(rng))
                if "orientation" in adapter.capabilities()
                else ik.solve_position(target.translation, model.random_configuration(rng))
            )
            if not model.within_limits(result.joints):
                fail(
                    "IK never leaves the limits",
                    adapter,
                    "joints inside the limits",
                    "; ".join(model.limit_violations(result.joints)),
                    "derive the solver from IKSolver (its template enforces the limits)",
                )
            reached = model.fk(result.joints)
            if (
                result.success
                and np.linalg.norm(reached.translation - target.translation) < TOLERANCE_M
            ):
                solved += 1
        if solved < IK_SUCCESS * IK_SAMPLES:
            fail(
                "IK round trip",
                adapter,
                f">= {IK_SUCCESS:.0%} of {IK_SAMPLES} poses reached within 0.1 mm",
                f"{solved}/{IK_SAMPLES}",
                "check that the solver works in the model's base and tool frames",
            )

    def test_ik_reports_unreachable_targets_as_failures(self, adapter: RobotAdapter) -> None:
        model = adapter.model()
        ik = adapter.make_ik_solver(model, IKOptions(time_budget=0.01))
        far = pin.SE3(np.eye(3), np.array([10.0, 0.0, 0.0]))
        result = ik.solve_position(far.translation)
        if result.success or not result.reason.startswith("unreachable"):
            fail(
                "IK reports unreachable targets",
                adapter,
                "success False with reason 'unreachable'",
                f"success {result.success}, reason {result.reason!r}",
                "return a failed IKResult, never raise",
            )

    # executor ------------------------------------------------------------------------------

    def test_executor_lifecycle(self, adapter: RobotAdapter) -> None:
        robot = Robot(adapter.name, adapter, RobotConfig(adapter=adapter.name))
        executor = robot.executor
        executor.stop()  # idempotent, even before connect
        trajectory = time_parameterize(np.array([robot.home, robot.home]), robot.model.limits)
        try:
            executor.execute(trajectory)
        except ExecutorError:
            pass
        else:
            fail(
                "executor lifecycle",
                adapter,
                "ExecutorError before connect",
                "the trajectory ran",
                "derive from Executor: its template refuses to move before connect",
            )
        executor.connect(robot.home)
        executor.stop()
        executor.stop()
        executor.disconnect()

    def test_executor_reaches_a_commanded_configuration(self, adapter: RobotAdapter) -> None:
        robot = _robot(adapter)
        lim = robot.model.limits
        goal = (
            robot.home
            + 0.2 * ((lim.lower + lim.upper) / 2 - robot.home)
            + 0.05 * (lim.upper - lim.lower)
        )
        goal = np.minimum(np.maximum(goal, lim.lower), lim.upper)
        trajectory = time_parameterize(np.linspace(robot.home, goal, 20), lim)
        robot.executor.execute(trajectory)
        gap = float(np.abs(robot.state().joints - goal).max())
        if gap > 1e-4:
            fail(
                "executor reaches the commanded configuration",
                adapter,
                "joints within 1e-4 rad",
                f"{gap:.3g} rad away",
                "follow the trajectory to its last waypoint and settle",
            )

    def test_executors_honour_stop_from_another_thread(self, adapter: RobotAdapter) -> None:
        """stop() from another thread ends a motion early and holds the robot at rest there,
        connected, on every executor the adapter may run (the kinematic one in real time)."""
        loaded = load_plugins()
        names = {"kinematic": {"real_time": True}}
        if "pybullet" in adapter.capabilities():
            names["pybullet"] = {}
        names.update({name: {} for name in adapter.executor_factories()})
        for name, options in names.items():
            config = RobotConfig(adapter=adapter.name, executor=name, executor_options=options)
            robot = Robot(adapter.name, adapter, config, loaded.executors)
            robot.connect()
            try:
                lim = robot.model.limits
                goal = robot.home + 0.3 * (
                    np.clip(robot.home + 1.0, lim.lower, lim.upper) - robot.home
                )
                raised, left = _stop_from_another_thread(robot, goal)
                at_rest = float(np.abs(robot.executor.state().velocities).max())
                if not isinstance(raised, MotionStopped) or left < 1e-3 or at_rest > 1e-3:
                    fail(
                        "executors honour stop() from another thread",
                        adapter,
                        f"the {name} executor raising MotionStopped short of the goal, at rest",
                        f"{type(raised).__name__ if raised else 'the motion finishing'}, "
                        f"{left:.3g} rad from the goal, moving at {at_rest:.3g} rad/s",
                        "call Executor._check_stop once per control period in _run",
                    )
                if not robot.executor.connected or robot.executor.moving:
                    fail(
                        "executors honour stop() from another thread",
                        adapter,
                        f"the {name} executor connected and idle after the stop",
                        f"connected={robot.executor.connected}, moving={robot.executor.moving}",
                        "a stop is not a fault: hold the robot, keep the connection",
                    )
            finally:
                robot.executor.disconnect()

    def test_executor_refuses_out_of_limit_trajectories(self, adapter: RobotAdapter) -> None:
        robot = _robot(adapter)
        lim = robot.model.limits
        beyond = robot.home.copy()
        beyond[0] = lim.upper[0] + 0.5
        positions = np.linspace(robot.home, beyond, 10)
        trajectory = JointTrajectory(
            np.linspace(0.0, 100.0, 10), positions, np.zeros_like(positions)
        )
        try:
            robot.executor.execute(trajectory)
        except TrajectoryRefused:
            moved = float(np.abs(robot.state().joints - robot.home).max())
            if moved > 1e-9:
                fail(
                    "executor refuses out-of-limit trajectories",
                    adapter,
                    "no motion after a refusal",
                    f"moved {moved:.3g} rad",
                    "check before moving",
                )
            return
        fail(
            "executor refuses out-of-limit trajectories",
            adapter,
            "TrajectoryRefused",
            f"it ran to {robot.model.joint_names[0]} = {robot.state().joints[0]:.4f} rad "
            f"(limit {lim.upper[0]:.4f})",
            "never clip or skip the limit check; derive from Executor",
        )

    # behaviors -----------------------------------------------------------------------------

    def test_each_basis_behavior_runs_and_matches_the_reference(
        self, adapter: RobotAdapter
    ) -> None:
        robot = _robot(adapter)
        behaviors = _behaviors()
        rng = np.random.default_rng(3)
        lim = robot.model.limits
        q = robot.home + 0.1 * rng.uniform(lim.lower - robot.home, lim.upper - robot.home)
        # the reference is reachable by construction: the pose of a configuration near home
        pose = robot.fk_world(np.minimum(np.maximum(q, lim.lower), lim.upper))
        target = pose.translation
        orientation: Any = "free"
        if "orientation" in adapter.capabilities():
            orientation = matrix_to_quaternion_xyzw(pose.rotation).tolist()
        reach = behaviors.for_robot("reach", robot).run(
            robot,
            None,
            {"target_position": target.tolist(), "orientation": orientation, "path": "joint"},
        )
        if reach.status != "succeeded" or reach.position_error > TOLERANCE_M:
            fail(
                "reach matches the reference",
                adapter,
                f"succeeded within {TOLERANCE_M * 1e3} mm of the target",
                f"{reach.status} ({reach.reason}: {reach.message})",
                "check the IK and the executor",
            )
        home = behaviors.for_robot("home", robot).run(robot, None, {})
        if home.status != "succeeded" or not np.allclose(
            robot.state().joints, robot.home, atol=1e-6
        ):
            fail(
                "home matches the reference",
                adapter,
                "the home configuration",
                f"{home.status} ({home.message})",
                "home_configuration must lie inside the limits",
            )
        self._align_and_find(robot, behaviors, pose, rng)
        points = rng.uniform(-0.3, 0.3, size=(6, 3))
        calibrate = behaviors.for_robot("calibrate", robot).run(
            robot,
            None,
            {
                "observations": [
                    {"camera_position": p.tolist(), "tool_position": p.tolist()} for p in points
                ]
            },
        )
        if calibrate.status != "succeeded" or calibrate.rms > 1e-9:
            fail(
                "calibrate matches the reference",
                adapter,
                "an exact identity fit",
                f"{calibrate.status}",
                "calibrate must not depend on the robot's kinematics",
            )

    @staticmethod
    def _align_and_find(
        robot: Robot, behaviors: Behaviors, pose: pin.SE3, rng: np.random.Generator
    ) -> None:
        """align and find_colored_object on a scene placed in the robot's own workspace: a
        part 5 cm ahead of the reference tool pose, approached along the tool's z axis (so
        the reference pose is the aligned one), and a red cube's cloud at that pose."""
        z, p = pose.rotation[:, 2], pose.translation
        if "orientation" in robot.adapter.capabilities():
            align = behaviors.for_robot("align", robot).run(
                robot,
                None,
                {
                    "object_id": "contract_part",
                    "object_pose": {"position": (p + ALIGN_STANDOFF * z).tolist()},
                    "approach_direction": z.tolist(),
                    "standoff": ALIGN_STANDOFF,
                },
            )
            reached = robot.state().tool_in_world
            off = float(np.linalg.norm(reached.translation - p))
            if (
                align.status != "succeeded"
                or off > TOLERANCE_M
                or reached.rotation[:, 2] @ z < 0.999
            ):
                fail(
                    "align matches the reference",
                    adapter=robot.adapter,
                    expected=f"the tool {ALIGN_STANDOFF * 1e3:.0f} mm before the part, z along "
                    "the approach",
                    actual=f"{align.status} ({align.reason}: {align.message}), "
                    f"{off * 1e3:.3f} mm off",
                    hint="check the IK and the tool frame's z axis (the approach axis)",
                )
        cube = p + rng.uniform(-CUBE_HALF, CUBE_HALF, size=(400, 3))
        clutter = p + rng.uniform(-0.3, 0.3, size=(600, 3))
        cloud = np.vstack(
            [
                np.hstack([cube, np.tile([220.0, 20.0, 20.0], (len(cube), 1))]),
                np.hstack([clutter, rng.uniform(90.0, 140.0, size=(len(clutter), 3))]),
            ]
        )
        found = behaviors.for_robot("find_colored_object", robot).run(
            robot, None, {"cloud": cloud.tolist(), "color": "red", "camera_pose": {}}
        )
        error = (
            np.inf
            if found.position_world is None
            else float(np.linalg.norm(np.asarray(found.position_world) - p))
        )
        if found.status != "succeeded" or error > FIND_TOLERANCE_M:
            fail(
                "find_colored_object matches the reference",
                adapter=robot.adapter,
                expected=f"the red cube within {FIND_TOLERANCE_M * 1e3:.0f} mm",
                actual=f"{found.status} ({found.reason}: {found.message}), {error * 1e3:.2f} mm",
                hint="a find_colored_object override must keep the reference's answer",
            )

    def test_a_behavior_override_keeps_the_input_and_outcome_types(
        self, adapter: RobotAdapter
    ) -> None:
        robot = Robot(adapter.name, adapter, RobotConfig(adapter=adapter.name))
        behaviors = _behaviors()
        for name in behaviors.names:
            try:
                behavior = behaviors.for_robot(name, robot)
            except Exception as exc:  # PluginError names the mismatch
                fail(
                    "override keeps the types",
                    adapter,
                    "overrides with the shared input and outcome models",
                    str(exc),
                    "an override takes the behavior's input model and returns its outcome model",
                )
            base: Any = behaviors.get(name)
            if (behavior.input_model, behavior.outcome_model) != (
                base.input_model,
                base.outcome_model,
            ):
                fail(
                    "override keeps the types",
                    adapter,
                    base.input_model.__name__,
                    behavior.input_model.__name__,
                    "keep the shared models",
                )
