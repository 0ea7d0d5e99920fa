"""The simulated world: the robot under ideal gravity compensation, other bodies under
gravity, checked against pybullet doing both the long way."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest
from robobasis.core.execution.pybullet_world import GRAVITY, PybulletWorld
from robobasis.core.framework.registry import RobotRegistry


def _joints_with_weights_cancelled(world: PybulletWorld, commands: np.ndarray) -> np.ndarray:
    """The oracle: the same world with gravity on and each robot link's weight applied
    upward at its centre of mass before every step (what a compensating controller does)."""
    c, body = world.client, world.body
    p.setGravity(0, 0, -GRAVITY, physicsClientId=c)
    links = [
        (i, mass * GRAVITY)
        for i in range(p.getNumJoints(body, physicsClientId=c))
        if (mass := p.getDynamicsInfo(body, i, physicsClientId=c)[0]) > 0
    ]
    out = []
    for q in commands:
        world.command(q, np.zeros(len(q)))
        for link, weight in links:
            centre = p.getLinkState(body, link, physicsClientId=c)[0]
            p.applyExternalForce(
                body, link, [0, 0, weight], centre, p.WORLD_FRAME, physicsClientId=c
            )
        p.stepSimulation(physicsClientId=c)
        out.append(world.joints()[0])
    return np.array(out)


def test_the_robot_moves_as_with_its_weight_cancelled_link_by_link(
    registry: RobotRegistry,
) -> None:
    """300 steps of position control on the UR5: the joints equal, to 1e-9 rad, those of the
    same commands with gravity on and every link's weight cancelled at its centre of mass."""
    robot = registry.robot("ur5")
    home = robot.adapter.home_configuration(robot.model)
    commands = home + np.linspace(0, 1, 300)[:, None] * np.array([0.5, -0.4, 0.3, 0.6, -0.5, 0.4])
    ours, oracle = (PybulletWorld(robot.model, pin.SE3.Identity()) for _ in range(2))
    try:
        ours.set_joints(home)
        oracle.set_joints(home)
        measured = []
        for q in commands:
            ours.command(q, np.zeros(len(q)))
            ours.step()
            measured.append(ours.joints()[0])
        expected = _joints_with_weights_cancelled(oracle, commands)
    finally:
        ours.close()
        oracle.close()
    assert np.abs(np.array(measured) - expected).max() < 1e-9
    assert np.abs(expected[-1] - commands[-1]).max() < 0.05  # it did move along


def _drop(client: int, steps: int, each_step: Callable[[], object]) -> tuple[float, float]:
    """How far a free 1 kg sphere and a static one at 5 m fall in `steps` steps."""
    shape = p.createCollisionShape(p.GEOM_SPHERE, radius=0.02, physicsClientId=client)
    free = p.createMultiBody(1.0, shape, basePosition=[2, 0, 5], physicsClientId=client)
    fixed = p.createMultiBody(0.0, shape, basePosition=[-2, 0, 5], physicsClientId=client)
    for _ in range(steps):
        each_step()
    height = [
        p.getBasePositionAndOrientation(b, physicsClientId=client)[0][2] for b in (free, fixed)
    ]
    return 5 - height[0], 5 - height[1]


def test_a_body_with_mass_added_to_the_world_falls_under_gravity(
    registry: RobotRegistry,
) -> None:
    """A free sphere added beside the robot falls exactly as in a pybullet world with
    gravity on (the oracle; about 0.2 m in 0.2 s); a static one stays."""
    robot = registry.robot("ur5")
    world = PybulletWorld(robot.model, pin.SE3.Identity(), time_step=1e-3)
    oracle = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -GRAVITY, physicsClientId=oracle)
        p.setTimeStep(1e-3, physicsClientId=oracle)
        ours = _drop(world.client, 200, world.step)
        expected = _drop(oracle, 200, lambda: p.stepSimulation(physicsClientId=oracle))
    finally:
        world.close()
        p.disconnect(oracle)
    assert 0.15 < expected[0] < 0.2 and expected[1] == 0.0
    assert abs(ours[0] - expected[0]) < 1e-9 and ours[1] == 0.0


