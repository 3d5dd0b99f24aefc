"""OpenAI-ES training runs: generations, post-evaluation, normalisation, checkpoints.

The optimiser (:mod:`evorobotpy2.algorithms.openaies`) only asks and tells; the episodes run
in an evaluator (serial or MPI) that a run is given; the :class:`~evorobotpy2.results.Recorder`
keeps the statistics and writes them. Environment seeds (:mod:`evorobotpy2.rollout`):

- training: one seed per evaluation unit of generation ``g``, from ``SeedSequence([seed,
  g])``: the mirrored pair with ``symseed = 1`` (both members meet the same conditions) and
  the individual with ``symseed = 0``;
- post-evaluation of each generation's best sample: episode ``t`` on ``seed + 100000 + t``.

This module is the registry's implementation of ``algo = OpenAI-ES``
(:class:`OpenAIESAlgorithm`).
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from . import checkpoint, mpi
from .algorithms import Algorithm, Helper, ProcessRole, Trainer
from .algorithms.openaies import OpenAIES
from .algorithms.sss import SSS
from .errors import EvorobotError, InputError
from .evaluation import (
    Batch,
    Candidates,
    Evaluator,
    FixedGenotypes,
    Result,
    SerialEvaluator,
    Task,
)
from .policies import Policy, make_policy
from .results import Recorder, RunResult
from .rollout import Episode, StepHook, postevaluation_seed, training_seeds

if TYPE_CHECKING:
    from .config import Config


def training_tasks(
    run_seed: int, generation: int, popsize: int, episodes: int, symseed: int
) -> list[Task]:
    """One task per individual; with ``symseed = 1`` mirrored pairs share their seed."""
    units = popsize // 2 if symseed == 1 else popsize
    seeds = training_seeds(run_seed, generation, units)
    return [Task(i, seeds[i // 2 if symseed == 1 else i], episodes) for i in range(popsize)]


@dataclass
class PendingPost:
    """A generation whose best sample is still to be post-evaluated."""

    batch: Batch  # the best sample and its post-evaluation tasks
    bestsam: float
    avgfit: float
    weightsize: float
    vector: np.ndarray  # what bestS/bestgS would hold (the normalisation in use now)

    @property
    def collects(self) -> bool:
        """Whether it collects normalisation data (then the next population must wait)."""
        return any(t.collect_normalization for t in self.batch.tasks)


@dataclass
class EvolutionState:
    """What a run carries from one generation to the next, beside the optimiser and the
    recorder."""

    best_vector: np.ndarray | None = None
    bestg_vector: np.ndarray | None = None
    norm_sums: np.ndarray | None = None  # collected count, sums, sums of squares
    norm_due: float = 0.0  # post-evaluation episodes that should have collected so far
    norm_done: int = 0  # post-evaluation episodes that did collect
    timing: list[float] = field(default_factory=lambda: [0.0, 0.0])  # total, outside eval


# algo -> its optimiser (ask/tell; ``popsize``, ``symmetric``, ``best_index``,
# ``weightsize``, ``state_dict``): the run around it is the same for both.
OPTIMIZERS = {"OpenAI-ES": OpenAIES, "SSS": SSS}


class EvolutionRun:
    """One replication (one seed) of an evolutionary algorithm (OpenAI-ES, SSS) on the
    ini's problem."""

    def __init__(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        evaluator: Evaluator | None = None,
        policy: Policy | None = None,
        progress: Callable[[str], None] | None = None,
    ) -> None:
        self.config = config
        self.seed = seed
        self.outdir = outdir
        self.policy = policy if policy is not None else make_policy(config)
        self.evaluator = evaluator if evaluator is not None else SerialEvaluator(self.policy)
        self.paths = config.run_paths(outdir, seed)
        self.recorder = Recorder(
            self.paths, config.maxsteps_budget, progress, config.exp.tensorboard
        )
        center = self.policy.init_genotype(seed)
        self.es = OPTIMIZERS[config.exp.algo](config.algo, center, seed)
        self.state = EvolutionState(norm_sums=self.policy.initial_normalization_sums())
        self._pending: PendingPost | None = None  # a post-evaluation left for the next phase
        self.normalization = self.policy.normalization
        self.recorder.last = (math.nan, math.nan, float(np.mean(np.abs(center))))

    @property
    def popsize(self) -> int:
        return self.es.popsize

    @property
    def finished(self) -> bool:
        return self.recorder.finished

    def generation(self) -> None:
        """Evaluate one population (with the previous generation's deferred
        post-evaluation, in one call) and update the center; post-evaluate its best sample
        now if that post-evaluation collects normalisation data, else defer it to the next
        generation (:meth:`flush` when there is none).

        A deferred post-evaluation changes nothing the next population meets (the
        normalisation only changes after a collecting one), so the files are those of
        evaluating everything in order; it lets the post-evaluation's few episodes run
        beside the population's on other processes. If the post-evaluation spends the
        budget, the population evaluated beside it is dropped, as if never asked.
        """
        t0 = time.perf_counter()
        cfg = self.config
        samples = self.es.ask()
        tasks = training_tasks(
            self.seed, self.es.generation, self.popsize, cfg.policy.episodes, int(self.es.symmetric)
        )
        pending, self._pending = self._pending, None
        batches = (
            [Batch(samples, tasks)] if pending is None else [pending.batch, Batch(samples, tasks)]
        )
        results, eval_seconds = self._evaluate(batches)
        if pending is not None:
            self._finish(pending, results.pop(0))
            if self.finished:
                self.es.forget()  # the budget is spent: this population never was
                self._account(t0, eval_seconds)
                return
        post = self._tell(samples, results[0])
        if post.collects:
            post_results, seconds = self._evaluate([post.batch])
            self._finish(post, post_results[0])
            eval_seconds += seconds
        else:
            self._pending = post
        self._account(t0, eval_seconds)

    def _evaluate(self, batches: list[Batch]) -> tuple[list[list[Result]], float]:
        """The evaluator's results for ``batches``, and the seconds it took."""
        t = time.perf_counter()
        results = self.evaluator.evaluate(batches, self.normalization)
        return results, time.perf_counter() - t

    def _tell(self, samples: Candidates, results: list[Result]) -> PendingPost:
        """Count the population's steps, update the optimiser with its fitnesses, and
        return its best sample's post-evaluation, still to run."""
        fitness = self._fitness(results)
        self.recorder.add_steps(sum(r.steps for r in results))
        best = self.es.best_index(fitness)
        bestsol = np.array(samples.genotype(best), copy=True)
        self.es.tell(fitness)
        return PendingPost(
            batch=Batch(FixedGenotypes((bestsol,)), self._post_tasks()),
            bestsam=float(fitness[best]),
            avgfit=float(np.mean(fitness)),
            weightsize=self.es.weightsize,
            vector=self.policy.agent_vector(bestsol),
        )

    def _account(self, t0: float, eval_seconds: float) -> None:
        total = time.perf_counter() - t0
        self.state.timing[0] += total
        self.state.timing[1] += total - eval_seconds

    def flush(self) -> None:
        """Post-evaluate the last generation's best sample, if still to do."""
        pending, self._pending = self._pending, None
        if pending is not None:
            t0 = time.perf_counter()
            results, seconds = self._evaluate([pending.batch])
            self._finish(pending, results[0])
            self._account(t0, seconds)

    def _post_tasks(self) -> list[Task]:
        """The post-evaluation's episodes; about 1% of the generation's episodes collect
        normalisation data."""
        cfg, st = self.config, self.state
        st.norm_due += self.popsize * cfg.policy.episodes / 100.0
        tasks = []
        for t in range(cfg.post_episodes):
            collect = self.policy.adapts_normalization and st.norm_done < st.norm_due
            if collect:
                st.norm_done += 1
            tasks.append(Task(0, postevaluation_seed(self.seed, t), 1, collect, evaluation=True))
        return tasks

    def _finish(self, post: PendingPost, results: list[Result]) -> None:
        """Record a generation once its best sample is post-evaluated."""
        st, rec = self.state, self.recorder
        rec.add_steps(sum(r.steps for r in results))
        collected = False
        for r in results:
            if r.normalization_sums is not None:
                st.norm_sums = st.norm_sums + r.normalization_sums
                collected = True
        gfit = float(np.mean([r.fitness if r.finite else -math.inf for r in results]))
        improved = rec.record(
            sample_fitness=post.bestsam,
            postevaluation=gfit,
            bestsam=post.bestsam,
            avgfit=post.avgfit,
            weightsize=post.weightsize,
        )
        if improved.best:
            st.best_vector = post.vector
        if improved.bestg:
            st.bestg_vector = post.vector
        if collected:
            self.policy.apply_normalization_sums(st.norm_sums)
            self.normalization = self.policy.normalization

    def _fitness(self, results: list[Result]) -> np.ndarray:
        fitness = np.array([r.fitness for r in results], dtype=np.float64)
        bad = np.array([not (r.finite and math.isfinite(r.fitness)) for r in results])
        if bad.any():
            # A non-finite evaluation gets the generation's lowest fitness, so that it
            # cannot poison the gradient.
            self.recorder.nonfinite += int(bad.sum())
            good = fitness[~bad]
            fitness[bad] = good.min() if good.size else 0.0
        return fitness

    def save(self) -> None:
        """Write bestS, bestgS, statS and S.fit (each atomically)."""
        os.makedirs(self.outdir, exist_ok=True)
        if self.state.best_vector is not None:
            self.policy.save_agent(self.paths.best, self.state.best_vector)
        if self.state.bestg_vector is not None:
            self.policy.save_agent(self.paths.bestg, self.state.bestg_vector)
        self.recorder.save()

    # ------------------------------------------------------------------ checkpoints
    def save_checkpoint(self) -> None:
        os.makedirs(self.outdir, exist_ok=True)
        st = self.state
        arrays = {
            **self.es.state_dict(),
            **self.recorder.state(),
            "best_vector": st.best_vector,
            "bestg_vector": st.bestg_vector,
            "norm_sums": st.norm_sums,
            "norm_due": st.norm_due,
            "norm_done": st.norm_done,
            "normalization": self.normalization,
        }
        checkpoint.save_arrays(self.paths.checkpoint, self.config, self.seed, arrays)

    def resume(self) -> None:
        """Continue from this run's checkpoint (refused if the ini changed the run)."""
        a = checkpoint.load_arrays(self.paths.checkpoint, self.config, self.seed)
        self.es.load_state_dict(a)
        self.recorder.load_state(a)
        self.state = EvolutionState(
            best_vector=a.get("best_vector"),
            bestg_vector=a.get("bestg_vector"),
            norm_sums=np.array(a["norm_sums"], dtype=np.float64),
            norm_due=float(a["norm_due"]),
            norm_done=int(a["norm_done"]),
        )
        if "normalization" in a:
            self.normalization = np.array(a["normalization"], dtype=np.float64)
            self.policy.set_normalization(self.normalization)

    # ------------------------------------------------------------------ the loop
    def run(self, pause_at: int | None = None) -> RunResult:
        """Train until the step budget is spent; save the files and a checkpoint every
        ``saveeach`` minutes and at the end (and a checkpoint before the first generation,
        so that a run is always resumable). ``pause_at``: stop after the first generation
        that reaches that many steps, saved as at a periodic checkpoint (a resumed run
        continues it)."""
        last_save = time.monotonic()
        save_every = self.config.algo.saveeach * 60.0
        self.save_checkpoint()
        while not self.finished:
            if pause_at is not None and self.recorder.steps >= pause_at:
                break
            self.generation()
            if time.monotonic() - last_save > save_every:
                self.flush()  # a checkpoint is taken between two whole generations
                self.save()
                self.save_checkpoint()
                last_save = time.monotonic()
        self.flush()
        self.save()
        self.save_checkpoint()
        self.recorder.close()
        total, outside = self.state.timing
        return self.recorder.result(outside / total if total > 0 else 0.0)


