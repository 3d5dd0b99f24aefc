"""Evaluation on MPI processes (mpi4py), behind the same interface as the serial evaluator.

Rank 0 runs the algorithm; every rank, rank 0 included, evaluates tasks. Per evaluation the
root broadcasts the candidates' compact description (the center and the seeds: the workers
regenerate the noise vectors themselves), the tasks and the normalisation vector, then
deals the tasks dynamically:

- every worker gets two task indices at the start: one to run, one in hand;
- a worker sends each result to rank 0 as soon as it has it, and rank 0 answers with the
  next task index (or "none left"), which arrives while the worker runs the task in hand:
  a worker never waits for rank 0, and a worker that drew short episodes simply runs more;
- rank 0 takes the next task for itself whenever it finishes one, and looks at its
  messages every few steps of its own episodes (the rollout loop's hook) and between its
  tasks; once no task is left for it, it polls with short sleeps until the last result.

Why this progresses with MPICH, which makes no asynchronous progress: every message is
small (an index one way, a result the other) and is received by a process that calls MPI
on its own schedule: workers in their blocking receive of the next index, rank 0 in its
``Iprobe`` every few simulation steps. Nothing waits for a process that is busy computing
(an earlier one-sided counter did: its fetch-and-add progressed only when rank 0 entered
MPI). No process spins: rank 0 sleeps between looks once it has nothing to run, workers
have a task in hand.

Results are put back in task order, and every random number of a task comes from its
seeds, so results do not depend on the number of processes nor on who ran what;
normalisation sums are merged in task order by the algorithm, as in a serial run.
``dealing = "static"`` (task ``i`` to rank ``i % size``) is kept for comparison.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
import traceback
from collections import deque
from collections.abc import Sequence

import numpy as np

from . import launch
from .errors import EvorobotError
from .evaluation import Batch, Result, Work, warm_up
from .policies import Policy

# Variables that MPI launchers (MPICH/Hydra, Open MPI, Intel MPI, PMIx, SLURM) set.
LAUNCH_VARIABLES = ("PMI_SIZE", "PMI_RANK", "OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS")
RELAUNCHED = "EVOROBOTPY2_MPI_RELAUNCHED"


def launched_by_mpi() -> bool:
    return any(name in os.environ for name in LAUNCH_VARIABLES)


def world():
    """MPI.COMM_WORLD (importing mpi4py initialises MPI)."""
    try:
        from mpi4py import MPI
    except ImportError as exc:
        raise EvorobotError(
            f"MPI evaluation needs mpi4py and an MPI runtime: pip install mpi4py mpich ({exc})"
        ) from exc
    return MPI.COMM_WORLD


def find_mpiexec() -> str:
    """The MPI launcher: the one beside the interpreter first (the mpich wheel puts it
    there, matching the MPI library mpi4py uses, whether or not the environment is on
    PATH), else ``mpiexec`` or ``mpirun`` on PATH."""
    beside = os.path.join(os.path.dirname(sys.executable), "mpiexec")
    if os.access(beside, os.X_OK):
        return beside
    found = shutil.which("mpiexec") or shutil.which("mpirun")
    if found is None:
        raise EvorobotError("-w needs an MPI launcher (mpiexec): pip install mpi4py mpich")
    return found


def relaunch(nprocs: int, argv: Sequence[str]) -> int:
    """Run ``es.py ARGV`` again under ``mpiexec -n nprocs`` and return its exit status."""
    env = launch.environment({RELAUNCHED: "1"})
    cmd = [find_mpiexec(), "-n", str(nprocs), *launch.command("es", argv)]
    return subprocess.call(cmd, env=env)


TAG_TASK, TAG_RESULT = 11, 12
NO_TASK = -1  # nothing left in this phase: stop
NOT_NOW = -2  # nothing in hand for now: ask again when idle
POLL_EVERY = 8  # steps of rank 0's own episodes between two looks at the workers' messages
IDLE_SLEEP = 0.0001  # seconds rank 0 sleeps between looks when it has no task of its own


class MPIEvaluator:
    """The root's side: evaluate tasks on every rank of ``comm``, rank 0 included.

    ``dealing = "dynamic"`` (the default): tasks are handed out in task order as ranks ask
    for them (see the module docstring); ``"static"``: task ``i`` goes to rank
    ``i % size`` before anyone knows its length (the earlier dealing, kept for comparison).
    """

    def __init__(self, policy: Policy, comm, dealing: str = "dynamic") -> None:
        if comm.Get_rank() != 0:
            raise ValueError("MPIEvaluator runs on rank 0; other ranks run worker_loop()")
        if dealing not in DEALINGS:
            raise ValueError(f"dealing must be one of {', '.join(DEALINGS)}, got {dealing!r}")
        self.policy = policy
        self.comm = comm
        self.dealing = dealing
        self.nworkers = comm.Get_size()
        self._closed = False
        warm_up(policy)

    def evaluate(
        self, batches: Sequence[Batch], normalization: np.ndarray | None
    ) -> list[list[Result]]:
        work = Work(batches)
        self.comm.bcast(("evaluate", work.batches, normalization), root=0)
        if normalization is not None:
            self.policy.set_normalization(normalization)
        if self.dealing == "static":
            return work.split(self._static(work))
        return work.split(_Dealer(self.comm, self.policy, work).run())

    def _static(self, work: Work) -> list[Result]:
        size = self.nworkers
        mine = [(k, work.run(self.policy, k)) for k in range(0, len(work), size)]
        gathered = self.comm.gather(mine, root=0)
        results: list[Result | None] = [None] * len(work)
        for rank, part in enumerate(gathered):
            if isinstance(part, str):
                raise EvorobotError(f"MPI rank {rank} failed while evaluating: {part}")
            for index, result in part:
                results[index] = result
        return results  # type: ignore[return-value]

    def close(self) -> None:
        if not self._closed:
            self.comm.bcast(("stop", None, None), root=0)
            self._closed = True


DEALINGS = ("dynamic", "static")


class _Dealer:
    """One evaluation's dynamic dealing on rank 0 (see the module docstring).

    Every result a worker sends gets one answer: a task, :data:`NOT_NOW` or
    :data:`NO_TASK`. A worker holds up to two tasks (the one it runs, one in hand) while
    plenty are left; once no more are left than there are ranks, it gets the next only when
    it has nothing left, so that the last tasks go to whoever is idle.
    """

    def __init__(self, comm, policy: Policy, work: Work) -> None:
        self.comm, self.policy, self.work = comm, policy, work
        self.results: list[Result | None] = [None] * len(work)
        self.missing = len(work)
        self.next = 0
        self.failure: str | None = None
        self.size = comm.Get_size()
        self.holding = [0] * self.size  # tasks given to each worker and not returned
        self._steps = 0
        from mpi4py import MPI

        self._status = MPI.Status()
        self._any = MPI.ANY_SOURCE

    @property
    def left(self) -> int:
        return len(self.work) - self.next

    def _take(self) -> int:
        self.next += 1
        return self.next - 1

    def answer(self, worker: int) -> int:
        """What worker ``worker`` gets now."""
        if self.left == 0:
            return NO_TASK
        if self.holding[worker] == 0 or self.left > self.size:
            self.holding[worker] += 1
            return self._take()
        return NOT_NOW

    def serve(self) -> None:
        """Take every message that has arrived and answer each."""
        comm, status = self.comm, self._status
        while comm.Iprobe(source=self._any, tag=TAG_RESULT, status=status):
            source = status.Get_source()
            index, result = comm.recv(source=source, tag=TAG_RESULT)
            if index is not None:  # a result (else: an idle worker asking)
                self.holding[source] -= 1
                if isinstance(result, str):
                    self.failure = self.failure or f"MPI rank {source} failed: {result}"
                    result = None
                self.results[index] = result
                self.missing -= 1
            comm.send(self.answer(source), dest=source, tag=TAG_TASK)

    def _poll(self, env, step: int, total: float, info: dict) -> None:
        self._steps += 1
        if self._steps % POLL_EVERY == 0:
            self.serve()

    def run(self) -> list[Result]:
        for worker in range(1, self.size):
            self.comm.send(self.answer(worker), dest=worker, tag=TAG_TASK)
        for worker in range(1, self.size):
            self.comm.send(self.answer(worker), dest=worker, tag=TAG_TASK)
        while self.missing:
            mine = self._take() if self.left else NO_TASK
            if mine == NO_TASK:
                self.serve()
                if self.missing:
                    time.sleep(IDLE_SLEEP)
                continue
            self.results[mine] = self.work.run(self.policy, mine, on_step=self._poll)
            self.missing -= 1
            self.serve()
        if self.failure:
            raise EvorobotError(self.failure)
        return self.results  # type: ignore[return-value]


def worker_loop(policy: Policy, comm, dealing: str = "dynamic") -> None:
    """A worker's side: evaluate tasks until the root says stop."""
    rank, size = comm.Get_rank(), comm.Get_size()
    warm_up(policy)
    while True:
        command, batches, normalization = comm.bcast(None, root=0)
        if command == "stop":
            return
        work = Work(batches)
        if normalization is not None:
            policy.set_normalization(normalization)
        if dealing == "static":
            try:
                part: object = [(k, work.run(policy, k)) for k in range(rank, len(work), size)]
            except Exception as exc:  # sent to the root, which stops the run with the message
                part = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}"
            comm.gather(part, root=0)
            continue
        held = deque([comm.recv(source=0, tag=TAG_TASK), comm.recv(source=0, tag=TAG_TASK)])
        pending = None  # the answer to our last message
        while True:
            if not held:  # nothing in hand: the answer to our last result, or ask
                if pending is None:
                    comm.send((None, None), dest=0, tag=TAG_RESULT)
                    pending = comm.irecv(source=0, tag=TAG_TASK)
                held.append(pending.wait())
                pending = None
            index = held.popleft()
            if index == NOT_NOW:
                continue
            if index == NO_TASK:
                break
            try:
                result: object = work.run(policy, index)
            except Exception as exc:  # sent to the root, which stops the run with the message
                result = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}"
            comm.send((index, result), dest=0, tag=TAG_RESULT)
            if pending is not None:
                held.append(pending.wait())
            pending = comm.irecv(source=0, tag=TAG_TASK)
        if pending is not None:
            pending.wait()
