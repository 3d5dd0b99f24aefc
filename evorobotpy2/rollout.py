"""The rollout loop every agent uses (evolved networks and RL models alike), and every seed
the project derives, in one place.

Seeds (``seed`` is the replication's seed, ``-s``):

- training evaluations of generation ``g``: :func:`training_seeds`,
  ``SeedSequence([seed, g])``, one 32-bit seed per evaluation unit; an evaluation's first
  episode resets with it, the following ones continue the environment's generator;
- post-evaluation during training (OpenAI-ES's best sample of each generation, and RL
  models every ``evaleach`` steps): episode ``t`` resets with ``seed + 100000 + t``
  (evorobotpy2's);
- replay (``es.py -t``): ``seed + 100000`` at the first reset, the following episodes
  continue (evorobotpy2's);
- analysis (``postevaluate.py``): episode ``k`` of replication ``s`` resets with
  ``200000 + 1000·s + k``, seeds that neither training nor its post-evaluation use;
- the warm-up reset of every training evaluator's environment: ``2**31 - 1``.

Episodes that measure an agent (post-evaluation during training, replay, analysis) are
*evaluation* episodes (:func:`run_episode`'s ``evaluation``): they play the environment's
standard problem even where training plays a variant of it.

Invariant: nothing random in an episode depends on where or when it runs, only on these
seeds; so serial and MPI runs, and interrupted and resumed ones, meet the same conditions.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

POSTEVAL_SEED_OFFSET = 100000
WARM_UP_SEED = 2**31 - 1  # the reset every evaluator does before its first task
ANALYSIS_SEED_BASE = 200000
ANALYSIS_SEEDS_PER_REPLICATION = 1000


def training_seeds(run_seed: int, generation: int, units: int) -> list[int]:
    """The environment seeds of one generation's evaluation units."""
    return np.random.SeedSequence([run_seed, generation]).generate_state(units).tolist()


def postevaluation_seed(run_seed: int, episode: int) -> int:
    return run_seed + POSTEVAL_SEED_OFFSET + episode


def analysis_seed(replication: int, episode: int) -> int:
    return ANALYSIS_SEED_BASE + ANALYSIS_SEEDS_PER_REPLICATION * replication + episode


@dataclass(frozen=True)
class Episode:
    """What one episode gave."""

    reward: float
    steps: int
    distance: float  # info["distance"] at the end (NaN where the environment has none)
    finite: bool  # False when a reward or an observation was NaN or infinite


class NonFiniteObservation(Exception):
    """Raised by an ``act`` function that met a NaN or infinite observation."""


StepHook = Callable[[Any, int, float, dict], None]  # (env, step, reward so far, info)


def run_episode(
    env: Any,
    act: Callable[[Any], object],
    maxsteps: int,
    seed: int | None,
    on_step: StepHook | None = None,
    fresh: bool = False,
    evaluation: bool = False,
) -> Episode:
    """Reset ``env`` with ``seed`` (None: continue its generator), step ``act(obs)`` until the
    episode ends or ``maxsteps``. ``fresh`` asks the environment for an episode that does
    not depend on its earlier ones (the reset option ``fresh``; environments that always
    are ignore it). ``evaluation`` says that the episode measures the agent: the reset
    option ``evaluation`` asks environments that train on something other than their
    standard problem (Slime Volley's ``reward``/``ending`` readings) for the standard one;
    the others ignore it.

    A NaN or infinite reward, or an ``act`` that raises :class:`NonFiniteObservation`, ends
    the episode and marks it not finite. ``on_step(env, step, reward so far, info)``, when
    given, is called after the reset (step 0) and after every step (videos and position maps
    watch episodes through it; the loop stays the same).
    """
    options = {"fresh": True} if fresh else {}
    if evaluation:
        options["evaluation"] = True
    obs, info = env.reset(seed=seed, options=options or None)
    step = env.step
    total = 0.0
    steps = 0
    finite = True
    if on_step is not None:
        on_step(env, 0, total, info)
    try:
        for _ in range(maxsteps):
            obs, reward, terminated, truncated, info = step(act(obs))
            steps += 1
            if not math.isfinite(reward):
                finite = False
                break
            total += reward
            if on_step is not None:
                on_step(env, steps, total, info)
            if terminated or truncated:
                break
    except NonFiniteObservation:
        finite = False
    return Episode(float(total), steps, float(info.get("distance", math.nan)), finite)
