"""The algorithm registry: ``[EXP] algo`` names an entry here.

Each entry gives the dataclass of its ``[ALGO]`` section and the function that trains with
it. Entries import their implementation lazily so that an optional dependency (an RL
library, say) is needed only by the runs that use it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..config import OpenAIESConfig
from .rl_config import PPOConfig, SACConfig, TD3Config


@dataclass(frozen=True)
class AlgorithmSpec:
    name: str
    config_class: type
    trainer: str  # "module:function", imported when a run starts
    aliases: tuple[str, ...] = ()
    family: str = "es"  # "es": evolved evonet genotypes; "rl": stable-baselines3 models

    def load_trainer(self) -> Callable[..., Any]:
        module, func = self.trainer.split(":")
        return getattr(importlib.import_module(module), func)


ALGORITHMS: dict[str, AlgorithmSpec] = {
    "OpenAI-ES": AlgorithmSpec(
        name="OpenAI-ES",
        config_class=OpenAIESConfig,
        trainer="evorobotpy2.training:train_es",
        aliases=("openaies", "openai_es", "es"),
    ),
    **{
        name: AlgorithmSpec(
            name=name, config_class=cls, trainer="evorobotpy2.rl:train_rl", family="rl"
        )
        for name, cls in (("PPO", PPOConfig), ("TD3", TD3Config), ("SAC", SACConfig))
    },
}


def find_algorithm(name: str) -> AlgorithmSpec | None:
    """The registry entry for ``name`` (case-insensitive, aliases accepted), or None."""
    wanted = name.strip().lower()
    for spec in ALGORITHMS.values():
        if wanted == spec.name.lower() or wanted in spec.aliases:
            return spec
    return None
