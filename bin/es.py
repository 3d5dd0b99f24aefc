#!/usr/bin/env python3
"""Train (``es.py -f INI -s SEED``) or replay (``es.py -f INI -t FILE``) an agent."""

import os
import sys

if __name__ == "__main__":
    # Run from a checkout without installing: put the project root before site-packages.
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli import es_main

    raise SystemExit(es_main())
