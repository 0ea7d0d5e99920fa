"""One pybullet simulation (DIRECT, headless) holding a robot at its world pose.

The robot body is the same URDF text the kinematic model was built from (package:// meshes
already resolved to absolute paths, so the file loads from anywhere), its locked joints
fixed at their values (`with_joints_fixed`) and, by default, its fixed links merged into
the links that carry them. Poses are read from link frames (getLinkState indices 4 and 5),
not inertial frames, and checked against Pinocchio when the world is built.
"""

from __future__ import annotations

import contextlib
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike
from robobasis.core._pybullet import p, silenced
from robobasis.core.execution._merged_links import carried_links, touching_link
from robobasis.core.execution.errors import ExecutorError
from robobasis.core.kinematics.frames import (
    FloatArray,
    matrix_to_quaternion_xyzw,
    quaternion_xyzw_to_matrix,
)
from robobasis.core.kinematics.model import RobotModel
from robobasis.core.kinematics.urdf_text import with_joints_fixed, with_negligible_inertials

JointStates = tuple[tuple[float, float, tuple[float, ...], float], ...]
"""pybullet's joint reading: (position, velocity, reaction wrench, motor torque) per joint."""
Servo = Callable[[list[float], list[float]], JointStates]
"""One servo cycle: command (positions, velocities), one step, the joints measured after."""

GRAVITY = 9.81
_CYCLE = ("servo", "command", "step", "joint_states")
"""The methods a servo cycle goes through: a subclass changing one gets the cycle unbound."""
FK_TOLERANCE = 1e-6
"""Largest disagreement (m) between pybullet's and Pinocchio's tool position at connect."""


def pose_to_pybullet(pose: pin.SE3) -> tuple[list[float], list[float]]:
    """(position, quaternion xyzw) lists, as pybullet takes them."""
    return pose.translation.tolist(), matrix_to_quaternion_xyzw(pose.rotation).tolist()