def test_in_a_fixed_scene_the_bodies_found_on_entry_fall_as_before(
    registry: RobotRegistry,
) -> None:
    """Inside fixed_scene (one look at the bodies, on entry) a free sphere falls exactly as
    in a pybullet world with gravity on; a static one stays."""
    robot = registry.robot("ur5")
    world = PybulletWorld(robot.model, pin.SE3.Identity(), time_step=1e-3)
    oracle = p.connect(p.DIRECT)

    def fixed_steps() -> None:
        with world.fixed_scene():
            for _ in range(200):
                world.step()

    try:
        p.setGravity(0, 0, -GRAVITY, physicsClientId=oracle)
        p.setTimeStep(1e-3, physicsClientId=oracle)
        ours = _drop(world.client, 1, fixed_steps)
        expected = _drop(oracle, 200, lambda: p.stepSimulation(physicsClientId=oracle))
    finally:
        world.close()
        p.disconnect(oracle)
    assert 0.15 < expected[0] < 0.2
    assert abs(ours[0] - expected[0]) < 1e-9 and ours[1] == 0.0


def test_the_float_readings_equal_the_array_readings(registry: RobotRegistry) -> None:
    """servo's reading (what the servo loop checks) gives joints()'s numbers as Python
    floats."""
    robot = registry.robot("ur5")
    world = PybulletWorld(robot.model, pin.SE3.Identity(), time_step=1e-3)
    try:
        q = robot.adapter.home_configuration(robot.model)
        world.set_joints(q)
        for _ in range(50):
            states = world.servo((q + 0.3).tolist(), [0.0] * len(q))
        positions = [s[0] for s in states]
        velocities = [s[1] for s in states]
        as_arrays = world.joints()
    finally:
        world.close()
    assert all(type(x) is float for x in positions + velocities)
    assert positions == as_arrays[0].tolist() and velocities == as_arrays[1].tolist()
    assert np.abs(velocities).max() > 0.01  # it was moving


def test_the_fixed_scene_servo_is_the_servo(registry: RobotRegistry) -> None:
    """The servo cycle a fixed scene hands its loop (bound once where there is nothing to
    lock or weigh) reads, step for step, what servo reads from the same state on the same
    commands; with a free body to weigh, or in a world class that changes a part of the
    cycle (as the fault tests' worlds do), the loop gets servo itself."""

    class Stepping(PybulletWorld):
        def step(self) -> None:
            super().step()

    stepping = Stepping(registry.robot("ur5").model, pin.SE3.Identity(), time_step=1e-3)
    try:
        with stepping.fixed_scene() as servo:
            assert servo == stepping.servo
    finally:
        stepping.close()
    robot = registry.robot("ur5")
    world = PybulletWorld(robot.model, pin.SE3.Identity(), time_step=1e-3)
    q = robot.adapter.home_configuration(robot.model)
    commands = [(q + 0.4 * np.sin(k / 60.0)).tolist() for k in range(300)]
    zero = [0.0] * len(q)
    try:
        world.set_joints(q)
        with world.fixed_scene() as servo:
            assert servo != world.servo  # the bound cycle, under test here
            bound = [servo(c, zero) for c in commands]
        world.set_joints(q)
        method = [world.servo(c, zero) for c in commands]
        body = p.createMultiBody(
            baseMass=1.0,
            baseCollisionShapeIndex=p.createCollisionShape(
                p.GEOM_SPHERE, radius=0.05, physicsClientId=world.client
            ),
            basePosition=[2.0, 0.0, 1.0],
            physicsClientId=world.client,
        )
        with world.fixed_scene() as servo:
            assert servo == world.servo  # a body to weigh: the method, which weighs it
        p.removeBody(body, physicsClientId=world.client)
    finally:
        world.close()
    assert bound == method
    assert max(abs(s[1]) for states in method for s in states) > 0.1  # it was moving


