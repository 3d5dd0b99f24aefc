"""Which SLURM array task trains which replication, and where its logs go: the
``slurm/tasks.tsv`` that :mod:`evorobotpy2.schedulers` writes beside its scripts and that
a report on a failed replication reads (:func:`tasks`)."""

from __future__ import annotations

import os
from dataclasses import dataclass

# Which array task trains which replication, and where its log goes (for reports).
TASKS = "tasks.tsv"


@dataclass(frozen=True)
class Task:
    script: str
    task: int
    condition: str
    seed: int
    log_pattern: str

    def logs(self) -> list[str]:
        """Its logs, oldest first (a task resubmitted after a failure has several)."""
        import glob

        return sorted(glob.glob(self.log_pattern), key=os.path.getmtime)


def tasks(outdir: str) -> dict[tuple[str, int], Task]:
    """The SLURM tasks written for ``outdir`` (none: {}), by (condition, seed); the latest
    scripts' when several were written."""
    import csv
    import glob

    out: dict[tuple[str, int], Task] = {}
    for path in sorted(glob.glob(os.path.join(outdir, "slurm", TASKS)), key=os.path.getmtime):
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                task = Task(
                    row["script"], int(row["task"]), row["condition"], int(row["seed"]), row["log"]
                )
                out[(task.condition, task.seed)] = task
    return out
