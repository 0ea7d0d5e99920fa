"""robobasis.schemas: pydantic models of every input, outcome and file format."""