@pytest.mark.parametrize("merged", [True, False], ids=["merged", "every link"])
def test_locked_joints_are_fixed_and_every_link_sits_where_pinocchio_puts_it(
    registry: RobotRegistry, merged: bool
) -> None:
    """Baxter's locked joints (the other arm, the head, the fingers) are fixed joints in
    the simulation, with no motor to hold them, and its arm joints the only revolute ones
    driven. At a random arm configuration every link of the body, and the tool, sit
    relative to the base where Pinocchio's model of the whole URDF (locked joints at their
    values) puts them: with the fixed links merged, a link per arm joint; without, all 56."""
    robot = registry.robot("baxter")
    model = robot.model
    world = PybulletWorld(model, pin.SE3.Identity(), time_step=1e-3, merge_fixed_links=merged)
    q = model.random_configuration(np.random.default_rng(3))
    try:
        c = world.client
        info = [
            p.getJointInfo(world.body, i, physicsClientId=c)
            for i in range(p.getNumJoints(world.body, physicsClientId=c))
        ]
        kinds = {joint[1].decode(): joint[2] for joint in info}
        world.set_joints(q)
        frames = {
            name: pin.XYZQUATToSE3(
                np.array([*state[4], *state[5]])  # the link frame, not the inertial one
            )
            for i, name in world.link_names.items()
            if (
                state := p.getLinkState(
                    world.body, i, computeForwardKinematics=True, physicsClientId=c
                )
            )
        }
        frames["tool"] = world.tool_pose()
        base = world.world_T_base * model.root_T_base.inverse()  # where the URDF root is
    finally:
        world.close()
    assert all(kinds[j] == p.JOINT_REVOLUTE for j in model.joint_names)
    if merged:
        assert sorted(kinds) == sorted(model.joint_names)
    else:
        assert all(kinds[j] == p.JOINT_FIXED for j in model.locked_joints)
        assert len(frames) == 57
    full = pin.buildModelFromXML(model.urdf_xml)
    data = full.createData()
    values = pin.neutral(full)
    arm = dict(zip(model.joint_names, q.tolist(), strict=True))
    for name, value in {**model.locked_joints, **arm}.items():
        values[full.joints[full.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(full, data, values)
    for name, placement in frames.items():
        expected = data.oMf[full.getFrameId(model.tool_frame if name == "tool" else name)]
        error = base.actInv(placement).homogeneous - expected.homogeneous
        assert np.abs(error).max() < 1e-6, name


def test_a_contact_on_a_merged_link_names_the_link_it_touches(registry: RobotRegistry) -> None:
    """A small box at the tip of Baxter's right finger touches the merged link that carries
    the hand (right_wrist); the contact is named by the finger link itself, as the world
    with every link (pybullet's own verdict, the oracle) names it."""
    robot = registry.robot("baxter")
    names = []
    for merged in (False, True):
        world = PybulletWorld(robot.model, pin.SE3.Identity(), merge_fixed_links=merged)
        try:
            c = world.client
            world.set_joints(robot.home)
            if not merged:  # the box goes where the finger tip is, found on every link
                tip = next(i for i, n in world.link_names.items() if n == "r_gripper_l_finger_tip")
                at = p.getLinkState(
                    world.body, tip, computeForwardKinematics=True, physicsClientId=c
                )[4]
            box = p.createMultiBody(
                0.0,
                p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.004] * 3, physicsClientId=c),
                basePosition=at,
                physicsClientId=c,
            )
            p.performCollisionDetection(physicsClientId=c)
            contacts = world.unexpected_contacts()
            assert contacts and all(other == box for _, other in contacts)
            names.append({world.contact_names(contact)[0] for contact in set(contacts)})
            if merged:
                assert {world.link_names[link] for link, _ in contacts} == {"right_wrist"}
        finally:
            world.close()
    every_link, merged_names = names
    assert merged_names <= every_link and "right_wrist" not in merged_names
