"""Competitive coevolution, evorobotpy2's ``coevo`` and ``coevo2`` (its ``bin/coevo.py`` and
``coevo2.py``, after Simione and Nolfi 2019; read for the facts, written here from them):
two-robot environments (ErStaybehind, ErPredprey) whose genotype holds both robots'
networks (``nrobots = 2``, ``heterogeneous = 1``), robot 0's first.

- **coevo**: one population of ``popsize`` individuals that meet each other, an individual
  as robot 0 against another as robot 1; the fitness of a match is robot 0's reward. Every
  generation, the whole ``popsize × popsize`` matrix of matches is played again.
- **coevo2**: two populations of ``popsize`` (robot 0's, robot 1's: predators and prey),
  the matrix of each of the first against each of the second played once at the start
  (saved as generation 0's) and then kept up to date; the two populations evolve in turn,
  one generation each. Robot 1's fitness is ``1 − reward``.

A generation of the evolving population: ``selsize`` competitors of the other side chosen
to differ (the first at random, each next one the one whose results against the evolving
population differ most from those already chosen), ``selsize`` individuals chosen at
random; each chosen individual runs 20 iterations of OpenAI-ES against the chosen
competitors (``samplesize`` mirrored pairs of perturbations of std ``noisestddev``, a
candidate's fitness its mean over the competitors, centered ranks (equal fitnesses share
their rank unless ``ties = index``, evorobotpy2's ordering, which gives a tied pair a
spurious weight: ties are common here, a predator that never catches its prey scores 0
against all), Adam of ``stepsize`` without bias correction, ``wdecay = 1``: 0.005 · the
individual added to the gradient),
keeping its Adam moments; then the evolved individuals meet every competitor, and replace
the population's worst where they rank above them (their matrix rows or columns with
them).

Fixed or chosen where evorobotpy2 left it to chance (docs/compatibility.md): every match
is one episode whose environment seed comes from (seed, generation, phase, match); the
choices, the initial networks and the perturbations come from generators seeded with the
run's seed and the generation (evorobotpy2 drew the choices from Python's unseeded
``random``), so that a run is a function of its seed at any ``-w``, and a resumed run writes
what an uninterrupted one writes. The files go to ``-o``: ``S{seed}G{g}.npy`` (the
population after generation g, both of coevo2's one after the other), ``S{seed}FitG{g}.npy``
(the matrix), every ``saveeach`` generations and at the end, ``S{seed}G{g}m.npy`` and
``...v.npy`` (Adam's moments) every ten of those, ``S{seed}.fit`` (the last progress line)
and a checkpoint. The budget is ``ngenerations`` (``--set ngenerations=N`` for a short run).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import checkpoint
from .algorithms.openaies import centered_ranks
from .errors import ConfigError, InputError
from .evaluation import Batch, Evaluator, SerialEvaluator, Task
from .files import save_npy, save_text
from .formatting import format_duration
from .policies import Policy, make_policy
from .results import RunResult

if TYPE_CHECKING:
    from .config import Config

ITERATIONS = 20  # OpenAI-ES iterations per chosen individual and generation (evorobotpy2's)
ADAM_BETA1, ADAM_BETA2, ADAM_EPSILON, WEIGHT_DECAY = 0.9, 0.999, 1e-8, 0.005


@dataclass(frozen=True)
class Matches:
    """Candidates made of pairs of players: candidate ``k`` is ``players[pairs[k][0]]`` as
    robot 0 then ``players[pairs[k][1]]`` as robot 1 (one genotype for the policy)."""

    players: np.ndarray  # (n, nparams of one robot)
    pairs: np.ndarray  # (k, 2) indices into players

    def genotype(self, index: int) -> np.ndarray:
        a, b = self.pairs[index]
        return np.concatenate([self.players[a], self.players[b]])


def _seeds(*key: int, n: int) -> list[int]:
    return np.random.SeedSequence([int(k) for k in key]).generate_state(n).tolist()


def _rng(*key: int) -> np.random.Generator:
    return np.random.default_rng([int(k) for k in key])


def check_config(config: Config) -> None:
    """What coevolution needs of an ini (said before any process starts)."""
    p, a = config.policy, config.algo
    if p.nrobots != 2 or p.heterogeneous != 1:
        raise ConfigError(
            f"algo = {config.exp.algo} evolves one network per robot of a two-robot "
            f"world: it needs nrobots = 2 and heterogeneous = 1 (got nrobots = "
            f"{p.nrobots}, heterogeneous = {p.heterogeneous})",
            file=config.path,
            section="POLICY",
        )
    if getattr(p, "normalize", 0):
        raise ConfigError(
            f"normalize = 1: algo = {config.exp.algo} collects no normalisation data (nor "
            "did evorobotpy2's), so the inputs would pass unnormalised; use normalize = 0",
            file=config.path,
            section="POLICY",
            key="normalize",
            value="1",
        )
    if a.selsize > a.popsize:
        raise ConfigError(
            f"selsize = {a.selsize}: at most popsize ({a.popsize}) individuals are chosen",
            file=config.path,
            section="ALGO",
            key="selsize",
            value=str(a.selsize),
        )


class CoevolutionRun:
    """One replication of coevo (``two = False``) or coevo2 (``two = True``)."""

    PHASE_MATRIX, PHASE_ITERATION, PHASE_POST = 1, 2, 3

    def __init__(
        self,
        config: Config,
        seed: int,
        outdir: str,
        evaluator: Evaluator | None = None,
        policy: Policy | None = None,
        progress: Callable[[str], None] | None = None,
    ) -> None:
        check_config(config)
        a = config.algo
        self.config, self.seed, self.outdir, self.progress = config, seed, outdir, progress
        self.two = config.exp.algo == "coevo2"
        self.policy = policy if policy is not None else make_policy(config)
        self.evaluator = evaluator if evaluator is not None else SerialEvaluator(self.policy)
        self.n = self.policy.nparams // 2
        size = a.popsize * (2 if self.two else 1)
        # evorobotpy2 drew each individual's network with its initialisation: so here, each
        # from a seed of its own (the first robot's half of a two-robot genotype)
        self.pop = np.array(
            [self.policy.init_genotype(s)[: self.n] for s in _seeds(seed, 7, n=size)]
        )
        self.m = np.zeros_like(self.pop)
        self.v = np.zeros_like(self.pop)
        self.fmatrix = np.zeros((a.popsize + a.selsize, a.popsize + a.selsize))
        self.generation = 0  # generations done
        self.steps = 0
        self.steps_here = 0
        self.line = ""
        self.paths = config.run_paths(outdir, seed)

    # ------------------------------------------------------------------ matches
    def _play(self, players: np.ndarray, pairs: list[tuple[int, int]], phase: int, part: int = 0):
        """The fitness (robot 0's reward, one episode) of each pair of players."""
        seeds = _seeds(self.seed, self.generation, phase, part, n=len(pairs))
        tasks = [Task(k, s, 1) for k, s in enumerate(seeds)]
        (results,) = self.evaluator.evaluate(
            [Batch(Matches(players, np.array(pairs)), tasks)], None
        )
        done = sum(r.steps for r in results)
        self.steps += done
        self.steps_here += done
        return np.array([r.fitness for r in results])

    def _side(self, evopop: int) -> tuple[slice, slice]:
        """The rows of the evolving population and of its competitors in ``pop``."""
        P = self.config.algo.popsize
        if not self.two:
            return slice(0, P), slice(0, P)
        return (slice(0, P), slice(P, 2 * P)) if evopop == 0 else (slice(P, 2 * P), slice(0, P))

    def _matrix(self) -> None:
        """Every individual of the first side against every one of the second."""
        P = self.config.algo.popsize
        first, second = self._side(0)
        players = np.concatenate([self.pop[first], self.pop[second]])
        pairs = [(i, P + j) for i in range(P) for j in range(P)]
        self.fmatrix[:P, :P] = self._play(players, pairs, self.PHASE_MATRIX).reshape(P, P)

    # ------------------------------------------------------------------ a generation
    def _scores(self, evopop: int) -> np.ndarray:
        """(individual, competitor) -> the evolving individual's fitness, from the matrix."""
        P = self.config.algo.popsize
        sub = self.fmatrix[:P, :P]
        return sub if evopop == 0 else 1.0 - sub.T

    def _choose_competitors(self, evopop: int, rng: np.random.Generator) -> list[int]:
        a = self.config.algo
        scores = self._scores(evopop)  # column c: how the evolving individuals did against c
        unselected = list(range(a.popsize))
        selected = [unselected.pop(int(rng.integers(a.popsize)))]
        while len(selected) < a.selsize:
            diffs = [
                sum(np.abs(scores[:, u] - scores[:, s]).sum() for s in selected) for u in unselected
            ]
            best = 0
            for i, d in enumerate(diffs):  # the first of the largest (evorobotpy2's strict >)
                if d > diffs[best]:
                    best = i
            selected.append(unselected.pop(best))
        return selected

    def generation_step(self) -> None:
        P, S = self.config.algo.popsize, self.config.algo.selsize
        evopop = self.generation % 2 if self.two else 0
        if not self.two:  # coevo plays its matrix anew; coevo2 once, before generation 0
            self._matrix()
        rng = _rng(self.seed, self.generation, 11)
        competitors = self._choose_competitors(evopop, rng)
        chosen = rng.choice(P, size=S, replace=False).tolist()
        mine, theirs = self._side(evopop)
        evolving = self.pop[mine][chosen].copy()
        m, v = self.m[mine][chosen].copy(), self.v[mine][chosen].copy()
        rivals = self.pop[theirs][competitors]
        for it in range(ITERATIONS):
            self._iterate(evolving, m, v, rivals, evopop, it)
        # the evolved individuals against every competitor
        players = np.concatenate([evolving, self.pop[theirs]])
        pairs = [(i, S + c) if evopop == 0 else (S + c, i) for i in range(S) for c in range(P)]
        post = self._play(players, pairs, self.PHASE_POST).reshape(S, P)
        if evopop == 0:
            self.fmatrix[P : P + S, :P] = post
            fm = self.fmatrix[: P + S, :P].mean(axis=1)
        else:
            self.fmatrix[:P, P : P + S] = post.T
            fm = 1.0 - self.fmatrix[:P, : P + S].mean(axis=0)
        self._replace(fm, evolving, m, v, evopop)
        self.generation += 1
        mean = float(self.fmatrix[:P, :P].mean())
        weights = float(np.mean(np.abs(self.pop)))
        self.line = (  # evorobotpy2's line (its generations counted from 0)
            f"seed {self.seed} gen {self.generation - 1} popfit {mean:.2f} {1.0 - mean:.2f} "
            f"weights {weights:.2f}"
        )

    def _iterate(self, evolving, m, v, rivals, evopop: int, it: int) -> None:
        """One OpenAI-ES iteration of every chosen individual against the competitors."""
        a = self.config.algo
        S, B, C = evolving.shape[0], a.samplesize, rivals.shape[0]
        eps = _rng(self.seed, self.generation, 13, it).standard_normal((S, B, self.n))
        candidates = np.empty((S, 2 * B, self.n))
        candidates[:, 0::2] = evolving[:, None] + eps * a.noisestddev
        candidates[:, 1::2] = evolving[:, None] - eps * a.noisestddev
        players = np.concatenate([candidates.reshape(S * 2 * B, self.n), rivals])
        base = S * 2 * B
        pairs = [
            (k, base + c) if evopop == 0 else (base + c, k) for k in range(base) for c in range(C)
        ]
        rewards = self._play(players, pairs, self.PHASE_ITERATION, it).reshape(S, 2 * B, C)
        fitness = (rewards if evopop == 0 else 1.0 - rewards).mean(axis=2)
        for s in range(S):
            u = centered_ranks(fitness[s], a.ties)
            g = (u[0::2] - u[1::2]) @ eps[s] / (2 * B)
            globalg = -g + (WEIGHT_DECAY * evolving[s] if a.wdecay == 1 else 0.0)
            m[s] = ADAM_BETA1 * m[s] + (1.0 - ADAM_BETA1) * globalg
            v[s] = ADAM_BETA2 * v[s] + (1.0 - ADAM_BETA2) * globalg * globalg
            evolving[s] -= a.stepsize * m[s] / (np.sqrt(v[s]) + ADAM_EPSILON)

    def _replace(self, fm, evolving, m, v, evopop: int) -> None:
        """The evolved individuals that rank above the population's worst take their places
        (evorobotpy2's rule: walking up the ranking from the worst)."""
        a = self.config.algo
        P, S = a.popsize, a.selsize
        order = np.argsort(fm, kind="stable")
        offset = 0 if evopop == 0 else P if self.two else 0
        replaced = 0
        while order[replaced] >= P and replaced < P - 1:
            replaced += 1
        for i in range(P):
            if order[i + S] >= P:  # an evolved individual among the better ranks
                evo, worse = order[i + S] - P, order[replaced]
                self.pop[offset + worse] = evolving[evo]
                self.m[offset + worse] = m[evo]
                self.v[offset + worse] = v[evo]
                if evopop == 0:
                    self.fmatrix[worse, :P] = self.fmatrix[P + evo, :P]
                else:
                    self.fmatrix[:P, worse] = self.fmatrix[:P, P + evo]
                replaced += 1
                while order[replaced] >= P and replaced < P - 1:
                    replaced += 1

    # ------------------------------------------------------------------ files
    def _file(self, name: str) -> str:
        return os.path.join(self.outdir, name)

    def save(self, final: bool = False) -> None:
        a, g, s = self.config.algo, self.generation, self.seed
        os.makedirs(self.outdir, exist_ok=True)
        if g % a.saveeach == 0 or final:
            save_npy(self._file(f"S{s}G{g}.npy"), self.pop)
            save_npy(self._file(f"S{s}FitG{g}.npy"), self.fmatrix)
        if g % (a.saveeach * 10) == 0:
            save_npy(self._file(f"S{s}G{g}m.npy"), self.m)
            save_npy(self._file(f"S{s}G{g}v.npy"), self.v)
        if self.line:
            save_text(self.paths.fit, self.line + "\n")

    def save_checkpoint(self) -> None:
        os.makedirs(self.outdir, exist_ok=True)
        arrays = {
            "pop": self.pop,
            "m": self.m,
            "v": self.v,
            "fmatrix": self.fmatrix,
            "generation": self.generation,
            "steps": self.steps,
            "stat": np.zeros(0),
        }
        checkpoint.save_arrays(self.paths.checkpoint, self.config, self.seed, arrays)

    def resume(self) -> None:
        a = checkpoint.load_arrays(self.paths.checkpoint, self.config, self.seed)
        self.pop, self.m, self.v = (np.array(a[k], dtype=np.float64) for k in ("pop", "m", "v"))
        self.fmatrix = np.array(a["fmatrix"], dtype=np.float64)
        self.generation, self.steps = int(a["generation"]), int(a["steps"])

    def run(self, pause_at: int | None = None) -> RunResult:
        """Run to ``ngenerations`` (``pause_at``: stop once that many steps are done)."""
        start = time.perf_counter()
        if self.generation == 0:
            # the checkpoint of the start: a run resumed before its first generation is done
            # starts over (coevo2's first matrix included)
            self.save_checkpoint()
            if self.two:
                P, steps = self.config.algo.popsize, self.config.policy.maxsteps
                if self.progress is not None:
                    self.progress(
                        f"seed {self.seed}: the first matrix, {P} x {P} matches of up to "
                        f"{steps} steps"
                    )
                began = time.perf_counter()
                self._matrix()
                if self.progress is not None:
                    took = format_duration(time.perf_counter() - began)
                    self.progress(f"seed {self.seed}: the first matrix took {took}")
            save_npy(self._file(f"S{self.seed}G0.npy"), self.pop)
            save_npy(self._file(f"S{self.seed}FitG0.npy"), self.fmatrix)
        spent: list[float] = []  # this process's generations, in seconds
        total = self.config.algo.ngenerations
        while self.generation < total:
            if pause_at is not None and self.steps >= pause_at and self.generation > 0:
                break
            began = time.perf_counter()
            self.generation_step()
            spent.append(time.perf_counter() - began)
            if self.progress is not None:
                # evorobotpy2's line (kept as such in S{seed}.fit), then the time it took
                # and an estimate of the time left from this process's generations
                left = (total - self.generation) * float(np.mean(spent))
                self.progress(
                    f"{self.line} gen time {format_duration(spent[-1])} left "
                    f"{format_duration(left)}"
                )
            self.save()
            self.save_checkpoint()
        if self.generation >= self.config.algo.ngenerations:
            self.save(final=True)
        g = self.generation
        return RunResult(
            self.seed,
            self.steps,
            self.steps_here,
            time.perf_counter() - start,
            paused_at=f"generation {g} of {total}" if g < total else None,
        )


class CoevolutionAlgorithm:
    """The registry's implementation of ``algo = coevo`` and ``coevo2``: OpenAI-ES's
    processes (``-w N``: N MPI processes play the matches), its own run."""

    def workers(self, config: Config, n: int, argv):
        from .evolution import OpenAIESAlgorithm

        check_config(config)  # before any MPI process starts
        return OpenAIESAlgorithm().workers(config, n, argv)

    def train(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        *,
        workers=None,
        progress: Callable[[str], None] | None = None,
        resume: bool = False,
        pause_at: int | None = None,
    ) -> RunResult:
        policy = workers.policy if workers is not None else None
        evaluator = workers.evaluator if workers is not None else None
        run = CoevolutionRun(config, seed, outdir, evaluator, policy, progress)
        if resume:
            run.resume()
        return run.run(pause_at)

    def load_agent(self, config: Config, path: str, render_mode=None, render_kwargs=None):
        return PopulationAgent(config, path, render_mode, render_kwargs)

    def save_initial_agent(self, config: Config, seed: int, path: str) -> bool:
        return False

    def named_test(
        self, config: Config, seed: int, name: str, folder: str, render: bool = False
    ) -> None:
        """evorobotpy2's coevolution tests (:mod:`evorobotpy2.tournaments`)."""
        from .envs import has_display
        from .errors import DisplayError
        from .tournaments import FORMS, Tournament, is_test_form

        if not is_test_form(name):
            raise InputError(f"{name}: no such file, nor a coevolution test ({FORMS})")
        render = render or name.startswith("P-")
        if render and not has_display():
            raise DisplayError(
                f"{name}: showing the matches needs a display (DISPLAY is not set); "
                f"p{name[1:]} prints them without a window"
            )
        tournament = Tournament(config, seed, folder, render=render)
        try:
            tournament.run(name)
        finally:
            tournament.close()


class PopulationAgent:
    """A saved population (``S{seed}G{g}.npy``) replayed: its best individual against the
    best competitor (by the matrix saved beside it, ``S{seed}FitG{g}.npy``; with coevo2,
    the best predator against the best prey)."""

    def __init__(self, config: Config, path: str, render_mode=None, render_kwargs=None):
        if not os.path.isfile(path):
            raise InputError(f"{path}: population file not found")
        name = os.path.basename(path)
        if "FitG" in name:
            raise InputError(
                f"{path}: a fitness matrix; replay the population saved beside it "
                f"({name.replace('FitG', 'G', 1)})"
            )
        matrix = os.path.join(os.path.dirname(path), name.replace("G", "FitG", 1))
        try:
            pop = np.load(path)
            fmatrix = np.load(matrix)
        except (OSError, ValueError) as exc:
            raise InputError(
                f"{path}: a coevolution replay needs the population and its matrix beside "
                f"it ({os.path.basename(matrix)}): {exc}"
            ) from exc
        P = config.algo.popsize
        scores = fmatrix[:P, :P]
        first, second = (pop[:P], pop[P : 2 * P]) if config.exp.algo == "coevo2" else (pop, pop)
        a, b = int(np.argmax(scores.mean(axis=1))), int(np.argmin(scores.mean(axis=0)))
        self.policy = make_policy(config, render_mode=render_mode, render_kwargs=render_kwargs)
        self.env = self.policy.env
        self.policy.set_genotype(np.concatenate([first[a], second[b]]))
        self.pair = (a, b)

    def episode(self, env_seed, on_step=None):
        return self.policy.episode(env_seed, on_step, evaluation=True)

    def close(self) -> None:
        self.policy.close()
