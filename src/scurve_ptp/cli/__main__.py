"""``python -m scurve_ptp.cli``."""

import sys

from . import main

sys.exit(main())
