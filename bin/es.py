#!/usr/bin/env python3
"""Train (``es.py -f INI -s SEED``) or replay (``es.py -f INI -t FILE``) an agent."""

import os
import sys

if __name__ == "__main__":
    # One thread per math library unless the user said otherwise (a process per core is
    # the project's parallelism, as reproduce.py's and MPI's children have it): set before
    # numpy starts its thread pool.
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")
    # Run from a checkout without installing: put the project root before site-packages.
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from evorobotpy2.cli import es_main

    raise SystemExit(es_main())
