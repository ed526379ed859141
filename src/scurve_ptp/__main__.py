"""``python -m scurve_ptp``: the ``scurve-ptp`` command line."""

import sys

from .cli import main

sys.exit(main())
