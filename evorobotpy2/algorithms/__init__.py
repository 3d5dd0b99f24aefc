"""The algorithm registry: ``[EXP] algo`` names an entry here.

An entry gives the dataclass of its ``[ALGO]`` section, which ``[POLICY]`` kinds it can
train, how its agents are saved, and the module that implements it. That module is
imported only when a run, a replay or an analysis needs it (so that an optional dependency,
an RL library say, is needed only by the runs that use it), and provides the same three
functions for every algorithm:

- ``workers(config, n, argv)``: a context manager for ``-w n``; it yields what ``train``
  takes as ``workers``, or None in a process that has nothing more to do (an MPI worker
  rank once the root is done, or the parent of a relaunched command);
- ``train(config, seed, outdir, *, workers, progress, resume) -> RunResult``;
- ``load_agent(config, path, render_mode=None, render_kwargs=None) -> Agent`` (see
  :mod:`evorobotpy2.agents`).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType

from .openaies import OpenAIESConfig
from .sb3 import PPOConfig, SACConfig, TD3Config


@dataclass(frozen=True)
class AlgorithmSpec:
    name: str
    config_class: type
    module: str  # the implementation: workers(), train(), load_agent()
    policy_kinds: tuple[str, ...]  # [POLICY] kinds it trains (the first is the default)
    agent_suffix: str  # of bestS/bestgS files
    checkpoint_suffix: str
    aliases: tuple[str, ...] = ()

    def implementation(self) -> ModuleType:
        return importlib.import_module(self.module)


ALGORITHMS: dict[str, AlgorithmSpec] = {
    "OpenAI-ES": AlgorithmSpec(
        name="OpenAI-ES",
        config_class=OpenAIESConfig,
        module="evorobotpy2.evolution",
        policy_kinds=("evonet", "cnn"),
        agent_suffix=".npy",
        checkpoint_suffix=".npz",
        aliases=("openaies", "openai_es", "es"),
    ),
    **{
        name: AlgorithmSpec(
            name=name,
            config_class=cls,
            module="evorobotpy2.rl",
            policy_kinds=("sb3",),
            agent_suffix=".zip",
            checkpoint_suffix=".zip",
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
