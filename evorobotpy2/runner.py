"""Running a reproduction's replications on this machine: each as its own process (the
command a lone run, ``--print-commands`` or a SLURM task gets), ``parallel`` at a time, with
one combined progress line.

Progress comes from the replications' own files: the status file every run keeps beside
its outputs (:meth:`evorobotpy2.results.RunPaths.status`: steps done and budget, rewritten
at every record), so a resumed replication reports where it is from its first line. The
time left is measured on this run's work only: from the steps each replication resumes at
(its checkpoint's, read before it starts), not from what its status file said.
"""

from __future__ import annotations

import math
import os
import subprocess
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from . import launch
from .checkpoint import recorded
from .errors import EvorobotError, InputError
from .formatting import format_duration
from .results import read_status

# A rate measured over less than this is noise (the first generations after a resume).
MIN_SECONDS = 30.0
MIN_SHARE = 0.002


def time_left(work: float, done: float, elapsed: float) -> float:
    """Seconds left to do ``work`` steps when ``done`` of them took ``elapsed`` seconds
    here; infinite (shown as ``?``) until the rate is measured over at least 30 seconds
    and 0.2% of the work."""
    if elapsed < MIN_SECONDS or done < MIN_SHARE * work or done <= 0:
        return math.inf
    return max(work - done, 0.0) * elapsed / done


class Runnable(Protocol):
    """What the runner needs of a replication (:class:`evorobotpy2.experiments.Job`)."""

    name: str
    log: str
    folder: str
    status: str  # its status file
    checkpoint: str  # the checkpoint ``--continue`` resumes from, when it exists
    budget: int  # environment steps
    done: bool

    def command(self) -> list[str]: ...


def steps_done(job: Runnable) -> int:
    """Environment steps the replication has done, from its status file."""
    if job.done:
        return job.budget
    status = read_status(job.status)
    return min(status[0], job.budget) if status else 0


@dataclass
class _Progress:
    """The combined progress of the replications run here. A replication's baseline is
    the steps it resumes at: its checkpoint's when it has one (brought from the archive
    or left by a stopped run), else 0. Not its status file's: a run stopped between
    checkpoints left a status file ahead of its checkpoint, and the steps it trains again
    from there are this run's work (a baseline from the status file made the line say
    16 hours for 3). Until a replication writes its first record, the status file is
    the one it found (none, when its checkpoint came from the archive; a stale one ahead
    of its checkpoint after a stop), and it stands at its baseline."""

    jobs: Sequence[Runnable]
    clock: Callable[[], float] = time.monotonic
    start: float = field(init=False)
    at_start: dict[int, int] = field(default_factory=dict)  # steps done before this run
    status_found: dict[int, tuple[int, int] | None] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.start = self.clock()
        self.at_start = {id(j): _resumes_at(j) for j in self.jobs if not j.done}
        self.status_found = {id(j): read_status(j.status) for j in self.jobs if not j.done}

    def position(self, job: Runnable) -> int:
        """The steps the replication stands at: its status file's once this run wrote
        it, its baseline before."""
        if job.done or id(job) not in self.at_start:
            return steps_done(job)
        status = read_status(job.status)
        if status == self.status_found[id(job)]:
            return self.at_start[id(job)]
        return min(status[0], job.budget) if status else 0

    def line(self, running: Sequence[Runnable], waiting: int, event: str) -> str:
        mine = [(j, self.at_start[id(j)]) for j in self.jobs if id(j) in self.at_start]
        # each status file read once per line: the total and the running ones' shares agree
        at = {id(j): self.position(j) for j in (*(j for j, _ in mine), *running)}
        work = sum(j.budget - base for j, base in mine)
        done_here = sum(max(at[id(j)] - base, 0) for j, base in mine)
        left = time_left(work, done_here, self.clock() - self.start)
        now = ", ".join(f"{j.name} {at[id(j)] / j.budget:.0%}" for j in running)
        total = len(self.jobs)
        return (
            f"[{sum(j.done for j in self.jobs)}/{total} done, {len(running)} running, "
            f"{waiting} waiting, time left {format_duration(left)}] {event}"
            + (f" | {now}" if now else "")
        )


def _resumes_at(job: Runnable) -> int:
    """The steps of the checkpoint ``--continue`` will resume from (0 without one; an
    unreadable one fails the run itself, which says why)."""
    if not os.path.exists(job.checkpoint):
        return 0
    try:
        return min(recorded(job.checkpoint)[0], job.budget)
    except EvorobotError:
        return 0


def run_jobs(
    jobs: Sequence[Runnable],
    parallel: int = 1,
    echo: Callable[[str], None] = print,
    poll: float = 1.0,
    report_every: float = 60.0,
    on_finish: Callable[[Runnable], None] | None = None,
    on_running: Callable[[Runnable], None] | None = None,
) -> None:
    """Run the jobs that are not done, ``parallel`` at a time, each as its own process (its
    output in its log); a progress line whenever a job starts or ends, and every
    ``report_every`` seconds; ``on_finish(job)`` as soon as a job succeeds (the pipeline
    archives it), ``on_running(job)`` for each running job every ``report_every`` seconds
    and when the run is stopped (the pipeline keeps its latest checkpoint). A job that
    fails, or whose ``on_finish`` fails, does not stop the others; the failures are
    reported at the end."""
    if parallel < 1:
        raise InputError(f"-j {parallel}: at least one replication at a time")
    for job in jobs:
        if job.done:
            echo(f"{job.name}: already trained")
    pending = [j for j in jobs if not j.done]
    progress = _Progress(jobs)
    running: dict[subprocess.Popen, Runnable] = {}
    failed: list[str] = []
    last_report = time.monotonic()

    def say(event: str) -> None:
        echo(progress.line(list(running.values()), len(pending), event))

    try:
        while pending or running:
            while pending and len(running) < parallel:
                job = pending.pop(0)
                running[_start(job)] = job
                say(f"started {job.name}")
            time.sleep(poll)
            for proc in [p for p in running if p.poll() is not None]:
                job = running.pop(proc)
                if proc.returncode == 0:
                    job.done = True
                    say(f"finished {job.name}")
                    if on_finish is not None:
                        try:
                            on_finish(job)
                        except EvorobotError as exc:
                            failed.append(f"{job.name} (trained, but: {exc})")
                            say(f"FAILED to keep {job.name}")
                else:
                    failed.append(f"{job.name} (exit {proc.returncode}, see {job.log})")
                    say(f"FAILED {job.name}")
            if running and time.monotonic() - last_report > report_every:
                last_report = time.monotonic()
                say("running")
                _each(on_running, running.values(), failed)
    finally:
        for proc in running:
            proc.terminate()
            proc.wait()
        _each(on_running, running.values(), failed)
    if failed:
        raise EvorobotError(
            f"{len(failed)} replication(s) failed: {'; '.join(failed)}; re-run to resume them"
        )


def _each(
    call: Callable[[Runnable], None] | None, jobs: Sequence[Runnable], failed: list[str]
) -> None:
    for job in list(jobs) if call is not None else ():
        try:
            call(job)
        except EvorobotError as exc:
            failed.append(f"{job.name} (while running: {exc})")


def _start(job: Runnable) -> subprocess.Popen:
    os.makedirs(job.folder, exist_ok=True)
    with open(job.log, "ab") as log:  # the child keeps its own descriptor
        return subprocess.Popen(
            job.command(), stdout=log, stderr=subprocess.STDOUT, env=launch.environment()
        )
