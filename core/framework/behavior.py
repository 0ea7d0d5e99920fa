"""Basis behaviors: robot-independent skills with typed inputs and outcomes.

`Behavior.run` is the template every behavior shares: it validates the input, refuses when
the input or the robot's state rules the behavior out (nothing moves), runs the behavior's
own `_run`, and turns a fault into a `failed` outcome with the robot stopped. A behavior
receives a configured `Robot` and the `World`; it never imports an adapter.
"""

from __future__ import annotations

import contextlib
import logging
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar, Generic, NamedTuple, TypeVar

from pydantic import BaseModel, ValidationError
from robobasis.core.errors import RobobasisError
from robobasis.core.execution.errors import (
    ExecutorError,
    ExecutorFault,
    MotionStopped,
    TrajectoryRefused,
)
from robobasis.core.fileio.messages import describe_validation_error
from robobasis.core.planning.errors import CollisionRefused
from robobasis.schemas.outcome import BehaviorOutcome, CollisionRecord, Reason, Status
from robobasis.schemas.world import EMPTY_WORLD, World

if TYPE_CHECKING:
    from robobasis.core.framework.robot import Robot

_log = logging.getLogger("robobasis.behavior")
InputT = TypeVar("InputT", bound=BaseModel)
OutcomeT = TypeVar("OutcomeT", bound=BehaviorOutcome)


_DELIBERATE: tuple[tuple[type[RobobasisError], Status, Reason], ...] = (
    (CollisionRefused, "refused", "collision"),
    (TrajectoryRefused, "refused", "limits"),
    (ExecutorError, "failed", "executor_error"),
    (RobobasisError, "failed", "error"),
)
"""The outcome of a deliberate error out of _run, most specific kind first."""


def _collision(exc: RobobasisError) -> dict[str, Any]:
    """The outcome's collision field for a refusal that knows the pair and the joints."""
    if isinstance(exc, CollisionRefused) and exc.pair is not None and exc.joints is not None:
        link, other = exc.pair
        return {"collision": CollisionRecord(link=link, other=other, joints=exc.joints)}
    return {}


class Problem(NamedTuple):
    """Something in a behavior's input that rules it out on this robot and world, found
    before anything moves."""

    field: tuple[str | int, ...]
    """Where in the input, e.g. ("target_position",) or ("observations", 3, "joints")."""
    message: str
    """What is wrong and the fix."""


class Behavior(ABC, Generic[InputT, OutcomeT]):
    """One basis behavior. Subclasses set the class variables and implement `_run`."""

    name: ClassVar[str]
    input_model: ClassVar[type[BaseModel]]
    outcome_model: ClassVar[type[BehaviorOutcome]]
    moves: ClassVar[bool] = True
    """Whether the behavior commands motion (and so needs a connected executor); see
    `moves_with` for a behavior that moves only with some inputs."""

    def moves_with(self, inputs: InputT) -> bool:
        """Whether these inputs command motion (default: the class's `moves`)."""
        return self.moves

    def run(
        self, robot: Robot, world: World | None, inputs: InputT | Mapping[str, Any]
    ) -> OutcomeT:
        """Validate, run, and always return this behavior's outcome type."""
        if isinstance(inputs, self.input_model):
            validated: Any = inputs
        else:
            try:
                validated = self.input_model.model_validate(inputs)
            except ValidationError as exc:
                return self.outcome(
                    robot,
                    "refused",
                    "invalid_input",
                    describe_validation_error(exc, self.input_model),
                )
        moves = self.moves_with(validated)
        if moves and not robot.executor.connected:
            return self.outcome(
                robot,
                "refused",
                "not_connected",
                f"the {robot.executor.name} executor of {robot.name} is not connected; call "
                "robot.connect() first",
            )
        try:
            outcome = self._run(robot, world or EMPTY_WORLD, validated)
        except ExecutorFault as exc:  # the executor has stopped the robot where it was
            last = None if exc.last_positions is None else [float(v) for v in exc.last_positions]
            reason: Reason = "stopped" if isinstance(exc, MotionStopped) else "executor_fault"
            return self.outcome(robot, "failed", reason, str(exc), **_last_known(self, last))
        except RobobasisError as exc:
            self._stop(robot, moves)
            status, reason = next((s, r) for kind, s, r in _DELIBERATE if isinstance(exc, kind))
            return self.outcome(robot, status, reason, str(exc), **_collision(exc))
        except Exception as exc:  # a bug must still leave the robot stopped and say why
            _log.error(
                "behavior %s on %s raised %s",
                self.name,
                robot.name,
                type(exc).__name__,
                exc_info=exc,
            )
            self._stop(robot, moves)
            return self.outcome(
                robot, "failed", "internal_error", f"{type(exc).__name__}: {exc} (a robobasis bug)"
            )
        if outcome.status != "succeeded":
            self._stop(robot, moves)
        return outcome

    def check(self, robot: Robot | None, world: World, inputs: InputT) -> list[Problem]:
        """Problems with these (validated) inputs on this robot and world, found without
        moving: an unknown name, a missing file, a target out of reach. `robobasis validate`
        calls it for every step of a task file, with robot None when the file's robot is
        unknown (check what you can without it); the default finds none."""
        return []

    @abstractmethod
    def _run(self, robot: Robot, world: World, inputs: InputT) -> OutcomeT:
        """The behavior proper; inputs are validated and the executor is connected."""

    def outcome(
        self, robot: Robot, status: Status, reason: Reason, message: str = "", **fields: Any
    ) -> OutcomeT:
        """This behavior's outcome model, filled in."""
        out = self.outcome_model(
            behavior=self.name,
            robot=robot.name,
            status=status,
            reason=reason,
            message=message,
            **fields,
        )
        return out  # type: ignore[return-value]

    def _stop(self, robot: Robot, moves: bool) -> None:
        if moves:
            # stopping must never hide the reason it was needed
            with contextlib.suppress(Exception):
                robot.executor.stop()

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


def _last_known(behavior: Behavior[Any, Any], joints: list[float] | None) -> dict[str, Any]:
    """The last known joints, for outcome models that carry them."""
    if joints is not None and "final_joints" in behavior.outcome_model.model_fields:
        return {"final_joints": joints}
    return {}
