"""The Atari preprocessing of Mnih et al. (2015), the same for every algorithm, on top of
ale-py's games (``ALE/Breakout-v5``, ``ALE/Centipede-v5``, ...), and where the player is.

- :func:`preprocess`: up to 30 no-op actions at reset, 4 frames per action with the
  maximum of the last two (flicker), 84 x 84 grayscale, FIRE pressed once after reset in
  games that need it to start, the last 4 frames stacked: observations ``Box(0, 255,
  (4, 84, 84), uint8)``. The base game must skip no frames (``frameskip=1``); sticky
  actions are off (``repeat_action_probability=0``) as in the study's era, unless the ini
  says otherwise. Rewards are the game's score (no clipping) and an episode is a whole game
  (all lives): the RL side adds its training-only signals (lost life, clipped reward).
- :data:`PLAYERS`: the player's position read from the emulator's RAM (ale-py 0.12.1,
  checked against rendered frames): Breakout's paddle, Centipede's wand.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

FRAME_STACK = 4
NOOP_MAX = 30
FRAME_SKIP = 4
SCREEN = 84


class FireOnReset(gym.Wrapper):
    """Press FIRE once after every reset, in games whose second action is FIRE (Breakout
    serves its first ball then). Later balls are the policy's to serve."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        meanings = env.unwrapped.get_action_meanings()
        self._fire = meanings.index("FIRE") if "FIRE" in meanings else None

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        if self._fire is None:
            return obs, info
        obs, _, terminated, truncated, info = self.env.step(self._fire)
        if terminated or truncated:
            obs, info = self.env.reset()
        return obs, info


def preprocess(env: gym.Env) -> gym.Env:
    """``env`` (an ALE game with ``frameskip=1``) as Mnih et al. (2015) fed it to a network."""
    env = gym.wrappers.AtariPreprocessing(
        env,
        noop_max=NOOP_MAX,
        frame_skip=FRAME_SKIP,
        screen_size=SCREEN,
        terminal_on_life_loss=False,
        grayscale_obs=True,
    )
    env = FireOnReset(env)
    return gym.wrappers.FrameStackObservation(env, FRAME_STACK)


# Defaults of the base game under this preprocessing (the ini's env_kwargs win).
BASE_KWARGS = {"frameskip": 1, "repeat_action_probability": 0.0}


def breakout_paddle(ram: np.ndarray) -> tuple[float, float] | None:
    """The paddle's centre in screen pixels (x, y): x = ram[72] - 39, on rows 189-192."""
    return float(int(ram[72]) - 39), 190.5


def centipede_wand(ram: np.ndarray) -> tuple[float, float] | None:
    """The wand's position in screen pixels: x = 16 + ram[111] (left edge), y about
    3 * ram[113] + 4; None while it is not on screen (ram[35] != 22: dying)."""
    if int(ram[35]) != 22:
        return None
    return float(16 + int(ram[111])), float(3 * int(ram[113]) + 4)


PLAYERS: dict[str, Callable[[np.ndarray], tuple[float, float] | None]] = {
    "Breakout": breakout_paddle,
    "Centipede": centipede_wand,
}


def game_name(env: gym.Env) -> str:
    """'Breakout' for an ALE Breakout environment (its ROM's name)."""
    spec = env.unwrapped.spec
    name = spec.name if spec is not None else ""
    return name.split("/")[-1].replace("NoFrameskip", "")


def player_position(env: gym.Env) -> tuple[float, float] | None:
    """Where the player is on the screen now (None when the game has no reader or the
    player is not on screen)."""
    reader = PLAYERS.get(game_name(env))
    if reader is None:
        return None
    return reader(env.unwrapped.ale.getRAM())
