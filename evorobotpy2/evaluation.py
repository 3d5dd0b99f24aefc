"""Evaluators: they run evaluation tasks and return their results, in task order.

The algorithm never runs episodes itself: it builds :class:`Task` lists and hands them, each
list with a compact description of its candidates (anything with ``genotype(i)``) as a
:class:`Batch`, to an evaluator; one call may carry several batches (a population and the
previous generation's post-evaluation, say), which the evaluator deals as one piece of
:class:`Work` and returns batch by batch.
:class:`SerialEvaluator` runs them here; :class:`~evorobotpy2.mpi.MPIEvaluator` spreads them
over processes. Every random number a task needs comes from its seeds, never from where it
runs, so both give the same results.

An environment's history must not matter either, or a task's result would depend on which
tasks the process ran before it (so on the number of processes, on the dealing, on a
resume). pybullet_envs' locomotors, which xenvs reproduces, have two such effects: their
first reset is computed differently from the later ones (the floor joins the robot's
parts after it), and pybullet keeps part of the solver's state across resets. So every
evaluator resets its environment once (seed :data:`~evorobotpy2.rollout.WARM_UP_SEED`)
before its first task, and every task's first episode starts with a ``fresh`` reset (see
:mod:`xenvs.walker_base`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .policies import Policy
from .rollout import WARM_UP_SEED, StepHook


class Candidates(Protocol):
    def genotype(self, index: int) -> np.ndarray: ...


@dataclass(frozen=True)
class FixedGenotypes:
    """Candidates given explicitly (a post-evaluation, a replay)."""

    genotypes: tuple[np.ndarray, ...]

    def genotype(self, index: int) -> np.ndarray:
        return self.genotypes[index]


@dataclass(frozen=True)
class Task:
    """Evaluate candidate ``individual`` for ``episodes`` episodes: the first reset seeded
    with ``seed``, the following ones continuing the environment's generator (so that
    environments whose episodes come in pairs, like SlimeVolleySymmetric's game pairing,
    see them)."""

    individual: int
    seed: int
    episodes: int = 1
    collect_normalization: bool = False
    evaluation: bool = False  # a post-evaluation: the environment's standard problem


@dataclass(frozen=True)
class Result:
    fitness: float  # mean reward over the episodes
    steps: int
    distance: float  # mean info["distance"] over the episodes (NaN when not reported)
    finite: bool  # False when an episode met a NaN or infinite observation or reward
    normalization_sums: np.ndarray | None  # collected sums, when the task collected them


def run_task(
    policy: Policy, candidates: Candidates, task: Task, on_step: StepHook | None = None
) -> Result:
    """One task on one policy: the body that every evaluator shares (``on_step``: a hook
    of the rollout loop, e.g. the MPI dealer's look at its messages)."""
    policy.set_genotype(candidates.genotype(task.individual))
    sums = None
    if task.collect_normalization:
        policy.start_collecting()
    try:
        compiled = getattr(policy, "compiled_episodes", None)
        batch = compiled(task.seed, task.episodes) if compiled and on_step is None else None
        if batch is None:
            # The first episode is fresh: it does not depend on the tasks run before here.
            episodes = [
                policy.episode(
                    task.seed if k == 0 else None, on_step, fresh=k == 0, evaluation=task.evaluation
                )
                for k in range(task.episodes)
            ]
    finally:
        if task.collect_normalization:
            sums = policy.stop_collecting()
    if batch is not None:  # the same episodes, run compiled (a world without distances)
        fitness, steps, finite = batch
        return Result(fitness, steps, math.nan, finite, sums)
    return Result(
        fitness=float(np.mean([ep.reward for ep in episodes])),
        steps=sum(ep.steps for ep in episodes),
        distance=float(np.mean([ep.distance for ep in episodes])),
        finite=all(ep.finite for ep in episodes),
        normalization_sums=sums,
    )


@dataclass(frozen=True)
class Batch:
    """Tasks on one set of candidates (a population, a post-evaluation's agent)."""

    candidates: Candidates
    tasks: Sequence[Task]


class Work:
    """Every task of some batches, numbered in order: what an evaluator deals out."""

    def __init__(self, batches: Sequence[Batch]) -> None:
        self.batches = list(batches)
        self.where = [
            (b, i) for b, batch in enumerate(self.batches) for i in range(len(batch.tasks))
        ]

    def __len__(self) -> int:
        return len(self.where)

    def run(self, policy: Policy, k: int, on_step: StepHook | None = None) -> Result:
        b, i = self.where[k]
        batch = self.batches[b]
        return run_task(policy, batch.candidates, batch.tasks[i], on_step)

    def split(self, results: Sequence[Result]) -> list[list[Result]]:
        """Results in work order -> one list per batch, in task order."""
        out: list[list[Result]] = [[] for _ in self.batches]
        for (b, _), result in zip(self.where, results, strict=True):
            out[b].append(result)
        return out


class Evaluator(Protocol):
    nworkers: int

    def evaluate(
        self, batches: Sequence[Batch], normalization: np.ndarray | None
    ) -> list[list[Result]]:
        """The results of every batch's tasks, one list per batch, in task order."""
        ...

    def close(self) -> None: ...


def warm_up(policy: Policy) -> None:
    """Reset the policy's environment once, so that no task meets it fresh."""
    policy.env.reset(seed=WARM_UP_SEED)


class SerialEvaluator:
    """Runs every task in this process, on one policy (one environment)."""

    def __init__(self, policy: Policy) -> None:
        self.policy = policy
        self.nworkers = 1
        warm_up(policy)

    def evaluate(
        self, batches: Sequence[Batch], normalization: np.ndarray | None
    ) -> list[list[Result]]:
        if normalization is not None:
            self.policy.set_normalization(normalization)
        return [[run_task(self.policy, b.candidates, t) for t in b.tasks] for b in batches]

    def close(self) -> None:
        pass
