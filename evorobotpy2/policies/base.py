"""What every policy kind shares: the common ``[POLICY]`` keys and the interface that
evaluation, training, replay and post-evaluation use (they never ask which kind it is)."""

from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..rollout import Episode, StepHook
from ..schema import key


@dataclass
class PolicyConfig:
    """[POLICY]: how agents are evaluated, and which kind of policy they are."""

    SECTION: typing.ClassVar[str] = "POLICY"

    kind: str = key(
        "",
        "policy kind (default: the algorithm's first): evonet (evorobotpy2's feedforward "
        "network) or cnn (a convolutional network on images) for OpenAI-ES; sb3 "
        "(stable-baselines3's own networks) for PPO, TD3, SAC",
    )
    episodes: int = key(1, "episodes per evaluation of an individual; fitness is their mean", low=1)
    pepisodes: int = key(
        0,
        "episodes of the post-evaluation of each generation's best sample and of a replay "
        "(0: as many as `episodes`)",
        low=0,
    )
    maxsteps: int = key(1000, "maximum steps per episode", low=1)


class Policy(Protocol):
    """An evolved policy wired to its environment: a flat float64 genotype that acts.

    Observation normalisation: ``normalization`` is the vector in use (what an evaluator
    ships to other processes; None for a kind without one). When ``adapts_normalization``,
    the run collects sums in some episodes (``start_collecting`` / ``stop_collecting``),
    adds them to its own (starting from ``initial_normalization_sums()``) and installs the
    result with ``apply_normalization_sums``. Agent files: ``agent_vector(genotype)`` is what
    a ``bestS``/``bestgS`` file holds (the genotype, then whatever the policy needs to act as
    it did now, e.g. its normalisation), ``save_agent(path, vector)`` writes it (and any
    file beside it), ``load_agent(path)`` installs it.
    """

    env: Any
    nparams: int
    adapts_normalization: bool

    def init_genotype(self, seed: int) -> np.ndarray: ...

    def set_genotype(self, genotype: np.ndarray) -> None: ...

    def episode(
        self,
        env_seed: int | None,
        on_step: StepHook | None = None,
        fresh: bool = False,
        evaluation: bool = False,
    ) -> Episode: ...

    @property
    def normalization(self) -> np.ndarray | None: ...

    def set_normalization(self, vector: np.ndarray) -> None: ...

    def start_collecting(self) -> None: ...

    def stop_collecting(self) -> np.ndarray: ...

    def initial_normalization_sums(self) -> np.ndarray: ...

    def apply_normalization_sums(self, sums: np.ndarray) -> None: ...

    def agent_vector(self, genotype: np.ndarray) -> np.ndarray: ...

    def save_agent(self, path: str, vector: np.ndarray) -> None: ...

    def load_agent(self, path: str) -> None: ...

    def close(self) -> None: ...
