"""The one color table: every color name robobasis knows, how a scene paints it, and the hue
range detection looks for. The schema literals, the detector's hues and the scene palette all
come from here."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, NamedTuple


class ColorSpec(NamedTuple):
    """How a named color is painted and detected."""

    rgb: tuple[float, float, float]
    """Scene paint, each channel in [0, 1]."""
    hue: tuple[float, float] | None
    """Hue range in degrees that detection takes for it (low > high wraps through 0);
    None for the neutral colors, which have no hue to detect."""


COLORS: dict[str, ColorSpec] = {
    "red": ColorSpec((0.85, 0.08, 0.08), (340.0, 15.0)),
    "orange": ColorSpec((0.95, 0.5, 0.05), (15.0, 40.0)),
    "yellow": ColorSpec((0.9, 0.85, 0.1), (45.0, 70.0)),
    "green": ColorSpec((0.1, 0.75, 0.15), (85.0, 150.0)),
    "cyan": ColorSpec((0.1, 0.8, 0.85), (170.0, 200.0)),
    "blue": ColorSpec((0.1, 0.2, 0.85), (210.0, 260.0)),
    "magenta": ColorSpec((0.8, 0.1, 0.75), (280.0, 330.0)),
    "grey": ColorSpec((0.55, 0.55, 0.55), None),
    "white": ColorSpec((0.92, 0.92, 0.92), None),
    "brown": ColorSpec((0.45, 0.3, 0.15), None),
}

DETECTABLE = tuple(name for name, spec in COLORS.items() if spec.hue is not None)
"""Colors with a hue range, in table order."""

if TYPE_CHECKING:  # type checkers see names; pydantic and JSON Schema see the enumeration
    NamedColor = str
    SceneColor = str
else:
    NamedColor = Literal[DETECTABLE]
    """A color that find_colored_object has a hue range for."""
    SceneColor = Literal[tuple(COLORS)]
    """A color a simulated scene object can be painted."""


def hue_range(name: str) -> tuple[float, float]:
    """The detection hue range of a detectable color (KeyError lists none: callers validate)."""
    hue = COLORS[name].hue
    if hue is None:
        raise KeyError(f"'{name}' has no hue to detect; detectable: {', '.join(DETECTABLE)}")
    return hue
