"""Making environments from ``[EXP] environment`` (a gymnasium id, the project's ``xenvs``
ids included: imported here so that they resolve) and ``[EXP] env_kwargs``."""

from __future__ import annotations

import difflib
import functools
import importlib
import importlib.util
import os
import warnings
from typing import Any

import gymnasium as gym
import numpy as np

from .errors import ConfigError


@functools.cache
def _load_xenvs() -> None:
    try:
        importlib.import_module("xenvs")
    except ModuleNotFoundError as exc:
        if exc.name != "xenvs":
            raise


@functools.cache
def _load_atari() -> None:
    try:
        import ale_py
    except ImportError:
        return  # the atari extra is not installed: ALE ids stay unknown (see make_env)
    gym.register_envs(ale_py)


def load_project_envs(env_id: str | None = None) -> None:
    """Register the project's environments (``xenvs``) with gymnasium and, when ale-py is
    installed, the Atari games (``ALE/...``, ``PongNoFrameskip-v4``), each once; the games
    are left out when ``env_id`` is registered without them (importing ale-py is a fifth
    of a short run's start-up)."""
    _load_xenvs()
    if env_id is None or env_id not in gym.registry:
        _load_atari()


def has_display() -> bool:
    """Whether a window can be opened (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


# Old gym ids in evorobotpy2's ini files that gymnasium no longer registers, and the id each
# runs as here (gymnasium keeps only the successor): the command line says so once.
SUCCESSORS = {
    "Pendulum-v0": "Pendulum-v1",
}


def successor_note(env_id: str) -> str:
    """The one line that says an old gym id runs as its gymnasium successor ('' if not)."""
    new = SUCCESSORS.get(env_id)
    if new is None:
        return ""
    return (
        f"environment {env_id}: gym's id, which gymnasium no longer has; running its "
        f"successor {new} (gym renamed the environment when it revised it; the task is the "
        "same)"
    )


def make_env(
    env_id: str,
    *,
    render_mode: str | None = None,
    ini: str | None = None,
    kwargs: dict[str, Any] | None = None,
) -> gym.Env:
    """``gymnasium.make(env_id, **kwargs)``, with errors that name the ini key that asked
    for it (``environment``, or ``env_kwargs`` for the keyword arguments)."""
    load_project_envs(env_id)
    where = {"file": ini, "section": "EXP", "key": "environment", "value": env_id}
    env_id = SUCCESSORS.get(env_id, env_id)
    kwargs = dict(kwargs or {})
    try:
        with warnings.catch_warnings():
            # gymnasium calls a -v0/-v3 id "out of date" when a -v5 exists; here the versions
            # are reward variants of one problem, not replacements.
            warnings.filterwarnings("ignore", message=".*is out of date")
            # An environment that does not render may take no render_mode at all.
            mode = {"render_mode": render_mode} if render_mode is not None else {}
            return gym.make(env_id, disable_env_checker=True, **mode, **kwargs)
    except (TypeError, ValueError) as exc:
        if not kwargs:
            raise
        given = ", ".join(f"{k}={v}" for k, v in kwargs.items())
        raise ConfigError(
            f"{env_id} refused these arguments ({exc})",
            file=ini,
            section="EXP",
            key="env_kwargs",
            value=given,
        ) from exc
    except gym.error.Error as exc:
        namespace = gym.envs.registration.parse_env_id(env_id)[0] if "/" in env_id else None
        if namespace == "ALE" and importlib.util.find_spec("ale_py") is None:
            raise ConfigError(
                "Atari games need ale-py (it ships the ROMs), in the atari extra: "
                "pip install -e '.[atari]'",
                **where,
            ) from exc
        load_project_envs()  # every id, the games' too, for the close ones
        ids = list(gym.registry)
        close = difflib.get_close_matches(env_id, ids, n=3)
        hint = f"; close registered ids: {', '.join(close)}" if close else ""
        raise ConfigError(f"cannot make this environment ({exc}){hint}", **where) from exc
    except ImportError as exc:
        raise ConfigError(
            f"this environment needs a package that is not installed: {exc}", **where
        ) from exc


def make_config_env(
    config: Any, render_mode: str | None = None, render_kwargs: dict[str, Any] | None = None
) -> gym.Env:
    """The environment of a loaded ini, preprocessed as ``[EXP] preprocessing`` says
    (``render_kwargs``: the frame size, for environments that take one)."""
    atari = config.exp.preprocessing == "atari"
    base = {}
    if atari:
        from xenvs.atari import BASE_KWARGS

        base = dict(BASE_KWARGS)
    # An environment that needs the episode's length (a time sensor: evorobotpy2's two-robot
    # worlds) names its keyword in its metadata; it gets the ini's maxsteps.
    try:
        creator = entry_point(SUCCESSORS.get(config.exp.environment, config.exp.environment))
    except Exception:  # noqa: BLE001 (make_env below says what is wrong with the id)
        creator = None
    wants = (getattr(creator, "metadata", None) or {}).get("episode_steps_kwarg")
    if wants and wants not in config.env_kwargs:
        base[wants] = config.policy.maxsteps
    env = make_env(
        config.exp.environment,
        render_mode=render_mode,
        ini=config.path,
        kwargs={**base, **config.env_kwargs, **(render_kwargs or {})},
    )
    if not atari:
        return env
    from xenvs.atari import preprocess

    try:
        return preprocess(env)
    except (ValueError, AttributeError, gym.error.Error) as exc:
        env.close()
        raise ConfigError(
            f"the atari preprocessing cannot wrap {config.exp.environment} ({exc})",
            file=config.path,
            section="EXP",
            key="preprocessing",
            value="atari",
        ) from exc


def entry_point(env_id: str) -> Any:
    """The class (or function) gymnasium makes ``env_id`` with."""
    from gymnasium.envs.registration import load_env_creator

    load_project_envs(env_id)
    spec = gym.spec(env_id)
    return spec.entry_point if callable(spec.entry_point) else load_env_creator(spec.entry_point)


def render_size_kwargs(env_id: str, width: int, height: int) -> dict[str, int]:
    """``{"width": w, "height": h}`` for environments whose constructor takes a frame size
    (the project's locomotors, gymnasium's MuJoCo environments), else nothing."""
    import inspect

    try:
        parameters = inspect.signature(entry_point(env_id)).parameters
    except (TypeError, ValueError):
        return {}
    return {"width": width, "height": height} if {"width", "height"} <= set(parameters) else {}


def render_modes(env_id: str) -> list[str]:
    """The render modes ``env_id`` declares (its class's ``metadata["render_modes"]``)."""
    metadata = getattr(entry_point(env_id), "metadata", None) or {}
    return list(metadata.get("render_modes", []))


def space_sizes(env: gym.Env, ini: str | None = None) -> tuple[int, int, bool]:
    """(number of inputs, number of outputs, whether actions are discrete) of a vector
    policy; an environment it cannot drive is an error on ``[EXP] environment``."""
    obs, act = env.observation_space, env.action_space
    where = {
        "file": ini,
        "section": "EXP",
        "key": "environment",
        "value": getattr(env.spec, "id", None),
    }
    if not (isinstance(obs, gym.spaces.Box) and len(obs.shape) == 1):
        raise ConfigError(
            f"observations must be a 1-D Box for an evonet policy, this environment has {obs}",
            **where,
        )
    ninputs = int(np.prod(obs.shape))
    if isinstance(act, gym.spaces.Discrete):
        return ninputs, int(act.n), True
    if isinstance(act, gym.spaces.Box) and len(act.shape) == 1:
        return ninputs, int(act.shape[0]), False
    raise ConfigError(
        f"actions must be a 1-D Box or Discrete for an evonet policy, this environment has {act}",
        **where,
    )
