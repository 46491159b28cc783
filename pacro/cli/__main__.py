"""``python -m pacro.cli``: the ``pacro`` command (for a process started by path)."""

import sys

from . import main

sys.exit(main())