# ---------------------------------------------------------------------- the registry's API
@dataclass
class Workers:
    """What ``train`` gets for ``-w``: the evaluator the root uses and the policy behind it."""

    policy: Policy
    evaluator: Evaluator

    def describe(self) -> str:
        return f"workers {self.evaluator.nworkers}"


class EvolvedAgent:
    """An agent file on its ini's policy."""

    def __init__(
        self,
        config: Config,
        path: str,
        render_mode: str | None = None,
        render_kwargs: dict | None = None,
    ) -> None:
        if not os.path.isfile(path):
            raise InputError(f"{path}: genotype file not found")
        self.policy = make_policy(config, render_mode=render_mode, render_kwargs=render_kwargs)
        self.env = self.policy.env
        try:
            self.policy.load_agent(path)
        except Exception:
            self.policy.close()
            raise

    def episode(self, env_seed: int | None, on_step: StepHook | None = None) -> Episode:
        return self.policy.episode(env_seed, on_step, evaluation=True)

    def close(self) -> None:
        self.policy.close()


class OpenAIESAlgorithm(Algorithm):
    """The registry's implementation of ``algo = OpenAI-ES``."""

    @contextlib.contextmanager
    def workers(self, config: Config, n: int, argv: Sequence[str]) -> Iterator[ProcessRole]:
        """``-w n``: relaunch the command under ``mpiexec -n n`` (this process is then a
        helper: the relaunched command did the work); under MPI, rank 0 trains with an MPI
        evaluator and the other ranks evaluate until it is done (helpers); else a serial
        evaluator."""
        config.algorithm.workers_rule.check(config, n)
        if n > 1 and not mpi.launched_by_mpi():
            status = mpi.relaunch(n, argv)
            if status != 0:
                command = " ".join(a for a in argv if a != "--resume")
                raise EvorobotError(
                    f"the MPI run stopped (mpiexec exit status {status}: a process died or "
                    f"failed); its files and checkpoints are kept: continue with "
                    f"es.py {command} --resume"
                )
            yield Helper(f"{n} MPI processes trained")
            return
        comm = mpi.world() if mpi.launched_by_mpi() else None
        policy = make_policy(config)
        # The static dealing, for comparisons (bench/bench_mpi.py): EVOROBOTPY2_DEALING=static.
        dealing = os.environ.get("EVOROBOTPY2_DEALING", "dynamic")
        try:
            if comm is not None and comm.Get_size() > 1:
                if comm.Get_rank() != 0:
                    mpi.worker_loop(policy, comm, dealing)
                    yield Helper(f"MPI rank {comm.Get_rank()} evaluated for rank 0")
                    return
                evaluator: Evaluator = mpi.MPIEvaluator(policy, comm, dealing)
            else:
                evaluator = SerialEvaluator(policy)
            try:
                pool = Workers(policy, evaluator)
                describe = getattr(policy, "describe", None)
                yield Trainer(pool, pool.describe(), tuple(describe() if describe else ()))
            finally:
                evaluator.close()
        finally:
            policy.close()

    def train(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        *,
        workers: Workers | None = None,
        progress: Callable[[str], None] | None = None,
        resume: bool = False,
        pause_at: int | None = None,
    ) -> RunResult:
        """Train one replication; without ``workers``, on one process; ``pause_at``: stop
        at about that many steps (:meth:`EvolutionRun.run`)."""
        if workers is None:
            policy = make_policy(config)
            try:
                pool = Workers(policy, SerialEvaluator(policy))
                return self.train(
                    config,
                    seed,
                    outdir,
                    workers=pool,
                    progress=progress,
                    resume=resume,
                    pause_at=pause_at,
                )
            finally:
                policy.close()
        run = EvolutionRun(
            config,
            seed,
            outdir,
            evaluator=workers.evaluator,
            policy=workers.policy,
            progress=progress,
        )
        if resume:
            run.resume()
        return run.run(pause_at)

    def load_agent(
        self,
        config: Config,
        path: str,
        render_mode: str | None = None,
        render_kwargs: dict | None = None,
    ) -> EvolvedAgent:
        return EvolvedAgent(config, path, render_mode, render_kwargs)

    def save_initial_agent(self, config: Config, seed: int, path: str) -> bool:
        """Write the agent replication ``seed`` starts from (generation 0's center with the
        policy's initial normalisation), as a bestgS file would hold it."""
        policy = make_policy(config)
        try:
            policy.save_agent(path, policy.agent_vector(policy.init_genotype(seed)))
        finally:
            policy.close()
        return True
