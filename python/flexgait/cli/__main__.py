"""python -m flexgait.cli: the flexgait command."""

import sys

from . import main

sys.exit(main())
