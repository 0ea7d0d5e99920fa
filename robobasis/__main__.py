"""`python -m robobasis`: the command line."""

from robobasis.cli import entry

entry()
