"""Basis behaviors: robot-independent skills with typed inputs and outcomes.

`Behavior.run` is the template every behavior shares: it validates the input, refuses when
the input or the robot's state rules the behavior out (nothing moves), runs the behavior's
own `_run`, and turns a fault into a `failed` outcome with the robot stopped. A behavior
receives a configured `Robot` and the `World`; it never imports an adapter.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar, Generic, TypeVar

import pluggy
from pydantic import BaseModel, ValidationError
from robobasis.schemas.outcome import BehaviorOutcome, Status
from robobasis.schemas.world import World

from .errors import ExecutorError, PluginError, RobobasisError, UnknownNameError
from .executor import TrajectoryRefused

if TYPE_CHECKING:
    from .robot import Robot

InputT = TypeVar("InputT", bound=BaseModel)
OutcomeT = TypeVar("OutcomeT", bound=BehaviorOutcome)


def describe_validation_error(exc: ValidationError) -> str:
    """pydantic's errors as 'field: message' items joined by '; '."""
    parts = []
    for err in exc.errors(include_url=False):
        field = ".".join(str(p) for p in err["loc"]) or "(input)"
        parts.append(f"{field}: {err['msg']}")
    return "; ".join(parts)


class Behavior(ABC, Generic[InputT, OutcomeT]):
    """One basis behavior. Subclasses set the class variables and implement `_run`."""

    name: ClassVar[str]
    input_model: ClassVar[type[BaseModel]]
    outcome_model: ClassVar[type[BehaviorOutcome]]
    moves: ClassVar[bool] = True
    """Whether the behavior commands motion (and so needs a connected executor)."""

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
                    robot, "refused", "invalid_input", describe_validation_error(exc)
                )
        if self.moves and not robot.executor.connected:
            return self.outcome(
                robot,
                "refused",
                "not_connected",
                f"the {robot.executor.name} executor of {robot.name} is not connected; call "
                "robot.connect() first",
            )
        try:
            outcome = self._run(robot, world or World(), validated)
        except TrajectoryRefused as exc:
            self._stop(robot)
            return self.outcome(robot, "refused", "limits", str(exc))
        except ExecutorError as exc:
            self._stop(robot)
            return self.outcome(robot, "failed", "executor_error", str(exc))
        except RobobasisError as exc:
            self._stop(robot)
            return self.outcome(robot, "failed", "error", str(exc))
        except Exception as exc:  # a bug must still leave the robot stopped and say why
            self._stop(robot)
            return self.outcome(
                robot, "failed", "internal_error", f"{type(exc).__name__}: {exc} (a robobasis bug)"
            )
        if outcome.status != "succeeded":
            self._stop(robot)
        return outcome

    @abstractmethod
    def _run(self, robot: Robot, world: World, inputs: InputT) -> OutcomeT:
        """The behavior proper; inputs are validated and the executor is connected."""

    def outcome(
        self, robot: Robot, status: Status, reason: str, message: str = "", **fields: Any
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

    def _stop(self, robot: Robot) -> None:
        if self.moves:
            robot.executor.stop()

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


class Behaviors:
    """The registered behaviors, and the per-robot overrides adapters supply."""

    def __init__(
        self, behaviors: Mapping[str, Behavior[Any, Any]], manager: pluggy.PluginManager
    ) -> None:
        self._behaviors = dict(behaviors)
        self._manager = manager

    @property
    def names(self) -> list[str]:
        return sorted(self._behaviors)

    def get(self, name: str) -> Behavior[Any, Any]:
        """The behavior called name; UnknownNameError lists the registered ones."""
        if name not in self._behaviors:
            raise UnknownNameError("behavior", name, self._behaviors)
        return self._behaviors[name]

    def for_robot(self, name: str, robot: Robot) -> Behavior[Any, Any]:
        """The behavior as it runs on robot: an adapter's override, or the shared one."""
        base = self.get(name)
        override = self._manager.hook.robobasis_behavior_override(
            adapter=robot.adapter, behavior=base
        )
        if override is None:
            return base
        if not isinstance(override, Behavior) or (override.input_model, override.outcome_model) != (
            base.input_model,
            base.outcome_model,
        ):
            inputs = getattr(override, "input_model", None)
            got = f"{inputs} -> {getattr(override, 'outcome_model', None)}"
            raise PluginError(
                f"adapter '{robot.adapter.name}' overrides behavior '{name}' with {override!r} "
                f"taking {got}; an override must take {base.input_model.__name__} and return "
                f"{base.outcome_model.__name__}"
            )
        return override
