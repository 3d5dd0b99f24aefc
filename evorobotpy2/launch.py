"""Starting the project's commands as child processes (MPI relaunches, the replications of
a reproduction, scheduler scripts): ``python -m evorobotpy2 COMMAND ARGS`` with the
interpreter running now and the package importable, however it was installed."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def command(name: str, args: Sequence[str], python: str = sys.executable) -> list[str]:
    """The argv of ``python -m evorobotpy2 NAME ARGS``, with this interpreter unless
    ``python`` says another (``"python"``: the one of the environment a scheduler's job
    activates)."""
    return [python, "-m", "evorobotpy2", name, *map(str, args)]


# Thread pools that would start one thread per core in every process (numpy's BLAS, torch):
# a process per core is the project's parallelism, so each gets one thread unless the user
# said otherwise.
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def environment(extra: dict[str, str] | None = None) -> dict[str, str]:
    """This process's environment for a child: the package's folder first on PYTHONPATH
    (so that a checkout that was not installed works too), one thread per math library
    unless set already."""
    env = dict(os.environ)
    for name in THREAD_VARIABLES:
        env.setdefault(name, "1")
    path = env.get("PYTHONPATH", "")
    env["PYTHONPATH"] = PACKAGE_PARENT + (os.pathsep + path if path else "")
    env.update(extra or {})
    return env
