"""Making environments from ``[EXP] environment``: a gymnasium id, the project's ``xenvs``
ids included (imported here so that they resolve)."""

from __future__ import annotations

import difflib
import importlib
import warnings
from typing import Any

import gymnasium as gym
import numpy as np

from .errors import ConfigError

_xenvs_loaded = False


def load_project_envs() -> None:
    """Register the project's environments (``xenvs``) with gymnasium, once."""
    global _xenvs_loaded
    if _xenvs_loaded:
        return
    try:
        importlib.import_module("xenvs")
    except ModuleNotFoundError as exc:
        if exc.name != "xenvs":
            raise
    _xenvs_loaded = True


def make_env(env_id: str, *, render_mode: str | None = None, ini: str | None = None) -> gym.Env:
    """``gymnasium.make(env_id)``, with errors that name the ini key that asked for it."""
    load_project_envs()
    where = {"file": ini, "section": "EXP", "key": "environment", "value": env_id}
    try:
        with warnings.catch_warnings():
            # gymnasium calls a -v0/-v3 id "out of date" when a -v5 exists; here the versions
            # are reward variants of one problem, not replacements.
            warnings.filterwarnings("ignore", message=".*is out of date")
            env = gym.make(env_id, render_mode=render_mode, disable_env_checker=True)
    except gym.error.Error as exc:
        ids = list(gym.registry)
        close = difflib.get_close_matches(env_id, ids, n=3)
        hint = f"; close registered ids: {', '.join(close)}" if close else ""
        raise ConfigError(f"cannot make this environment ({exc}){hint}", **where) from None
    except ImportError as exc:
        raise ConfigError(
            f"this environment needs a package that is not installed: {exc}", **where
        ) from None
    check_spaces(env, where)
    return env


def check_spaces(env: gym.Env, where: dict[str, Any]) -> None:
    obs, act = env.observation_space, env.action_space
    if not (isinstance(obs, gym.spaces.Box) and len(obs.shape) == 1):
        env.close()
        raise ConfigError(
            f"observations must be a 1-D Box for an evonet policy, this environment has {obs}",
            **where,
        )
    if not (
        (isinstance(act, gym.spaces.Box) and len(act.shape) == 1)
        or isinstance(act, gym.spaces.Discrete)
    ):
        env.close()
        raise ConfigError(
            "actions must be a 1-D Box or Discrete for an evonet policy, "
            f"this environment has {act}",
            **where,
        )


def space_sizes(env: gym.Env) -> tuple[int, int, bool]:
    """(number of inputs, number of outputs, whether actions are discrete)."""
    ninputs = int(np.prod(env.observation_space.shape))
    if isinstance(env.action_space, gym.spaces.Discrete):
        return ninputs, int(env.action_space.n), True
    return ninputs, int(env.action_space.shape[0]), False
