"""Replaying a saved agent with evorobotpy2's protocol: the environment (and the action
noise) seeded with ``seed + 100000`` at the first reset, the following episodes reset
without a new seed."""

from __future__ import annotations

import os
import zipfile
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .config import Config
from .errors import DisplayError, GenotypeError, InputError
from .policy import Episode, Policy
from .results import load_npy
from .training import POSTEVAL_SEED_OFFSET


@dataclass(frozen=True)
class ReplayResult:
    episodes: list[Episode]

    @property
    def average(self) -> float:
        return float(np.mean([ep.reward for ep in self.episodes]))

    @property
    def total_steps(self) -> int:
        return sum(ep.steps for ep in self.episodes)


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def load_genotype_file(path: str) -> np.ndarray:
    if not os.path.isfile(path):
        raise InputError(f"{path}: genotype file not found")
    try:
        return np.asarray(load_npy(path), dtype=np.float64)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
        raise GenotypeError(f"{path}: not a .npy genotype file ({exc})") from None


class EvolvedAgent:
    """An evonet genotype file on its ini's policy."""

    def __init__(self, config: Config, path: str, render: bool = False) -> None:
        vector = load_genotype_file(path)
        self.policy = Policy(config, render_mode="human" if render else None)
        try:
            self.policy.load_vector(vector, source=path)
        except Exception:
            self.policy.close()
            raise

    def episode(self, env_seed: int | None) -> Episode:
        return self.policy.episode(env_seed)

    def close(self) -> None:
        self.policy.close()


def load_agent(config: Config, path: str, render: bool = False):
    """The saved agent at ``path``: an evolved genotype (.npy) or an RL model (.zip)."""
    from .algorithms import find_algorithm

    if find_algorithm(config.exp.algo).family == "rl":
        if render:
            raise InputError("--render is not available for RL replays yet")
        from .rl import load_agent as load_rl_agent

        return load_rl_agent(config, path)
    return EvolvedAgent(config, path, render)


def replay(
    config: Config,
    seed: int,
    path: str,
    *,
    render: bool = False,
    episodes: int | None = None,
    echo: Callable[[str], None] | None = print,
) -> ReplayResult:
    """Run ``episodes`` (default: pepisodes, or episodes when pepisodes = 0) episodes."""
    if render and not has_display():
        raise DisplayError("--render needs a display (DISPLAY is not set); replay without it")
    agent = load_agent(config, path, render)
    try:
        n = episodes if episodes is not None else config.post_episodes
        done = []
        for k in range(n):
            ep = agent.episode(seed + POSTEVAL_SEED_OFFSET if k == 0 else None)
            done.append(ep)
            if echo is not None:
                echo(f"Trial {k} Fit {ep.reward:.4f} Steps {ep.steps}")
        result = ReplayResult(done)
        if echo is not None:
            echo(f"Average Fitness {result.average:.4f} Total Steps {result.total_steps}")
        return result
    finally:
        agent.close()
