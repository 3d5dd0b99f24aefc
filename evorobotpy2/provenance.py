"""Where and with what a replication was trained, kept beside it in the archive
(``provenanceS{seed}.json``): the code's commit, the machine, the versions of the packages
that compute, and the throughput of the run that finished it, read off its live log
(``progressS{seed}.csv``), so that a throughput or a cost quoted from the archive can name
its machine.

Invariant: metadata only. Nothing the analysis computes reads it: two trainings of one seed
write the same files but this one, which says when, where and how fast.
"""

from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
from importlib import metadata
from typing import Any

# The packages whose versions can change a number (physics, environments, learners).
PACKAGES = (
    "numpy",
    "gymnasium",
    "pybullet",
    "box2d",
    "slimevolleygym",
    "ale-py",
    "torch",
    "stable-baselines3",
    "mpi4py",
)
# What makes the code of a run: uncommitted changes there make its commit approximate.
CODE_PATHS = ("evorobotpy2", "xenvs", "bin", "ini", "setup.py")


def _git(checkout: str, *args: str) -> str:
    return subprocess.run(
        ["git", "-C", checkout, *args], capture_output=True, text=True, check=True, timeout=30
    ).stdout.strip()


def code_version(checkout: str) -> str:
    """The checkout's commit, with ``+changes`` when the code there differs from it;
    ``unknown`` unless ``checkout`` is the top of a git checkout (an installed package's
    folder may lie inside some other repository)."""
    try:
        top = _git(checkout, "rev-parse", "--show-toplevel")
        if os.path.realpath(top) != os.path.realpath(checkout):
            return "unknown"
        changes = _git(checkout, "status", "--porcelain", "--", *CODE_PATHS)
        return _git(checkout, "rev-parse", "HEAD") + ("+changes" if changes else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, Any]:
    return {
        "cpu": cpu_model(),
        "architecture": platform.machine(),
        "cores": os.cpu_count(),
        "system": platform.platform(),
        "python": platform.python_version(),
    }


# The module each distribution is imported as, where the names differ.
MODULES = {"ale-py": "ale_py", "box2d": "Box2D", "stable-baselines3": "stable_baselines3"}


def packages() -> dict[str, str]:
    """Each package's version as this process runs it: the loaded module's own
    ``__version__`` when it is imported (a reinstall during a long run changes the files on
    disk, not the code in memory), else the installed distribution's."""
    found = {}
    for name in PACKAGES:
        loaded = sys.modules.get(MODULES.get(name, name))
        version = getattr(loaded, "__version__", None)
        if isinstance(version, str):
            found[name] = version
            continue
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return found


def throughput(progress_csv: str) -> dict[str, float] | None:
    """The steps and seconds between the first and the last row of a run's live log (the
    part trained in that run folder, on this machine), and their ratio; None with fewer
    than two rows."""
    try:
        with open(progress_csv, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError:
        return None
    if len(rows) < 2:
        return None
    first, last = rows[0], rows[-1]
    steps = int(float(last["steps"])) - int(float(first["steps"]))
    seconds = float(last["time"]) - float(first["time"])
    if steps <= 0 or seconds <= 0:
        return None
    return {
        "from_steps": int(float(first["steps"])),
        "to_steps": int(float(last["steps"])),
        "seconds": round(seconds, 3),
        "steps_per_second": round(steps / seconds, 1),
    }


def record(checkout: str, progress_csv: str) -> str:
    """The provenance of a replication finished now, from ``progress_csv``, as JSON."""
    return (
        json.dumps(
            {
                "code": code_version(checkout),
                "machine": machine(),
                "packages": packages(),
                "training": throughput(progress_csv),
            },
            indent=1,
            sort_keys=True,
        )
        + "\n"
    )
