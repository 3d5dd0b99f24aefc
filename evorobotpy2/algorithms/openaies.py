"""OpenAI-ES (Salimans et al. 2017) as evorobotpy2's ``openaies.py`` runs it, with ask/tell.

Each generation draws ``samplesize`` gaussian vectors ε, one per mirrored pair, each from a
generator seeded with (run seed, generation, pair), or (``noise_table = N``) as slices of a
table of N million values that every process builds alike, at offsets drawn from (run seed,
generation): any process can regenerate any sample from a few integers, so evaluators
never need the noise matrix sent to them, and the population is never held in memory. The population
is ``center + σ·ε_b`` (even index ``2b``) and ``center - σ·ε_b`` (odd index ``2b+1``).
Fitnesses are turned into centered ranks in [-0.5, 0.5] (equal fitnesses share their mean
rank unless ``ties = index``); the gradient is
``Σ_b (u⁺_b − u⁻_b)·ε_b / popsize``; ``wdecay = 1`` adds ``0.005·center``; Adam
(β1 0.9, β2 0.999, ε 1e-8, ``stepsize``) moves the center.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from .sections import OpenAIESConfig

ADAM_BETA1 = 0.9
ADAM_BETA2 = 0.999
ADAM_EPSILON = 1e-8
WEIGHT_DECAY = 0.005


TABLE_SEED = 20170310  # the noise table is the same in every run and every process


@functools.lru_cache(maxsize=2)
def noise_table(millions: float) -> np.ndarray:
    """The shared table of ``millions`` million float32 gaussian values."""
    return np.random.default_rng(TABLE_SEED).standard_normal(
        int(round(millions * 1_000_000)), dtype=np.float32
    )


def table_offsets(run_seed: int, generation: int, npairs: int, size: int, n: int) -> np.ndarray:
    """Where each pair's perturbation starts in the table."""
    if size < n:
        raise ValueError(f"a noise table of {size} values is smaller than the {n} parameters")
    return np.random.default_rng([run_seed, generation, 2**31 - 1]).integers(
        0, size - n + 1, npairs
    )


def noise_vector(run_seed: int, generation: int, pair: int, nparams: int) -> np.ndarray:
    """The perturbation ε of one mirrored pair, regenerated from integers alone."""
    return np.random.default_rng([run_seed, generation, pair]).standard_normal(nparams)


