"""``python -m flexgait``: the same as the ``flexgait`` command."""

import sys

from .cli import main

sys.exit(main())
