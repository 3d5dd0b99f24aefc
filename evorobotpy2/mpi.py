"""Evaluation on MPI processes (mpi4py), behind the same interface as the serial evaluator.

Rank 0 runs the algorithm; every rank, rank 0 included, evaluates tasks. Per evaluation the
root broadcasts the candidates' compact description (the center and the seeds: the workers
regenerate the noise vectors themselves), the tasks and the normalisation vector; each rank
runs the tasks ``i`` with ``i % size == rank``; the root gathers the results and puts them
back in task order. Every random number of a task comes from its seeds, so results do not
depend on the number of processes, and normalisation sums are merged in task order by the
algorithm, as in a serial run.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import traceback
from collections.abc import Sequence

import numpy as np

from . import launch
from .errors import EvorobotError
from .evaluation import Candidates, Result, Task, run_task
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
        ) from None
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


class MPIEvaluator:
    """The root's side: evaluate tasks on every rank of ``comm``."""

    def __init__(self, policy: Policy, comm) -> None:
        if comm.Get_rank() != 0:
            raise ValueError("MPIEvaluator runs on rank 0; other ranks run worker_loop()")
        self.policy = policy
        self.comm = comm
        self.nworkers = comm.Get_size()
        self._closed = False

    def evaluate(
        self, candidates: Candidates, tasks: Sequence[Task], normalization: np.ndarray | None
    ) -> list[Result]:
        tasks = list(tasks)
        self.comm.bcast(("evaluate", candidates, tasks, normalization), root=0)
        mine = evaluate_share(self.policy, candidates, tasks, normalization, 0, self.nworkers)
        gathered = self.comm.gather(mine, root=0)
        results: list[Result | None] = [None] * len(tasks)
        for rank, part in enumerate(gathered):
            if isinstance(part, str):
                raise EvorobotError(f"MPI rank {rank} failed while evaluating: {part}")
            for index, result in part:
                results[index] = result
        return results  # type: ignore[return-value]

    def close(self) -> None:
        if not self._closed:
            self.comm.bcast(("stop", None, None, None), root=0)
            self._closed = True


def evaluate_share(
    policy: Policy,
    candidates: Candidates,
    tasks: Sequence[Task],
    normalization: np.ndarray | None,
    rank: int,
    size: int,
) -> list[tuple[int, Result]]:
    if normalization is not None:
        policy.set_normalization(normalization)
    return [(i, run_task(policy, candidates, tasks[i])) for i in range(rank, len(tasks), size)]


def worker_loop(policy: Policy, comm) -> None:
    """A worker's side: evaluate shares of tasks until the root says stop."""
    rank, size = comm.Get_rank(), comm.Get_size()
    while True:
        command, candidates, tasks, normalization = comm.bcast(None, root=0)
        if command == "stop":
            return
        try:
            part: object = evaluate_share(policy, candidates, tasks, normalization, rank, size)
        except Exception as exc:  # sent to the root, which stops the run with the message
            part = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}"
        comm.gather(part, root=0)