class PybulletWorld:
    """A DIRECT pybullet client with one robot loaded at world_T_base.

    merge_fixed_links: each link fixed to another merged into it (pybullet's
    URDF_MERGE_FIXED_LINKS), leaving a link per moving joint, its shapes and mass those of
    every link it carries: the same rigid bodies in fewer links, a step on Baxter (56 links,
    7 moving) 27 us against 76 us. False keeps every URDF link, for checks made link by
    link (robobasis.testing.collision_oracle)."""

    def __init__(
        self,
        model: RobotModel,
        world_T_base: pin.SE3,
        *,
        time_step: float = 1e-3,
        merge_fixed_links: bool = True,
    ) -> None:
        self.model = model
        self.world_T_base = world_T_base
        self.time_step = time_step
        self.merge_fixed_links = merge_fixed_links
        self.client = p.connect(p.DIRECT)
        self._folder = tempfile.TemporaryDirectory(prefix="robobasis-pybullet-")
        try:
            self._load()
        except BaseException:
            self.close()
            raise

    def _load(self) -> None:
        c = self.client
        urdf = Path(self._folder.name) / f"{self.model.name}.urdf"
        # locked joints fixed at their values: no motor to hold them, every step
        self._urdf = with_joints_fixed(
            with_negligible_inertials(self.model.urdf_xml), self.model.locked_joints
        )
        urdf.write_text(self._urdf)
        # the body's base is the URDF root; the model's base frame sits root_T_base from it
        position, orientation = pose_to_pybullet(
            self.world_T_base * self.model.root_T_base.inverse()
        )
        self._base = position, orientation
        flags = p.URDF_USE_INERTIA_FROM_FILE
        if self.merge_fixed_links:
            flags |= p.URDF_MERGE_FIXED_LINKS
        try:
            # Bullet prints a b3Warning for each link without inertia, and each merge
            with silenced():
                self.body = p.loadURDF(
                    str(urdf),
                    position,
                    orientation,
                    useFixedBase=True,
                    flags=flags,
                    physicsClientId=c,
                )
        except p.error as exc:
            raise ExecutorError(
                f"pybullet cannot load the URDF of {self.model.name}: {exc}"
            ) from exc
        # the robot's controller compensates its weight exactly (see step): no gravity in
        # the world, and the weight of any other body that can move applied by hand
        p.setGravity(0, 0, 0, physicsClientId=c)
        p.setTimeStep(self.time_step, physicsClientId=c)
        joints, links = {}, {}
        for i in range(p.getNumJoints(self.body, physicsClientId=c)):
            info = p.getJointInfo(self.body, i, physicsClientId=c)
            joints[info[1].decode()] = i
            links[info[12].decode()] = i
        self.joint_indices = [joints[name] for name in self.model.joint_names]
        self.tool_link, self._tool_offset = self._tool_on(joints, links)
        self.link_names = {i: name for name, i in links.items()}
        """The body's links by index (where fixed links were merged, the carriers)."""
        self._carried = carried_links(self._urdf, links) if self.merge_fixed_links else {}
        """Per merged link carrying other links' shapes, those links: what a contact on it
        may touch (`contact_names`)."""
        self.moving_links = self._moving_links()
        """Links the model's joints move: a contact of one of them with another body is
        never expected."""
        every = list(range(p.getNumJoints(self.body, physicsClientId=c)))
        # pybullet starts every joint with a velocity motor; switch them off
        p.setJointMotorControlArray(
            self.body, every, p.VELOCITY_CONTROL, forces=[0.0] * len(every), physicsClientId=c
        )
        self._efforts = self.model.limits.effort.tolist()
        self._bodies: tuple[int, ...] = ()
        self._weighed: list[tuple[int, int, float]] = []
        self._scene_fixed = False

    def _tool_on(self, joints: dict[str, int], links: dict[str, int]) -> tuple[int, pin.SE3 | None]:
        """The link the tool rides on and the tool's fixed placement in it (None: the tool
        frame is that link's own). A merged tool link is found through Pinocchio's frame:
        its parent joint, whose child link pybullet kept, and the placement there."""
        tool = self.model.tool_frame
        if tool in links:
            return links[tool], None
        frame = self.model.pin_model.frames[self.model.tool_frame_id]
        carrier = self.model.pin_model.names[frame.parentJoint]
        if carrier not in joints:
            raise ExecutorError(
                f"pybullet has no link for the tool frame '{tool}' of {self.model.name}, nor "
                f"for the joint '{carrier}' that carries it"
            )
        return joints[carrier], frame.placement.copy()

    def _moving_links(self) -> set[int]:
        c = self.client
        driven = set(self.joint_indices)
        parent = {
            i: p.getJointInfo(self.body, i, physicsClientId=c)[16]
            for i in range(p.getNumJoints(self.body, physicsClientId=c))
        }
        moving = set()
        for link in parent:
            k = link
            while k >= 0:
                if k in driven:
                    moving.add(link)
                    break
                k = parent[k]
        return moving

    def unexpected_contacts(self) -> list[tuple[int, int]]:
        """(robot link index, other body id) of every contact of a moving link with another
        body in this simulation (the robot's own links do not collide in pybullet by
        default), in pybullet's order; `contact_names` words one."""
        out = []
        for point in p.getContactPoints(bodyA=self.body, physicsClientId=self.client):
            other, link = point[2], point[3]
            if other != self.body and link in self.moving_links:
                out.append((link, other))
        return out

    def contact_names(self, contact: tuple[int, int]) -> tuple[str, str]:
        """(robot link, other body) of a contact by name: on a merged link, the URDF link
        among those it carries that is nearest the other body (see _merged_links)."""
        link, other = contact
        c = self.client
        name = self.link_names.get(link, f"link {link}")
        carried = self._carried.get(link)
        if carried:
            positions = [s[0] for s in self.joint_states()]
            joints = dict(zip(self.model.joint_names, positions, strict=True))
            folder = Path(self._folder.name)
            name = touching_link(c, self._urdf, folder, self._base, joints, carried, other) or name
        info = p.getBodyInfo(other, physicsClientId=c)
        return name, info[1].decode() or info[0].decode() or f"body {other}"

    def close(self) -> None:
        """Disconnect the client and remove the temporary URDF."""
        if p.isConnected(self.client):
            p.disconnect(self.client)
        self._folder.cleanup()

    def set_joints(self, q: ArrayLike) -> None:
        """Teleport the robot to q at rest."""
        for index, value in zip(self.joint_indices, np.asarray(q, dtype=float), strict=True):
            p.resetJointState(self.body, index, float(value), 0.0, physicsClientId=self.client)

    def joints(self) -> tuple[FloatArray, FloatArray]:
        """(positions, velocities) of the model's joints."""
        states = self.joint_states()
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def joint_states(self) -> JointStates:
        """pybullet's own reading of the model's joints, as it gives it: every reading of
        this world goes through here."""
        states: JointStates = p.getJointStates(
            self.body, self.joint_indices, physicsClientId=self.client
        )
        return states

    def servo(self, positions: list[float], velocities: list[float]) -> JointStates:
        """One servo cycle: command, one step, the joints measured after it. A motion's
        loop reads its checks straight from pybullet's tuples: two lists a step cost a
        tenth of the step."""
        self.command(positions, velocities)
        self.step()
        return self.joint_states()

    def tool_pose(self) -> pin.SE3:
        """World pose of the tool's link frame."""
        state = p.getLinkState(
            self.body, self.tool_link, computeForwardKinematics=True, physicsClientId=self.client
        )
        pose = pin.SE3(quaternion_xyzw_to_matrix(state[5]), np.array(state[4]))
        return pose if self._tool_offset is None else pose * self._tool_offset

    def check_kinematics(self, configurations: list[FloatArray]) -> float:
        """Largest tool-position disagreement with Pinocchio over the configurations (m)."""
        saved, _ = self.joints()
        worst = 0.0
        for q in configurations:
            self.set_joints(q)
            expected = self.world_T_base * self.model.fk(q)
            worst = max(
                worst, float(np.linalg.norm(self.tool_pose().translation - expected.translation))
            )
        self.set_joints(saved)
        if worst > FK_TOLERANCE:
            raise ExecutorError(
                f"pybullet and Pinocchio disagree on {self.model.name}'s tool position by "
                f"{worst * 1e3:.3f} mm; the simulator is not running the model's URDF"
            )
        return worst

    def _weigh_other_bodies(self) -> None:
        """Apply, for the next step, the weight of every link with mass of the bodies other
        than the robot (scene objects are static, so usually none), at its centre of mass."""
        c = self.client
        if not self._scene_fixed:
            self._find_weighed()
        for body, link, weight in self._weighed:
            centre = (
                p.getBasePositionAndOrientation(body, physicsClientId=c)[0]
                if link == -1
                else p.getLinkState(body, link, physicsClientId=c)[0]
            )
            p.applyExternalForce(
                body, link, [0.0, 0.0, -weight], centre, p.WORLD_FRAME, physicsClientId=c
            )

    def _find_weighed(self, *, again: bool = False) -> None:
        """The links with mass of the other bodies, found again when a body came or went
        (or always, when again)."""
        c = self.client
        bodies = tuple(
            p.getBodyUniqueId(i, physicsClientId=c)
            for i in range(p.getNumBodies(physicsClientId=c))
        )
        if again or bodies != self._bodies:
            self._bodies = bodies
            self._weighed = [
                (body, link, mass * GRAVITY)
                for body in bodies
                if body != self.body
                for link in range(-1, p.getNumJoints(body, physicsClientId=c))
                if (mass := p.getDynamicsInfo(body, link, physicsClientId=c)[0]) > 0
            ]

    @contextlib.contextmanager
    def fixed_scene(self) -> Iterator[Servo]:
        """Steps inside weigh the bodies and masses found on entry, without looking again
        every step (the look cost a servo step a tenth of its time): for a loop that adds,
        removes and changes no body, as the simulation server's motions, which run one
        request at a time. Yields the loop's servo cycle: `servo` itself, or where there is
        nothing to weigh (the usual scene) and the class changes none of the cycle's
        parts (a test's faulty world does), the same three pybullet calls bound once (the
        methods' lookups and calls cost ~3 us of a 40-57 us step)."""
        self._find_weighed(again=True)
        self._scene_fixed = True
        cls = type(self)
        plain = all(getattr(cls, part) is getattr(PybulletWorld, part) for part in _CYCLE)
        try:
            if plain and not self._weighed:
                yield self._bound_servo()
            else:
                yield self.servo
        finally:
            self._scene_fixed = False

    def _bound_servo(self) -> Servo:
        """servo for a robot in a scene with nothing to weigh."""
        body, joints, client, efforts = self.body, self.joint_indices, self.client, self._efforts
        command, step, read = p.setJointMotorControlArray, p.stepSimulation, p.getJointStates
        position_control = p.POSITION_CONTROL

        def servo(positions: list[float], velocities: list[float]) -> JointStates:
            command(
                body,
                joints,
                position_control,
                targetPositions=positions,
                targetVelocities=velocities,
                forces=efforts,
                physicsClientId=client,
            )
            step(physicsClientId=client)
            states: JointStates = read(body, joints, physicsClientId=client)
            return states

        return servo

    def command(
        self, positions: FloatArray | list[float], velocities: FloatArray | list[float]
    ) -> None:
        """Position control toward positions with feed-forward velocities, within the URDF
        effort limits (pybullet's default motor force is 1e5 N m, which ignores them)."""
        c = self.client
        p.setJointMotorControlArray(
            self.body,
            self.joint_indices,
            p.POSITION_CONTROL,
            targetPositions=positions.tolist() if isinstance(positions, np.ndarray) else positions,
            targetVelocities=(
                velocities.tolist() if isinstance(velocities, np.ndarray) else velocities
            ),
            forces=self._efforts,
            physicsClientId=c,
        )

    def step(self) -> None:
        """One time step, the robot under ideal gravity compensation (as industrial
        controllers hold an arm): its links feel no weight. That is what applying each link's
        weight upward at its centre of mass did, for a sixth of the step's cost on the UR5."""
        if self._weighed or not self._scene_fixed:
            self._weigh_other_bodies()
        p.stepSimulation(physicsClientId=self.client)
