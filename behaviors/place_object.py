"""place_object: move an object of the robot's simulated cell (what an operator does
between the thesis's tests: the cube put at a new place). The robot does not move, and the
world it knows does not change: it has to look to find out."""

from __future__ import annotations

from collections.abc import Iterable

from robobasis.core.framework.behavior import Behavior, Problem
from robobasis.core.framework.robot import Robot
from robobasis.schemas.place_object import PlaceObjectInput, PlaceObjectOutcome
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import World


class PlaceObject(Behavior[PlaceObjectInput, PlaceObjectOutcome]):
    """Puts the scene's object at the new pose in the robot's simulation."""

    name = "place_object"
    input_model = PlaceObjectInput
    outcome_model = PlaceObjectOutcome
    moves = False

    def check(self, robot: Robot | None, world: World, inputs: PlaceObjectInput) -> list[Problem]:
        """The robot has a simulated scene, and the scene has the object."""
        if robot is None:
            return []
        if robot.scene is None:
            return [Problem((), _no_scene(robot))]
        if inputs.object_id not in robot.scene.objects:
            return [Problem(("object_id",), _unknown(inputs.object_id, robot.scene.objects))]
        return []

    def _run(self, robot: Robot, world: World, inputs: PlaceObjectInput) -> PlaceObjectOutcome:
        cell = robot.cell
        if cell is None:
            return self.outcome(robot, "refused", "not_connected", _no_scene(robot))
        if inputs.object_id not in cell.objects:
            message = _unknown(inputs.object_id, cell.objects)
            return self.outcome(
                robot, "refused", "unknown_object", message, object_id=inputs.object_id
            )
        old = cell.objects[inputs.object_id]
        quaternion = inputs.orientation or old.pose.quaternion_xyzw
        pose = Pose(position=inputs.position, quaternion_xyzw=quaternion)
        cell.place(inputs.object_id, old.model_copy(update={"pose": pose}))
        return self.outcome(robot, "succeeded", "placed", "", object_id=inputs.object_id, pose=pose)


def _unknown(object_id: str, names: Iterable[str]) -> str:
    return (
        f"unknown object '{object_id}' in the simulation; available: {', '.join(names) or '(none)'}"
    )


def _no_scene(robot: Robot) -> str:
    return (
        f"{robot.name} has no simulated scene: place_object needs the robot on the pybullet "
        "executor (connected) in a task file with simulation: objects"
    )
