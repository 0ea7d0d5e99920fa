"""`python -m robobasis`: the command line."""

from robobasis.cli import main

raise SystemExit(main())
