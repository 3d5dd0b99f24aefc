"""Saved agents, whatever trained them: one loader for replay, post-evaluation and videos.

An agent has ``env`` (the environment it acts in), ``episode(env_seed, on_step=None) ->
Episode`` (through the one rollout loop of :mod:`evorobotpy2.rollout`; always an evaluation
episode: the environment's standard problem) and ``close()``.
The algorithm that trained it (``[EXP] algo`` of its ini) knows how to load it: an evolved
genotype (``.npy``) on its policy, or a stable-baselines3 model (``.zip``).
"""

from __future__ import annotations

import glob
import os
from typing import Any, Protocol

from .errors import InputError
from .files import RESOLVED
from .rollout import Episode, StepHook


class Agent(Protocol):
    env: Any

    def episode(self, env_seed: int | None, on_step: StepHook | None = None) -> Episode: ...

    def close(self) -> None: ...


def load_agent(
    config: Any,
    path: str,
    render_mode: str | None = None,
    render_kwargs: dict[str, Any] | None = None,
) -> Agent:
    """The agent saved at ``path``, trained with the ini ``config`` (``render_kwargs``: the
    environment's frame size, where it takes one)."""
    require_file(path)
    return config.algorithm.implementation().load_agent(config, path, render_mode, render_kwargs)


def require_file(path: str) -> None:
    """A path that must be an existing file: said first, before anything about what is
    beside it."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not a file")


def require_folder(path: str) -> None:
    """A path that must be an existing folder (a run folder)."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such folder")
    if not os.path.isdir(path):
        raise InputError(f"{path}: not a folder (a run folder: the files of a condition)")


def ini_in_folder(folder: str, what: str | None = None) -> str:
    """The ini of the runs in ``folder``: its resolved ini (``NAME.resolved.ini``, what an
    es.py --set run ran) when it has one, else its one ini (es.py leaves a copy of its ini
    beside the runs); ``what`` names what asked (an agent file) in the error when there is
    none, or several."""
    require_folder(folder or ".")
    inis = sorted(glob.glob(os.path.join(folder, "*.ini")))
    resolved = [p for p in inis if p.endswith(RESOLVED)]
    if len(resolved) == 1:
        return resolved[0]
    if len(inis) == 1:
        return inis[0]
    who = what or folder
    if not inis:
        raise InputError(
            f"{who}: no .ini file in {folder or '.'} to say how it was trained "
            "(give one with -f INI, or copy the training ini there)"
        )
    names = ", ".join(os.path.basename(p) for p in inis)
    raise InputError(
        f"{who}: {len(inis)} .ini files in {folder or '.'} ({names}); choose one with -f INI"
    )


def ini_beside(path: str) -> str:
    """The ini in the folder of an agent file."""
    require_file(path)
    return ini_in_folder(os.path.dirname(path) or ".", path)
