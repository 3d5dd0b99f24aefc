"""The steady-state selection algorithm (SSS) of evorobotpy2's ``sss.py``, with ask/tell.

A population of ``popsize`` genotypes (even), all copies of the initial network at the
start. Each generation every individual is evaluated; they are ranked by fitness
(descending; equal fitnesses keep their order, the earlier first, as evorobotpy2's
``descendent_sort``); the worse half is replaced by mutated copies of the better half:
the individual ranked ``i`` (``i < popsize / 2``) gives ``copy + mutation · N(0, 1)`` to the
place of the one ranked ``i + popsize / 2``. The mutations are drawn from a generator
seeded with (run seed, generation), so that the population after any generation is a
function of the seed and the fitnesses alone (a resumed run continues it exactly).

What evorobotpy2's version did not do and this one does (docs/compatibility.md): write its
files (its ``save`` called itself with the wrong arguments and the run ended in a
``TypeError`` at its first save), report the best individual's own fitness (it read the
sorted vector with the unsorted index).
"""

from __future__ import annotations

import numpy as np

from ..evaluation import FixedGenotypes
from .sections import SSSConfig


class SSS:
    """The optimiser: ``ask()`` the population, evaluate it, ``tell()`` its fitnesses."""

    symmetric = False  # every individual meets its own evaluation seeds

    def __init__(self, config: SSSConfig, center: np.ndarray, run_seed: int) -> None:
        center = np.asarray(center, dtype=np.float64)
        if center.ndim != 1 or center.size == 0:
            raise ValueError(f"center must be a non-empty vector, got shape {center.shape}")
        self.config = config
        self.run_seed = int(run_seed)
        self.population = np.tile(center, (config.popsize, 1))
        self.generation = 0
        self.best = 0  # the place of the last generation's best individual
        self.weightsize = float(np.mean(np.abs(center)))

    @property
    def popsize(self) -> int:
        return self.config.popsize

    @property
    def center(self) -> np.ndarray:
        """The best individual of the last generation (the first one before any)."""
        return self.population[self.best]

    def ask(self) -> FixedGenotypes:
        return FixedGenotypes(tuple(self.population.copy()))

    def forget(self) -> None:
        """Nothing to drop: asking does not change the population."""

    @staticmethod
    def ranking(fitness: np.ndarray) -> np.ndarray:
        """Indices from the best to the worst, equal fitnesses in their order."""
        return np.argsort(-np.asarray(fitness, dtype=np.float64), kind="stable")

    def best_index(self, fitness: np.ndarray) -> int:
        return int(self.ranking(fitness)[0])

    def tell(self, fitness: np.ndarray) -> None:
        fitness = np.asarray(fitness, dtype=np.float64)
        if fitness.shape != (self.popsize,):
            raise ValueError(f"expected {self.popsize} fitness values, got shape {fitness.shape}")
        order = self.ranking(fitness)
        half = self.popsize // 2
        rng = np.random.default_rng([self.run_seed, self.generation])
        noise = rng.standard_normal((half, self.population.shape[1]))
        for i in range(half):
            self.population[order[i + half]] = (
                self.population[order[i]] + noise[i] * self.config.mutation
            )
        self.best = int(order[0])
        self.weightsize = float(np.mean(np.abs(self.population[self.best])))
        self.generation += 1

    def state_dict(self) -> dict[str, np.ndarray | int | float]:
        return {
            "population": self.population.copy(),
            "generation": self.generation,
            "best": self.best,
            "weightsize": self.weightsize,
        }

    def load_state_dict(self, state: dict) -> None:
        self.population = np.array(state["population"], dtype=np.float64)
        self.generation = int(state["generation"])
        self.best = int(state["best"])
        self.weightsize = float(state["weightsize"])
