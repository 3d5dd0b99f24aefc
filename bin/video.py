#!/usr/bin/env python3
"""See `video.py --help`."""

import os
import sys

if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli_analysis import video_main

    raise SystemExit(video_main())
