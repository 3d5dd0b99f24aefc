"""A reproduction plan as SLURM job arrays: one task per replication left (each with
``--continue``, so that a pre-empted or requeued task resumes), an analysis job that waits
for every array (``afterok``), the script that submits them, and ``tasks.tsv`` (which task
trains which replication, and its log: what a report of a failed task names).

Replications get the cores their algorithm's rule gives them
(:meth:`evorobotpy2.algorithms.WorkersRule.for_cpus`: OpenAI-ES all of
``--cpus-per-task``, an RL run with one environment one), so the plan's jobs are grouped by
their ``-w`` into one array each, with ``--cpus-per-task`` equal to it.

The scripts find the project through the environment they activate (``python -m
evorobotpy2``), not through this machine's paths: the ``source .../bin/activate`` line near
the top is the one line to edit on a cluster (it names this process's virtual environment
when there is one).
"""

from __future__ import annotations

import os
import shlex
import sys
from collections.abc import Mapping
from dataclasses import dataclass

from .errors import InputError
from .experiments import Job, Plan, analysis_command, shell_command
from .files import save_text
from .slurmtasks import TASKS


@dataclass(frozen=True)
class SlurmOptions:
    partition: str | None = None
    time: str = "24:00:00"
    cpus_per_task: int = 1
    account: str | None = None
    memory: str | None = None


def activate_line() -> str:
    """The line that makes ``python -m evorobotpy2`` work in a job: this process's virtual
    environment, when it runs in one; else a placeholder to edit."""
    if sys.prefix != sys.base_prefix:
        return f"source {sys.prefix}/bin/activate"
    return "# source /path/to/venv/bin/activate   (or: module load ...; conda activate ...)"


def _header(job_name: str, cpus: int, options: SlurmOptions, output: str, *more: str) -> list[str]:
    lines = [
        "#!/bin/bash",
        f"#SBATCH --job-name={job_name}",
        f"#SBATCH --time={options.time}",
        f"#SBATCH --cpus-per-task={cpus}",
        f"#SBATCH --output={output}",
        *(f"#SBATCH {m}" for m in more),
    ]
    if options.partition:
        lines.append(f"#SBATCH --partition={options.partition}")
    if options.account:
        lines.append(f"#SBATCH --account={options.account}")
    if options.memory:
        lines.append(f"#SBATCH --mem={options.memory}")
    return lines + [
        "set -euo pipefail",
        "# The one line to edit: the environment where evorobotpy2 is installed.",
        activate_line(),
    ]


def slurm_scripts(the_plan: Plan, options: SlurmOptions) -> dict[str, str]:
    """The text of each array script (one per ``-w`` among the replications left), of the
    analysis script and of the submission script, by path."""
    left = the_plan.left()
    if not left:
        raise InputError("every replication is trained already: nothing to submit")
    name = "-".join(the_plan.request.figures)
    folder = os.path.join(the_plan.outdir, "slurm")
    logs = os.path.join(folder, "logs")
    groups: dict[int, list[Job]] = {}
    for job in left:
        groups.setdefault(job.workers, []).append(job)
    scripts: dict[str, str] = {}
    tasks = ["script\ttask\tcondition\tseed\tlog"]
    for cpus, jobs in sorted(groups.items()):
        script = os.path.join(folder, f"{name}_train_{cpus}cpu.sbatch")
        lines = _header(
            f"{name}-train",
            cpus,
            options,
            f"{logs}/train_{cpus}cpu_%A_%a.out",
            f"--array=0-{len(jobs) - 1}",
        )
        tasks += [
            f"{script}\t{k}\t{j.condition.name}\t{j.seed}\t{logs}/train_{cpus}cpu_*_{k}.out"
            for k, j in enumerate(jobs)
        ]
        lines += [
            "# One task per replication; --continue resumes a pre-empted task.",
            'case "$SLURM_ARRAY_TASK_ID" in',
            *(f"  {k}) exec {shell_command(j.command('python'))} ;;" for k, j in enumerate(jobs)),
            '  *) echo "no task $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;',
            "esac",
            "",
        ]
        scripts[script] = "\n".join(lines)
    cpus = options.cpus_per_task
    analysis = _header(f"{name}-analysis", cpus, options, f"{logs}/analysis_%j.out")
    analysis += ["exec " + shell_command(analysis_command(the_plan, cpus)), ""]
    after_path = os.path.join(folder, f"{name}_analysis.sbatch")
    scripts[after_path] = "\n".join(analysis)
    submit = [
        "#!/bin/bash",
        "# Submit the replications as job arrays, then the analysis once they all succeeded.",
        "set -euo pipefail",
        f"mkdir -p {shlex.quote(logs)}",
        "ids=",
    ]
    for path in scripts:
        if path != after_path:
            submit += [f"id=$(sbatch --parsable {shlex.quote(path)})", 'ids="$ids:${id%%;*}"']
    submit += [
        f"analysis=$(sbatch --parsable --dependency=afterok$ids {shlex.quote(after_path)})",
        'echo "submitted the replications as job(s) ${ids#:} and the analysis as job '
        '${analysis%%;*}"',
        "",
    ]
    scripts[os.path.join(folder, f"{name}_submit.sh")] = "\n".join(submit)
    scripts[os.path.join(folder, TASKS)] = "\n".join(tasks) + "\n"
    return scripts


def write_scripts(scripts: Mapping[str, str]) -> list[str]:
    """Write the scripts, and the logs folder their ``--output`` names (SLURM fails a task
    whose log folder does not exist: a script submitted alone must find it too)."""
    for path in scripts:
        os.makedirs(os.path.join(os.path.dirname(path), "logs"), exist_ok=True)
    for path, text in scripts.items():
        os.makedirs(os.path.dirname(path), exist_ok=True)
        save_text(path, text)
        if not path.endswith(TASKS):
            os.chmod(path, 0o755)
    return [p for p in scripts if not p.endswith(TASKS)]
