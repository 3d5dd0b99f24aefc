"""The OpenAI-ES training run: generations, post-evaluation, normalisation, files, progress.

The optimiser (:mod:`evorobotpy2.algorithms.openaies`) only asks and tells; the episodes run
in an evaluator (serial or MPI) that this module is given. Environment seeds:

- training: the seeds of generation ``g`` are ``SeedSequence([seed, g]).generate_state(n)``,
  one per evaluation unit: the mirrored pair with ``symseed = 1`` (both members meet the
  same conditions) and the individual with ``symseed = 0``. An evaluation's first episode
  resets with that seed, the following ones continue the environment's generator;
- post-evaluation of each generation's best sample: episode ``t`` on seed
  ``seed + 100000 + t``, as evorobotpy2 does.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .algorithms.openaies import OpenAIES
from .checkpoint import checkpoint_path, load_checkpoint, save_checkpoint
from .config import Config
from .evaluation import Evaluator, FixedGenotypes, Result, SerialEvaluator, Task
from .policy import Policy
from .results import fit_line, run_paths, save_npy, save_text

POSTEVAL_SEED_OFFSET = 100000


def evaluation_seeds(run_seed: int, generation: int, units: int) -> list[int]:
    """The environment seeds of one generation's evaluation units."""
    return np.random.SeedSequence([run_seed, generation]).generate_state(units).tolist()


