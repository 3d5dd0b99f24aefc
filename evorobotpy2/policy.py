"""An evonet policy acting in a gymnasium environment: the one rollout loop that training,
post-evaluation, replay and analysis all use."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from .config import Config
from .envs import make_env, space_sizes
from .errors import GenotypeError
from .net import Evonet


@dataclass(frozen=True)
class Episode:
    """What one episode gave."""

    reward: float
    steps: int
    distance: float  # info["distance"] at the end (NaN where the environment has none)
    finite: bool  # False when a reward or an observation was NaN or infinite


class NonFiniteObservation(Exception):
    """Raised by an ``act`` function that met a NaN or infinite observation."""


def run_episode(
    env: gym.Env, act: Callable[[np.ndarray], object], maxsteps: int, seed: int | None
) -> Episode:
    """The rollout loop of every agent (evolved networks and RL models alike).

    Resets ``env`` with ``seed`` (None: continue its generator), steps ``act(obs)`` until the
    episode ends or ``maxsteps``; a NaN or infinite reward, or an ``act`` that raises
    :class:`NonFiniteObservation`, ends the episode and marks it not finite.
    """
    obs, info = env.reset(seed=seed)
    step = env.step
    total = 0.0
    steps = 0
    finite = True
    try:
        for _ in range(maxsteps):
            obs, reward, terminated, truncated, info = step(act(obs))
            steps += 1
            if not math.isfinite(reward):
                finite = False
                break
            total += reward
            if terminated or truncated:
                break
    except NonFiniteObservation:
        finite = False
    return Episode(float(total), steps, float(info.get("distance", math.nan)), finite)


def build_net(config: Config, ninputs: int, noutputs: int) -> Evonet:
    p = config.policy
    return Evonet(
        ninputs,
        p.nhiddens,
        noutputs,
        nlayers=p.nlayers,
        bias=p.bias,
        afunction=p.afunction,
        out_type=p.out_type,
        winit=p.winit,
        wrange=p.wrange,
        clip=p.clip,
        normalize=p.normalize,
        action_noise=p.action_noise,
        action_noise_range=p.action_noise_range,
    )


class Policy:
    """The network of ``config`` wired to an environment (made from the ini unless given)."""

    def __init__(
        self, config: Config, env: gym.Env | None = None, render_mode: str | None = None
    ) -> None:
        self.config = config
        self.env = (
            env
            if env is not None
            else make_env(config.exp.environment, render_mode=render_mode, ini=config.path)
        )
        self.ninputs, self.noutputs, self.discrete = space_sizes(self.env)
        self.net = build_net(config, self.ninputs, self.noutputs)
        self.maxsteps = config.policy.maxsteps

    @property
    def nparams(self) -> int:
        return self.net.nparams

    @property
    def normalize(self) -> bool:
        return self.config.policy.normalize == 1

    def episode(self, env_seed: int | None) -> Episode:
        """Run one episode with the current genotype.

        ``env_seed`` seeds the environment's reset and the network's action noise; None
        continues both generators (evorobotpy2's replay after its first episode).
        """
        net = self.net
        if env_seed is not None:
            net.seed(env_seed)
        activate, discrete = net.activate, self.discrete
        bad_before = net.nonfinite_inputs

        def act(obs):
            out = activate(obs)
            if net.nonfinite_inputs != bad_before:
                raise NonFiniteObservation
            return int(out.argmax()) if discrete else out

        return run_episode(self.env, act, self.maxsteps, env_seed)

    # Genotype files: the genotype, then the normalisation vector when normalize = 1.
    def file_vector(self, genotype: np.ndarray) -> np.ndarray:
        genotype = np.asarray(genotype, dtype=np.float64)
        if self.normalize:
            return np.concatenate([genotype, self.net.normalization])
        return genotype.copy()

    def load_vector(self, vector: np.ndarray, source: str = "genotype") -> None:
        """Install a genotype file's contents (checked against the ini's network).

        evorobotpy2 files may hold the normalisation vector twice (genotype, vector, vector);
        identical extra copies are accepted.
        """
        vector = np.asarray(vector, dtype=np.float64).ravel()
        nnorm = 2 * self.ninputs if self.normalize else 0
        expected = self.nparams + nnorm
        extra = vector.size - expected
        duplicated = (
            nnorm > 0
            and extra > 0
            and extra % nnorm == 0
            and all(
                np.array_equal(vector[expected - nnorm : expected], vector[k : k + nnorm])
                for k in range(expected, vector.size, nnorm)
            )
        )
        if vector.size != expected and not duplicated:
            what = (
                f"{self.nparams} parameters + {nnorm} normalisation values"
                if self.normalize
                else f"{self.nparams} parameters"
            )
            raise GenotypeError(
                f"{source}: holds {vector.size} values, but the network of {self.config.path} "
                f"needs {expected} ({what}; environment {self.config.exp.environment}, "
                f"nhiddens {self.config.policy.nhiddens}, nlayers {self.config.policy.nlayers}, "
                f"bias {self.config.policy.bias}, action_noise "
                f"{self.config.policy.action_noise})"
            )
        vector = vector[:expected]
        if not np.all(np.isfinite(vector)):
            raise GenotypeError(f"{source}: holds non-finite values")
        self.net.set_genotype(vector[: self.nparams])
        if self.normalize:
            try:
                self.net.set_normalization(vector[self.nparams :])
            except ValueError as exc:
                raise GenotypeError(f"{source}: {exc}") from None

    def close(self) -> None:
        self.env.close()
