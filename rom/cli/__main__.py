"""``python -m rom.cli``: the ``rom`` command."""

import sys

from . import main

sys.exit(main())
