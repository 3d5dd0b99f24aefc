#!/usr/bin/env python3
"""See `plotstat.py --help`."""

import os
import sys

if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli_analysis import plotstat_main

    raise SystemExit(plotstat_main())
