"""`python -m dem ...` runs the DEM command line."""

import sys

from .cli import main

raise SystemExit(main(sys.argv[1:]))
