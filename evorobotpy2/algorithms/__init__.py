"""The algorithm registry: ``[EXP] algo`` names an entry here.

An entry (:class:`AlgorithmSpec`) gives the dataclass of its ``[ALGO]`` section
(:mod:`evorobotpy2.algorithms.sections`), which ``[POLICY]`` kinds it can train, how its
agents are saved, what ``-w N`` means for it (:class:`WorkersRule`), and the class that
implements it, an :class:`Algorithm`. That class is imported only when a run, a replay or
an analysis needs it (so that an optional dependency, an RL library say, is needed only by
the runs that use it).

An :class:`Algorithm` plays three roles:

- ``workers(config, n, argv)``: a context manager for ``-w n`` that tells this process its
  role: a :class:`Trainer` (it trains, with the evaluators or environment processes it
  holds) or a :class:`Helper` (it has nothing more to do: an MPI worker rank once the root
  is done, or the parent of a relaunched command);
- ``train(config, seed, outdir, *, workers, progress, resume, pause_at) -> RunResult``;
- ``load_agent(config, path, render_mode=None, render_kwargs=None) -> Agent`` (see
  :mod:`evorobotpy2.agents`);

and, where it has one, gives the network a replication starts from
(``save_initial_agent``; the learning analysis compares it with the best agent).
"""

from __future__ import annotations

import abc
import importlib
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

from ..errors import InputError
from .sections import (
    Coevo2Config,
    CoevoConfig,
    OpenAIESConfig,
    PPOConfig,
    SACConfig,
    SSSConfig,
    TD3Config,
)

if TYPE_CHECKING:
    from ..agents import Agent
    from ..results import RunResult

# The validated ini (evorobotpy2.config.Config), named without importing it: config.py
# imports this registry to validate [EXP] algo, so importing it back would make a circle.
Config = Any


@dataclass(frozen=True)
class Trainer:
    """This process trains; ``workers`` is what the algorithm's ``train`` takes."""

    workers: Any
    description: str  # for the header line: "workers 2", "environments 1 in this process"
    lines: tuple[str, ...] = ()  # evorobotpy2's start-up lines on the policy and network


@dataclass(frozen=True)
class Helper:
    """This process has nothing more to do (``reason`` says why)."""

    reason: str


ProcessRole = Trainer | Helper


class Algorithm(abc.ABC):
    """What an algorithm's implementation provides (one instance per process)."""

    @abc.abstractmethod
    def workers(
        self, config: Config, n: int, argv: Sequence[str]
    ) -> AbstractContextManager[ProcessRole]:
        """``-w n``: this process's role, with whatever it needs while the block runs."""

    @abc.abstractmethod
    def train(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        *,
        workers: Any = None,
        progress: Callable[[str], None] | None = None,
        resume: bool = False,
        pause_at: int | None = None,
    ) -> RunResult:
        """Train one replication (``workers``: a :class:`Trainer`'s; None: one process);
        ``pause_at``: stop at about that many steps with a checkpoint (below the budget),
        for a resumed run to continue as if it had not stopped."""

    @abc.abstractmethod
    def load_agent(
        self,
        config: Config,
        path: str,
        render_mode: str | None = None,
        render_kwargs: dict[str, Any] | None = None,
    ) -> Agent:
        """The agent saved at ``path`` by a run of ``config``."""

    def save_initial_agent(self, config: Config, seed: int, path: str) -> bool:
        """Write the agent replication ``seed`` starts from to ``path``; False (nothing
        written) for an algorithm without one to compare with."""
        return False

    def named_test(
        self, config: Config, seed: int, name: str, folder: str, render: bool = False
    ) -> None:
        """evorobotpy2's ``-p -g NAME`` where NAME is a test rather than a file (competitive
        coevolution's tournaments, on the run folder ``folder``); an algorithm without
        such tests replays agent files only."""
        raise InputError(
            f"{name}: no such file (algo = {config.exp.algo} replays an agent file: "
            "-t FILE or -p -g FILE)"
        )