@dataclass(frozen=True)
class MirroredSamples:
    """One generation's population, described compactly (center, σ and seeds).

    ``genotype(i)`` rebuilds individual ``i``; the object is small enough to broadcast.
    """

    center: np.ndarray
    sigma: float
    run_seed: int
    generation: int
    npairs: int
    table_millions: float = 0.0  # 0: per-pair generators; else the shared table's size
    # Vectors already regenerated in this process (never sent to other processes).
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __len__(self) -> int:
        return 2 * self.npairs

    def noise(self, pair: int) -> np.ndarray:
        """Pair ``pair``'s perturbation ε (a view of the table, or a cached vector)."""
        n = self.center.size
        if self.table_millions:
            table = noise_table(self.table_millions)
            offsets = self._cache.get("offsets")
            if offsets is None:
                offsets = table_offsets(self.run_seed, self.generation, self.npairs, table.size, n)
                self._cache["offsets"] = offsets
            return table[offsets[pair] : offsets[pair] + n]
        eps = self._cache.get(pair)
        if eps is None:
            eps = noise_vector(self.run_seed, self.generation, pair, n)
            self._cache[pair] = eps
        return eps

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_cache"] = {}
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    def genotype(self, index: int) -> np.ndarray:
        if not 0 <= index < len(self):
            raise IndexError(f"individual {index} outside a population of {len(self)}")
        eps = self.noise(index // 2)
        sign = 1.0 if index % 2 == 0 else -1.0
        return self.center + sign * self.sigma * eps


def centered_ranks(fitness: np.ndarray, ties: str = "average") -> np.ndarray:
    """Utilities in [-0.5, 0.5] from the fitness ranks.

    ``ties = "average"``: equal fitnesses share their mean rank; ``"index"``: they are ranked
    by index, the later one higher (evorobotpy2's ascending sort).
    """
    fitness = np.asarray(fitness, dtype=np.float64)
    n = fitness.size
    order = np.argsort(fitness, kind="stable")
    ranks = np.empty(n, dtype=np.float64)
    ranks[order] = np.arange(n, dtype=np.float64)
    if ties == "average":
        values, first, counts = np.unique(fitness[order], return_index=True, return_counts=True)
        for start, count in zip(first[counts > 1], counts[counts > 1], strict=True):
            ranks[order[start : start + count]] = start + (count - 1) / 2.0
    elif ties != "index":
        raise ValueError(f"ties must be average or index, got {ties!r}")
    return ranks / (n - 1) - 0.5


class OpenAIES:
    """The optimiser: ``ask()`` a population, evaluate it, ``tell()`` its fitnesses."""

    def __init__(self, config: OpenAIESConfig, center: np.ndarray, run_seed: int) -> None:
        center = np.asarray(center, dtype=np.float64)
        if center.ndim != 1 or center.size == 0:
            raise ValueError(f"center must be a non-empty vector, got shape {center.shape}")
        if not isinstance(run_seed, (int, np.integer)) or run_seed < 0:
            raise ValueError(f"run_seed must be a non-negative integer, got {run_seed!r}")
        self.config = config
        self.run_seed = int(run_seed)
        self.center = center.copy()
        self.m = np.zeros_like(self.center)
        self.v = np.zeros_like(self.center)
        self.generation = 0  # generations told so far
        self._asked: MirroredSamples | None = None

    @property
    def popsize(self) -> int:
        return 2 * self.config.samplesize

    @property
    def symmetric(self) -> bool:
        """Both members of a mirrored pair meet the same seeds (``symseed = 1``)."""
        return self.config.symseed == 1

    @property
    def weightsize(self) -> float:
        return float(np.mean(np.abs(self.center)))

    @staticmethod
    def best_index(fitness: np.ndarray) -> int:
        """The best sample; ties go to the highest index, as evorobotpy2's ascending sort
        leaves them."""
        return int(np.argsort(fitness, kind="stable")[-1])

    def ask(self) -> MirroredSamples:
        self._asked = MirroredSamples(
            center=self.center.copy(),
            sigma=self.config.noisestddev,
            run_seed=self.run_seed,
            generation=self.generation,
            npairs=self.config.samplesize,
            table_millions=self.config.noise_table,
        )
        return self._asked

    def forget(self) -> None:
        """Drop the population asked last (a run that stops before telling it)."""
        self._asked = None

    def gradient(self, samples: MirroredSamples, fitness: np.ndarray) -> np.ndarray:
        utilities = centered_ranks(fitness, self.config.ties)
        weights = utilities[0::2] - utilities[1::2]
        g = np.zeros_like(self.center)
        for pair in range(samples.npairs):
            if weights[pair] != 0.0:
                g += weights[pair] * samples.noise(pair)  # one vector at a time, never all
        return g / len(samples)

    def tell(self, fitness: np.ndarray) -> None:
        """Move the center with Adam along the estimated gradient of the asked population."""
        if self._asked is None:
            raise RuntimeError("tell() without a preceding ask()")
        fitness = np.asarray(fitness, dtype=np.float64)
        if fitness.shape != (self.popsize,):
            raise ValueError(f"expected {self.popsize} fitness values, got shape {fitness.shape}")
        g = self.gradient(self._asked, fitness)
        globalg = -g
        if self.config.wdecay == 1:
            globalg = globalg + WEIGHT_DECAY * self.center
        self.generation += 1
        t = self.generation
        a = self.config.stepsize * np.sqrt(1.0 - ADAM_BETA2**t) / (1.0 - ADAM_BETA1**t)
        self.m = ADAM_BETA1 * self.m + (1.0 - ADAM_BETA1) * globalg
        self.v = ADAM_BETA2 * self.v + (1.0 - ADAM_BETA2) * (globalg * globalg)
        self.center = self.center - a * self.m / (np.sqrt(self.v) + ADAM_EPSILON)
        self._asked = None

    # Checkpointing: everything that the next generation depends on.
    def state_dict(self) -> dict[str, np.ndarray | int]:
        return {
            "center": self.center.copy(),
            "m": self.m.copy(),
            "v": self.v.copy(),
            "generation": self.generation,
        }

    def load_state_dict(self, state: dict) -> None:
        self.center = np.array(state["center"], dtype=np.float64)
        self.m = np.array(state["m"], dtype=np.float64)
        self.v = np.array(state["v"], dtype=np.float64)
        self.generation = int(state["generation"])
        self._asked = None
