#!/usr/bin/env python3
"""How OpenAI-ES's evaluation scales to many MPI ranks: static round-robin dealing against
the dynamic dealer, from the episode lengths of real runs.

Trains a few generations of OpenAI-ES for real (one process), recording the number of steps
of every evaluation task of every generation (the population's, then the post-evaluation's),
then replays those generations on R simulated ranks:

- static: task i to rank i % R; a phase lasts as long as its busiest rank;
- dynamic: every task, in order, to the rank that becomes free first (what the dealer does;
  its messages cost a few microseconds against tasks of milliseconds, left out here);

and prints the efficiency (work / (R x the phases' duration)) of each at 2, 8, 64, 256 and
1,000 ranks. A population of P individuals keeps at most P ranks busy in a phase: beyond
that, the population, not the dealer, caps the speed-up.

    python bench/scaling_model.py [GENERATIONS] [HOPPER_RUN_FOLDER]

(default 20 generations per problem). With a folder of a Hopper run (``ini/hopper.ini``'s
settings, seed 1, e.g. ``runs/study/hopper_v5``), the Hopper generations are recorded from
its checkpoint on, with trained agents whose episodes are long and varied, instead of
from scratch.
"""

from __future__ import annotations

import heapq
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.evaluation import SerialEvaluator  # noqa: E402
from evorobotpy2.evolution import EvolutionRun  # noqa: E402
from evorobotpy2.policies import make_policy  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROBLEMS = {
    "Hopper (population 40)": ("ini/hopper.ini", {}),
    "Humanoid (population 500)": ("ini/study/humanoid_noise0.ini", {}),
}
RANKS = (2, 8, 64, 256, 1000)


class Lengths(SerialEvaluator):
    """The serial evaluator, keeping the steps of every task of every phase."""

    def __init__(self, policy):
        super().__init__(policy)
        self.phases: list[list[int]] = []

    def evaluate(self, batches, normalization):
        results = super().evaluate(batches, normalization)
        self.phases.append([r.steps for batch in results for r in batch])
        return results


def static(lengths: list[int], ranks: int) -> float:
    loads = np.zeros(ranks)
    for i, n in enumerate(lengths):
        loads[i % ranks] += n
    return float(loads.max())


def dynamic(lengths: list[int], ranks: int) -> float:
    free = [0.0] * min(ranks, len(lengths))
    heapq.heapify(free)
    end = 0.0
    for n in lengths:
        start = heapq.heappop(free)
        end = max(end, start + n)
        heapq.heappush(free, start + n)
    return end


def record(ini: str, generations: int, trained: str | None = None) -> list[list[int]]:
    config = load_config(os.path.join(HERE, ini) if trained is None else ini)
    policy = make_policy(config)
    evaluator = Lengths(policy)
    with tempfile.TemporaryDirectory() as tmp:
        run = EvolutionRun(config, 1, trained or tmp, evaluator=evaluator, policy=policy)
        if trained is not None:
            run.resume()
        for _ in range(generations):
            run.generation()
    policy.close()
    return evaluator.phases


def main() -> None:
    generations = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    trained = sys.argv[2] if len(sys.argv) > 2 else None
    for name, (ini, _) in PROBLEMS.items():
        if trained is not None and name.startswith("Hopper"):
            from evorobotpy2.agents import ini_in_folder

            phases = record(ini_in_folder(trained), generations, trained)
            name += f", trained ({trained})"
        else:
            phases = record(ini, generations)
        work = sum(sum(p) for p in phases)
        lengths = np.concatenate([np.array(p) for p in phases])
        print(
            f"{name}: {generations} generations, episode lengths min {lengths.min()} median "
            f"{int(np.median(lengths))} max {lengths.max()} (steps)"
        )
        print("  ranks  static  dynamic  (efficiency: work / (ranks x duration))")
        for r in RANKS:
            s = work / (r * sum(static(p, r) for p in phases))
            d = work / (r * sum(dynamic(p, r) for p in phases))
            print(f"  {r:5d}  {s:6.1%}  {d:7.1%}")


if __name__ == "__main__":
    main()
