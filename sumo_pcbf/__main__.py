"""``python -m sumo_pcbf ...``: the ``sumo-pcbf`` command line."""

import sys

from .cli import main

sys.exit(main())
