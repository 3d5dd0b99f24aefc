"""Starting the project's commands as child processes (MPI relaunches, the replications of
a reproduction, scheduler scripts): ``python -m evorobotpy2 COMMAND ARGS`` with the
interpreter running now and the package importable, however it was installed."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def command(name: str, args: Sequence[str]) -> list[str]:
    """The argv of ``python -m evorobotpy2 NAME ARGS`` with this interpreter."""
    return [sys.executable, "-m", "evorobotpy2", name, *map(str, args)]


def environment(extra: dict[str, str] | None = None) -> dict[str, str]:
    """This process's environment, with the package's folder first on PYTHONPATH (so that
    a checkout that was not installed works too)."""
    env = dict(os.environ)
    path = env.get("PYTHONPATH", "")
    env["PYTHONPATH"] = PACKAGE_PARENT + (os.pathsep + path if path else "")
    env.update(extra or {})
    return env
