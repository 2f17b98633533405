"""``python -m qsdc_ros.cli ARGS`` is ``qsdc ARGS`` (how the launcher starts a run's processes)."""

import sys

from .main import main

sys.exit(main())