class WorkersRule:
    """What ``-w N`` means for an algorithm, and what the pipeline passes it."""

    meaning: ClassVar[str] = ""  # for the docs

    def check(self, config: Config, n: int) -> None:
        """Raise :class:`InputError` when ``-w n`` cannot run ``config``."""

    def for_cpus(self, config: Config, cpus: int) -> int:
        """The ``-w`` of a replication given ``cpus`` cores (``reproduce.py -w``,
        ``--cpus-per-task``)."""
        return cpus


class EvaluationProcesses(WorkersRule):
    """OpenAI-ES: ``-w N`` evaluates the population on N MPI processes, any N."""

    meaning = "N processes evaluate the population (MPI)"


class EnvironmentProcesses(WorkersRule):
    """RL: ``-w`` is 1 (the ``n_envs`` environments in the training process) or ``n_envs``
    (one process each); the rollout does not depend on it."""

    meaning = "1: the n_envs environments in the training process; n_envs: one process each"

    def check(self, config: Config, n: int) -> None:
        n_envs = config.algo.n_envs
        if n in (1, n_envs):
            return
        where = f"-w {n}: {config.path} [ALGO] n_envs = {n_envs}: algo = {config.exp.algo}"
        if n_envs == 1:
            raise InputError(
                f"{where} runs its one environment in the training process: use -w 1 "
                "(to run environments in processes, raise n_envs, which changes the rollout)"
            )
        raise InputError(
            f"{where} runs its environments in the training process (-w 1) or one process "
            f"each (-w {n_envs}); changing n_envs changes the number of environments and "
            "the rollout"
        )

    def for_cpus(self, config: Config, cpus: int) -> int:
        n_envs = config.algo.n_envs
        return n_envs if 1 < n_envs <= cpus else 1


@dataclass(frozen=True)
class AlgorithmSpec:
    name: str
    config_class: type
    implementation_path: str  # "module:Class" of its Algorithm
    policy_kinds: tuple[str, ...]  # [POLICY] kinds it trains (the first is the default)
    agent_suffix: str  # of bestS/bestgS files
    checkpoint_suffix: str
    workers_rule: WorkersRule
    aliases: tuple[str, ...] = ()

    def implementation(self) -> Algorithm:
        """The algorithm's implementation (imported now, made once per process)."""
        if self.implementation_path not in _INSTANCES:
            module, cls = self.implementation_path.split(":")
            _INSTANCES[self.implementation_path] = getattr(importlib.import_module(module), cls)()
        return _INSTANCES[self.implementation_path]


_INSTANCES: dict[str, Algorithm] = {}

ALGORITHMS: dict[str, AlgorithmSpec] = {
    "OpenAI-ES": AlgorithmSpec(
        name="OpenAI-ES",
        config_class=OpenAIESConfig,
        implementation_path="evorobotpy2.evolution:OpenAIESAlgorithm",
        policy_kinds=("evonet", "cnn"),
        agent_suffix=".npy",
        checkpoint_suffix=".npz",
        workers_rule=EvaluationProcesses(),
        aliases=("openaies", "openai_es", "es"),
    ),
    "SSS": AlgorithmSpec(
        name="SSS",
        config_class=SSSConfig,
        implementation_path="evorobotpy2.evolution:OpenAIESAlgorithm",
        policy_kinds=("evonet", "cnn"),
        agent_suffix=".npy",
        checkpoint_suffix=".npz",
        workers_rule=EvaluationProcesses(),
        aliases=("sss",),
    ),
    **{
        name: AlgorithmSpec(
            name=name,
            config_class=cls,
            implementation_path="evorobotpy2.coevolution:CoevolutionAlgorithm",
            policy_kinds=("evonet",),
            agent_suffix=".npy",
            checkpoint_suffix=".npz",
            workers_rule=EvaluationProcesses(),
        )
        for name, cls in (("coevo", CoevoConfig), ("coevo2", Coevo2Config))
    },
    **{
        name: AlgorithmSpec(
            name=name,
            config_class=cls,
            implementation_path="evorobotpy2.rl:StableBaselinesAlgorithm",
            policy_kinds=("sb3",),
            agent_suffix=".zip",
            checkpoint_suffix=".zip",
            workers_rule=EnvironmentProcesses(),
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
