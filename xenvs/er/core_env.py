"""The gymnasium face of a compiled Er core (:mod:`xenvs.er._core`), shared by the four Er
environments.

Invariants: the subclass builds ``self.core`` in its ``__init__``; ``reset(seed=S)`` seeds
the core's generator and ``reset()`` continues it (evorobotpy2's ``env.seed(S)``); an
episode ends only when the core says so (``terminated``), never by truncation: the
caller's ``maxsteps`` is the time limit; ``info`` is always empty.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym


class CoreEnv(gym.Env):
    """A gymnasium environment whose physics and sensors are ``self.core``'s."""

    core: Any  # a _core.*Core: reset(seed) -> obs; step(action) -> (obs, reward, terminated)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        return self.core.reset(seed), {}

    def step(self, action):
        obs, reward, terminated = self.core.step(action)
        return obs, reward, terminated, False, {}
