"""Running a reproduction's replications on this machine: each as its own process (the
command a lone run, ``--print-commands`` or a SLURM task gets), ``parallel`` at a time, with
one combined progress line.

Progress comes from the replications' own files: the status file every run keeps beside
its outputs (:meth:`evorobotpy2.results.RunPaths.status`: steps done and budget, rewritten
at every record), so a resumed replication reports where it is from its first line.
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
    what its status file said when this run began, or, with no status file then, what it
    first says: a run resumed from a checkpoint brought from elsewhere (the archive's
    unfinished one) reports its steps so far only once it runs, and those steps are not
    this run's work. A baseline only goes down: a replication that resumes from a
    checkpoint behind its status file reports fewer steps than the file said."""

    jobs: Sequence[Runnable]
    clock: Callable[[], float] = time.monotonic
    start: float = field(init=False)
    at_start: dict[int, int | None] = field(default_factory=dict)  # steps done before this run

    def __post_init__(self) -> None:
        self.start = self.clock()
        self.at_start = {id(j): _reported(j) for j in self.jobs if not j.done}

    def _baseline(self, job: Runnable) -> int | None:
        # A run stopped between checkpoints resumes from its last checkpoint, behind what
        # its status file said: the steps it trains again are this run's work.
        now, base = _reported(job), self.at_start[id(job)]
        if base is None or (now is not None and now < base):
            self.at_start[id(job)] = now
        return self.at_start[id(job)]

    def line(self, running: Sequence[Runnable], waiting: int, event: str) -> str:
        mine = [(j, self._baseline(j)) for j in self.jobs if id(j) in self.at_start]
        work = sum(j.budget - (base or 0) for j, base in mine)
        done_here = sum(steps_done(j) - base for j, base in mine if base is not None)
        left = time_left(work, done_here, self.clock() - self.start)
        now = ", ".join(f"{j.name} {steps_done(j) / j.budget:.0%}" for j in running)
        total = len(self.jobs)
        return (
            f"[{sum(j.done for j in self.jobs)}/{total} done, {len(running)} running, "
            f"{waiting} waiting, time left {format_duration(left)}] {event}"
            + (f" | {now}" if now else "")
        )


def _reported(job: Runnable) -> int | None:
    """The steps its status file reports, None without one."""
    return steps_done(job) if read_status(job.status) else None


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
