"""robobasis.schemas: pydantic models of every input, outcome and file format.

Each derives from `_model.StrictModel` (frozen, unknown keys refused, attribute docstrings as
field descriptions, the validator built on first use); a new model should too, so that the
editor schemas carry its descriptions and importing it stays cheap."""
