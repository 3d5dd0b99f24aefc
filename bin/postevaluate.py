#!/usr/bin/env python3
"""See `postevaluate.py --help`."""

import os
import sys

if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli_analysis import postevaluate_main

    raise SystemExit(postevaluate_main())
