"""`python -m robobasis.cli`: the command line, as `python -m robobasis`."""

from robobasis.cli import entry

entry()
