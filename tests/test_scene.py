"""Scene objects: every color a world may name has a paint, and other names are refused."""

from __future__ import annotations

from typing import get_args

import pybullet as p
import pytest
from pydantic import ValidationError
from robobasis.core.perception.scene import add_object, rgba
from robobasis.schemas.colors import COLORS
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import SceneColor, World, WorldObject


def test_every_scene_color_has_a_paint() -> None:
    """The colors WorldObject accepts are exactly the ones the scene can paint."""
    assert set(COLORS) == set(get_args(SceneColor))


def test_an_unknown_color_is_refused_in_the_world_with_the_choices() -> None:
    """A color the scene cannot paint fails validation, naming the field and the choices."""
    with pytest.raises(ValidationError) as info:
        World.model_validate(
            {"objects": {"ball": {"pose": {"position": [0, 0, 0]}, "color": "purple"}}}
        )
    text = str(info.value)
    assert "objects.ball.color" in text
    assert "'red'" in text and "'white'" in text and "'brown'" in text


def test_the_body_is_painted_its_color() -> None:
    """add_object gives the pybullet body the RGBA of its color (grey without one)."""
    client = p.connect(p.DIRECT)
    try:
        red = add_object(client, WorldObject(pose=Pose(position=(0, 0, 0)), color="red"))
        plain = add_object(client, WorldObject(pose=Pose(position=(1, 0, 0))))
        assert list(p.getVisualShapeData(red, physicsClientId=client)[0][7]) == pytest.approx(
            rgba("red")
        )
        assert list(p.getVisualShapeData(plain, physicsClientId=client)[0][7]) == pytest.approx(
            [*COLORS["grey"].rgb, 1.0]
        )
    finally:
        p.disconnect(client)


def test_a_size_that_does_not_fit_the_shape_is_refused_where_the_world_is_read() -> None:
    """`shape: cylinder, size: [0.05]` is refused when validated (naming what the values
    are), not later by the scene with an IndexError."""
    with pytest.raises(
        ValidationError, match=r"a cylinder has 2 size value\(s\) \(radius, length\), got 1"
    ):
        WorldObject.model_validate(
            {"pose": {"position": [0, 0, 0]}, "shape": "cylinder", "size": [0.05]}
        )


def test_each_shape_has_a_default_size_of_its_own() -> None:
    """Without a size, a sphere is 5 cm across and a cylinder 5 cm long, like the cube."""
    sphere = WorldObject.model_validate({"pose": {"position": [0, 0, 0]}, "shape": "sphere"})
    cylinder = WorldObject.model_validate({"pose": {"position": [0, 0, 0]}, "shape": "cylinder"})
    assert sphere.size == (0.025,) and cylinder.size == (0.025, 0.05)