def training_tasks(
    run_seed: int, generation: int, popsize: int, episodes: int, symseed: int
) -> list[Task]:
    """One task per individual; with ``symseed = 1`` mirrored pairs share their seed."""
    units = popsize // 2 if symseed == 1 else popsize
    seeds = evaluation_seeds(run_seed, generation, units)
    return [Task(i, seeds[i // 2 if symseed == 1 else i], episodes) for i in range(popsize)]


@dataclass
class GenerationReport:
    """What the progress line and the benchmarks read after each generation."""

    seed: int
    generation: int
    steps: int
    maxsteps: int
    bestfit: float
    bestgfit: float
    bestsam: float
    avgfit: float
    weightsize: float
    nonfinite: int
    eval_seconds: float
    total_seconds: float
    elapsed: float

    steps_done_here: int = 0  # steps of this process's run (a resumed run counts anew)

    def line(self) -> str:
        pct = self.steps / float(self.maxsteps) * 100
        rate = self.steps_done_here / self.elapsed if self.elapsed > 0 else 0.0
        left = (self.maxsteps - self.steps) / rate if rate > 0 else math.inf
        text = (
            f"Seed {self.seed} ({pct:.1f}%) gen {self.generation} msteps {self.steps // 1000000} "
            f"bestfit {self.bestfit:.2f} bestgfit {self.bestgfit:.2f} bestsam {self.bestsam:.2f} "
            f"avg {self.avgfit:.2f} weightsize {self.weightsize:.2f} "
            f"steps/s {rate:.0f} left {format_duration(max(left, 0.0))}"
        )
        if self.nonfinite:
            text += f" nonfinite {self.nonfinite}"
        return text


def format_duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s"


@dataclass
class RunSummary:
    """How a run went, for the closing line."""

    seconds: float
    steps: int
    outside_share: float  # share of generation time spent outside evaluation

    def line(self) -> str:
        minutes, seconds = divmod(int(self.seconds), 60)
        rate = self.steps / self.seconds if self.seconds > 0 else 0.0
        return (
            f"Simulation time: {minutes}m{seconds}s, {rate:.0f} steps/s, "
            f"{self.outside_share * 100:.2f}% of generation time outside evaluation"
        )


@dataclass
class RunState:
    """Everything a run carries from one generation to the next, beside the optimiser."""

    steps: int = 0
    bestfit: float = -math.inf
    bestgfit: float = -math.inf
    best_vector: np.ndarray | None = None
    bestg_vector: np.ndarray | None = None
    stat: list[float] = field(default_factory=list)
    norm_data: np.ndarray | None = None  # collected count, sums, sums of squares
    norm_due: float = 0.0  # post-evaluation episodes that should have collected so far
    norm_done: int = 0  # post-evaluation episodes that did collect
    nonfinite: int = 0  # individuals whose evaluation met a non-finite value


class EvolutionRun:
    """One replication (one seed) of OpenAI-ES on the ini's problem."""

    def __init__(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        evaluator: Evaluator | None = None,
        policy: Policy | None = None,
    ) -> None:
        self.config = config
        self.seed = seed
        self.outdir = outdir
        self.paths = run_paths(outdir, seed)
        if policy is None:
            policy = getattr(evaluator, "policy", None) or Policy(config)
        self.policy = policy
        self.evaluator = evaluator if evaluator is not None else SerialEvaluator(self.policy)
        self.summary: RunSummary | None = None
        algo = config.algo
        self.maxsteps = int(round(algo.maxmsteps * 1_000_000))
        center = self.policy.net.init_weights(seed)
        self.es = OpenAIES(algo, center, seed)
        self.state = RunState(norm_data=self.policy.net.normalization_data)
        self.normalization = self.policy.net.normalization
        self.bestsam = math.nan
        self.avgfit = math.nan
        self.weightsize = float(np.mean(np.abs(center)))

    @property
    def popsize(self) -> int:
        return self.es.popsize

    @property
    def finished(self) -> bool:
        return self.state.steps >= self.maxsteps

    def _file_vector(self, genotype: np.ndarray) -> np.ndarray:
        if self.policy.normalize:
            return np.concatenate([genotype, self.normalization])
        return genotype.copy()

    def generation(self) -> GenerationReport:
        """Evaluate one population, post-evaluate its best, update the center."""
        t0 = time.perf_counter()
        cfg, st = self.config, self.state
        samples = self.es.ask()
        gen = self.es.generation
        tasks = training_tasks(self.seed, gen, self.popsize, cfg.policy.episodes, cfg.algo.symseed)
        norm = self.normalization if self.policy.normalize else None
        t_eval = time.perf_counter()
        results = self.evaluator.evaluate(samples, tasks, norm)
        eval_seconds = time.perf_counter() - t_eval
        fitness = self._fitness(results)
        st.steps += sum(r.steps for r in results)

        # Ties go to the highest index, as evorobotpy2's ascending sort leaves them.
        order = np.argsort(fitness, kind="stable")
        best = int(order[-1])
        self.bestsam = float(fitness[best])
        self.avgfit = float(np.mean(fitness))
        bestsol = samples.genotype(best)
        if self.bestsam > st.bestfit:
            st.bestfit = self.bestsam
            st.best_vector = self._file_vector(bestsol)

        t_eval = time.perf_counter()
        gfit, collected = self._post_evaluate(bestsol, norm)
        eval_seconds += time.perf_counter() - t_eval
        if gfit > st.bestgfit:
            st.bestgfit = gfit
            st.bestg_vector = self._file_vector(bestsol)

        self.es.tell(fitness)
        self.weightsize = float(np.mean(np.abs(self.es.center)))
        st.stat.extend(
            [st.steps, st.bestfit, st.bestgfit, self.bestsam, self.avgfit, self.weightsize]
        )
        if collected:
            net = self.policy.net
            net.set_normalization_data(st.norm_data)
            net.update_normalization()
            self.normalization = net.normalization
        return GenerationReport(
            seed=self.seed,
            generation=self.es.generation,
            steps=st.steps,
            maxsteps=self.maxsteps,
            bestfit=st.bestfit,
            bestgfit=st.bestgfit,
            bestsam=self.bestsam,
            avgfit=self.avgfit,
            weightsize=self.weightsize,
            nonfinite=st.nonfinite,
            eval_seconds=eval_seconds,
            total_seconds=time.perf_counter() - t0,
            elapsed=0.0,
        )

    def _fitness(self, results: list[Result]) -> np.ndarray:
        fitness = np.array([r.fitness for r in results], dtype=np.float64)
        bad = np.array([not (r.finite and math.isfinite(r.fitness)) for r in results])
        if bad.any():
            # A non-finite evaluation gets the generation's lowest fitness, so that it
            # cannot poison the gradient.
            self.state.nonfinite += int(bad.sum())
            good = fitness[~bad]
            fitness[bad] = good.min() if good.size else 0.0
        return fitness

    def _post_evaluate(self, bestsol: np.ndarray, norm: np.ndarray | None) -> tuple[float, bool]:
        """Post-evaluate ``bestsol``; collect normalisation data in ~1% of the episodes."""
        cfg, st = self.config, self.state
        npost = cfg.post_episodes
        st.norm_due += self.popsize * cfg.policy.episodes / 100.0
        tasks = []
        for t in range(npost):
            collect = self.policy.normalize and st.norm_done < st.norm_due
            if collect:
                st.norm_done += 1
            tasks.append(Task(0, self.seed + POSTEVAL_SEED_OFFSET + t, 1, collect))
        results = self.evaluator.evaluate(FixedGenotypes((bestsol,)), tasks, norm)
        st.steps += sum(r.steps for r in results)
        collected = False
        for r in results:
            if r.normalization_data is not None:
                st.norm_data = st.norm_data + r.normalization_data
                collected = True
        fits = [r.fitness if r.finite else -math.inf for r in results]
        return float(np.mean(fits)), collected

    def save(self) -> None:
        """Write bestS, bestgS, statS and S.fit (each atomically)."""
        os.makedirs(self.outdir, exist_ok=True)
        st = self.state
        if st.best_vector is not None:
            save_npy(self.paths["best"], st.best_vector)
        if st.bestg_vector is not None:
            save_npy(self.paths["bestg"], st.bestg_vector)
        save_npy(self.paths["stat"], np.array(st.stat, dtype=np.float64))
        save_text(
            self.paths["fit"],
            fit_line(
                self.seed,
                st.steps / float(self.maxsteps) * 100,
                self.es.generation,
                st.steps,
                st.bestfit,
                st.bestgfit,
                self.bestsam,
                self.avgfit,
                self.weightsize,
            ),
        )

    # ------------------------------------------------------------------ checkpoints
    def state_arrays(self) -> dict[str, object]:
        st = self.state
        es = self.es.state_dict()
        return {
            "center": es["center"],
            "m": es["m"],
            "v": es["v"],
            "generation": es["generation"],
            "steps": st.steps,
            "bestfit": st.bestfit,
            "bestgfit": st.bestgfit,
            "best_vector": st.best_vector,
            "bestg_vector": st.bestg_vector,
            "stat": np.array(st.stat, dtype=np.float64),
            "norm_data": st.norm_data,
            "norm_due": st.norm_due,
            "norm_done": st.norm_done,
            "nonfinite": st.nonfinite,
            "normalization": self.normalization,
            "last": np.array([self.bestsam, self.avgfit, self.weightsize]),
        }

    def load_arrays(self, a: dict[str, np.ndarray]) -> None:
        self.es.load_state_dict(
            {"center": a["center"], "m": a["m"], "v": a["v"], "generation": a["generation"]}
        )
        self.state = RunState(
            steps=int(a["steps"]),
            bestfit=float(a["bestfit"]),
            bestgfit=float(a["bestgfit"]),
            best_vector=a.get("best_vector"),
            bestg_vector=a.get("bestg_vector"),
            stat=a["stat"].tolist(),
            norm_data=np.array(a["norm_data"], dtype=np.float64),
            norm_due=float(a["norm_due"]),
            norm_done=int(a["norm_done"]),
            nonfinite=int(a["nonfinite"]),
        )
        self.normalization = np.array(a["normalization"], dtype=np.float64)
        self.policy.net.set_normalization(self.normalization)
        self.bestsam, self.avgfit, self.weightsize = (float(x) for x in a["last"])

    @property
    def checkpoint_file(self) -> str:
        return checkpoint_path(self.outdir, self.seed)

    def save_checkpoint(self) -> None:
        os.makedirs(self.outdir, exist_ok=True)
        save_checkpoint(self.checkpoint_file, self.config, self.seed, self.state_arrays())

    def resume(self) -> None:
        """Continue from this run's checkpoint (refused if the ini changed the run)."""
        self.load_arrays(load_checkpoint(self.checkpoint_file, self.config, self.seed))

    # ------------------------------------------------------------------ the loop
    def run(self, progress: Callable[[GenerationReport], None] | None = None) -> RunState:
        """Train until the step budget is spent; save the files and a checkpoint every
        ``saveeach`` minutes and at the end (and a checkpoint before the first generation,
        so that a run is always resumable)."""
        start = last_save = time.monotonic()
        save_every = self.config.algo.saveeach * 60.0
        self.save_checkpoint()
        outside = total = 0.0
        steps_before = self.state.steps
        while not self.finished:
            report = self.generation()
            report.elapsed = time.monotonic() - start
            report.steps_done_here = self.state.steps - steps_before
            total += report.total_seconds
            outside += report.total_seconds - report.eval_seconds
            if time.monotonic() - last_save > save_every:
                self.save()
                self.save_checkpoint()
                last_save = time.monotonic()
            if progress is not None:
                progress(report)
        self.save()
        self.save_checkpoint()
        self.summary = RunSummary(
            seconds=time.monotonic() - start,
            steps=self.state.steps - steps_before,
            outside_share=outside / total if total > 0 else 0.0,
        )
        return self.state


def train_es(
    config: Config,
    seed: int,
    outdir: str = ".",
    evaluator: Evaluator | None = None,
    policy: Policy | None = None,
    progress: Callable[[GenerationReport], None] | None = None,
    resume: bool = False,
) -> EvolutionRun:
    """Train one replication; the registry's entry point for ``algo = OpenAI-ES``."""
    run = EvolutionRun(config, seed, outdir, evaluator=evaluator, policy=policy)
    try:
        if resume:
            run.resume()
        run.run(progress)
        return run
    finally:
        if policy is None:
            run.policy.close()
