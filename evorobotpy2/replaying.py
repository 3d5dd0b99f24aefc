"""Replaying a saved agent with evorobotpy2's protocol: the environment (and the action
noise) seeded with ``seed + 100000`` at the first reset, the following episodes reset
without a new seed."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .agents import load_agent
from .envs import has_display
from .errors import DisplayError
from .rollout import POSTEVAL_SEED_OFFSET, Episode, StepHook


@dataclass(frozen=True)
class ReplayResult:
    episodes: list[Episode]
    neurons: Any = None  # the NeuronRecorder of a replay with neurons=True

    @property
    def average(self) -> float:
        return float(np.mean([ep.reward for ep in self.episodes]))

    @property
    def total_steps(self) -> int:
        return sum(ep.steps for ep in self.episodes)


def replay(
    config,
    seed: int,
    path: str,
    *,
    render: bool = False,
    render_mode: str | None = None,
    render_kwargs: dict | None = None,
    episodes: int | None = None,
    echo: Callable[[str], None] | None = print,
    on_step: StepHook | None = None,
    neurons: bool = False,
    describe: bool = False,
) -> ReplayResult:
    """Run ``episodes`` (default: pepisodes, or episodes when pepisodes = 0) episodes;
    ``render`` shows them in a window; ``render_mode`` and ``on_step`` let a caller watch
    them otherwise (a video). ``neurons`` keeps every step's network activations
    (:class:`~evorobotpy2.neurons.NeuronRecorder`, in the result; ``on_step`` is called
    after it, and can read its latest values); ``describe`` echoes evorobotpy2's lines on
    the policy and network first."""
    if render and not has_display():
        raise DisplayError("--render needs a display (DISPLAY is not set); replay without it")
    agent = load_agent(config, path, "human" if render else render_mode, render_kwargs)
    try:
        recorder = None
        if neurons:
            from .neurons import NeuronRecorder, network_of

            recorder = NeuronRecorder(network_of(agent, path), then=on_step)
            if on_step is not None and hasattr(on_step, "watch"):
                on_step.watch(recorder)
            on_step = recorder
        if describe and echo is not None:
            for line in describe_agent(agent):
                echo(line)
        n = episodes if episodes is not None else config.post_episodes
        done = []
        for k in range(n):
            ep = agent.episode(seed + POSTEVAL_SEED_OFFSET if k == 0 else None, on_step)
            done.append(ep)
            if echo is not None:
                echo(f"Trial {k} Fit {ep.reward:.4f} Steps {ep.steps}")
        result = ReplayResult(done, recorder)
        if echo is not None:
            echo(f"Average Fitness {result.average:.4f} Total Steps {result.total_steps}")
        return result
    finally:
        agent.close()


def describe_agent(agent: Any) -> list[str]:
    """evorobotpy2's start-up lines for ``agent``'s policy (none for agents that are not
    on its networks)."""
    describe = getattr(getattr(agent, "policy", None), "describe", None)
    return describe() if callable(describe) else []
