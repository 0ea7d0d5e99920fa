"""Basis behaviors: robot-independent skills with typed inputs and outcomes.

`Behavior.run` is the template every behavior shares: it validates the input, refuses when
the input or the robot's state rules the behavior out (nothing moves), runs the behavior's
own `_run`, and turns a fault into a `failed` outcome with the robot stopped. A behavior
receives a configured `Robot` and the `World`; it never imports an adapter.
"""

from __future__ import annotations

import contextlib
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar, Generic, TypeVar

import pluggy
from pydantic import BaseModel, ValidationError
from robobasis.core.errors import ExecutorError, PluginError, RobobasisError, UnknownNameError
from robobasis.core.execution.executor import ExecutorFault, TrajectoryRefused
from robobasis.schemas.outcome import BehaviorOutcome, Status
from robobasis.schemas.world import World

if TYPE_CHECKING:
    from robobasis.core.framework.robot import Robot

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
        except ExecutorFault as exc:
            last = None if exc.last_positions is None else [float(v) for v in exc.last_positions]
            return self.outcome(
                robot, "failed", "executor_fault", str(exc), **_last_known(self, last)
            )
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


class Behaviors:
    """The registered behaviors, and the per-robot overrides adapters supply."""

    def __init__(
        self, behaviors: Mapping[str, Behavior[Any, Any]], manager: pluggy.PluginManager
    ) -> None:
        self._behaviors = dict(behaviors)
        self._manager = manager
        self.failures: list[tuple[str, str]] = []
        """(plugin, reason) of override hooks that raised; they are skipped."""

    @property
    def names(self) -> list[str]:
        return sorted(self._behaviors)

    def get(self, name: str) -> Behavior[Any, Any]:
        """The behavior called name; UnknownNameError lists the registered ones."""
        if name not in self._behaviors:
            raise UnknownNameError("behavior", name, self._behaviors)
        return self._behaviors[name]

    def _first_override(self, robot: Robot, base: Behavior[Any, Any]) -> Any:
        """The first override any plugin offers (pluggy's order), each hook called on its own
        so that one raising is reported by name instead of taking the run down."""
        arguments = {"adapter": robot.adapter, "behavior": base}
        for impl in reversed(self._manager.hook.robobasis_behavior_override.get_hookimpls()):
            try:
                override = impl.function(**{a: arguments[a] for a in impl.argnames})
            except Exception as exc:
                reason = f"robobasis_behavior_override raised {type(exc).__name__}: {exc}"
                if (impl.plugin_name, reason) not in self.failures:
                    self.failures.append((impl.plugin_name, reason))
                continue
            if override is not None:
                return override
        return None

    def for_robot(self, name: str, robot: Robot) -> Behavior[Any, Any]:
        """The behavior as it runs on robot: an adapter's override, or the shared one."""
        base = self.get(name)
        override = self._first_override(robot, base)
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
