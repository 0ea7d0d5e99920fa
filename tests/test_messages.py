"""Validation messages for people: no pydantic internals, no doubled values, no true read
as 1.0, and values too long to echo described by their kind and length."""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import BaseModel, ValidationError
from robobasis.core.fileio.messages import describe_validation_error
from robobasis.schemas.align import AlignInput
from robobasis.schemas.home import HomeInput
from robobasis.schemas.reach import ReachInput


def _message(model: type[BaseModel], data: dict[str, Any]) -> str:
    with pytest.raises(ValidationError) as caught:
        model.model_validate(data)
    return describe_validation_error(caught.value, model)


def test_a_validator_message_has_no_pydantic_prefix() -> None:
    """A validator's own words come without pydantic's 'Value error, ' in front."""
    message = _message(AlignInput, {"object_id": "cube", "approach_direction": [0, 0, 0]})
    assert message == "approach_direction: must be a non-zero direction vector"


def test_a_message_that_names_the_value_does_not_repeat_it() -> None:
    """'got norm 0.4' is not followed by a second '(got [...])'."""
    message = _message(AlignInput, {"object_id": "cube", "approach_direction": [0.1, 0.2, 0.3]})
    assert message == (
        "approach_direction: must be a unit vector (norm 1 ± 1e-6), got norm 0.374165739"
    )


@pytest.mark.parametrize("flag", [True, False])
def test_true_or_false_is_not_a_number(flag: bool) -> None:
    """YAML's yes/no where a coordinate or a speed goes is refused, not read as 1.0 / 0.0."""
    message = _message(ReachInput, {"target_position": [0.3, 0.0, flag]})
    assert message == f"target_position.2: must be a number, got {str(flag).lower()}"
    message = _message(ReachInput, {"target_position": [0.3, 0.0, 0.2], "speed_scale": flag})
    assert message == f"speed_scale: must be a number, got {str(flag).lower()}"


def test_a_list_where_a_name_goes_is_described_not_echoed() -> None:
    """A list given for a configuration name: its kind and length, not its values."""
    message = _message(HomeInput, {"configuration": [0.1, 0.2, 0.3]})
    assert message == "configuration: Input should be a valid string (got a list of 3)"


def test_a_non_finite_coordinate_says_finite() -> None:
    """NaN in a bounded coordinate is 'a finite number', not 'less than 10000 (got nan)'."""
    message = _message(ReachInput, {"target_position": [0.3, 0.0, float("nan")]})
    assert message == "target_position.2: Input should be a finite number (got nan)"


@pytest.mark.parametrize(
    ("on_failure", "expected"),
    [
        (
            {"retry": 0},
            "on_failure: expected a Retry mapping or one of: stop, continue: retry: Input "
            "should be greater than or equal to 1 (got 0)",
        ),
        ({"retry": 2, "x": 1}, "one of: stop, continue: x: unknown field"),
        ("again", "on_failure: expected a Retry mapping or one of: stop, continue (got 'again')"),
    ],
)
def test_a_union_with_a_model_member_is_one_line(on_failure: Any, expected: str) -> None:
    """stop | continue | {retry: N}: one line saying both forms and what was wrong inside
    the mapping, not a second line about pydantic's 'on_failure.Retry.retry'."""
    from robobasis.schemas.sequence import Step

    message = _message(Step, {"behavior": "home", "on_failure": on_failure})
    assert expected in message and "Retry.retry" not in message and ";" not in message


def test_a_capitalised_key_is_not_taken_for_a_union_member() -> None:
    """A world object named Cube keeps its name in the error's place."""
    from robobasis.schemas.sequence import SequenceFile

    data = {"steps": [{"behavior": "home"}], "world": {"objects": {"Cube": {"size": -1}}}}
    message = _message(SequenceFile, data)
    assert "world.objects.Cube.pose: required field is missing" in message
