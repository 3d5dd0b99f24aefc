#!/usr/bin/env python3
"""See `plotave.py --help`."""

import os
import sys

if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli_analysis import plotmatrix_main

    raise SystemExit(plotmatrix_main())
