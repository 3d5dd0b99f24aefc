"""BipedalWalker and BipedalWalkerHardcore without the "keep the head straight" incentive.

gymnasium's BipedalWalker (box2d), unchanged but for the reward:

- Action space: ``Box(-1, 1, (4,))``, hip and knee torques of both legs.
- Observation space: ``Box(..., (24,))``: hull angle, angular and linear speeds, joint
  angles and speeds, leg contacts, 10 lidar readings (gymnasium's).
- Reward, ``-v3`` (gymnasium's): change of ``130·x/SCALE − 5·|hull angle|`` minus the torque
  cost, −100 on a fall. ``-v5``: the same without ``−5·|hull angle|`` (no incentive to keep
  the hull upright): ``reward_v5 = reward_v3 + 5·(|angle_t| − |angle_{t−1}|)``, except on the
  first step (no previous shaping) and on a fall (−100 in both).
- Episode end: a fall or the end of the terrain (terminated); 1600 steps (2000 for
  Hardcore) truncate, as gymnasium registers them.
- ``info["distance"]``: the hull's forward travel since reset in Box2D world units (the x
  axis gymnasium's shaping uses), in both versions so that they compare. ``import xenvs``
  re-registers gymnasium's ``-v3`` ids with this class to add it; their MDP is unchanged.
- Versions: v3 as gymnasium's; v5 added here for Milano & Nolfi's reward-shaping comparison.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.envs.box2d.bipedal_walker import BipedalWalker

UPRIGHT_WEIGHT = 5.0  # gymnasium's weight of |hull angle| in the shaping


class XBipedalWalker(BipedalWalker):
    def __init__(
        self, render_mode: str | None = None, hardcore: bool = False, upright_incentive: bool = True
    ) -> None:
        super().__init__(render_mode=render_mode, hardcore=hardcore)
        self.upright_incentive = upright_incentive
        self._prev_angle = 0.0
        self._start_x = 0.0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        # gymnasium's reset ends with one step of zero torques (through self.step), which
        # sets the shaping that the first real step differs from.
        obs, info = super().reset(seed=seed, options=options)
        self._prev_angle = abs(float(self.hull.angle))
        self._start_x = float(self.hull.position[0])
        info = dict(info, distance=0.0)
        return obs, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        had_shaping = self.prev_shaping is not None
        obs, reward, terminated, truncated, info = super().step(action)
        angle = abs(float(self.hull.angle))
        fell = self.game_over or self.hull.position[0] < 0
        if not self.upright_incentive and had_shaping and not fell:
            reward = float(reward) + UPRIGHT_WEIGHT * (angle - self._prev_angle)
        self._prev_angle = angle
        info = dict(info, distance=float(self.hull.position[0]) - self._start_x)
        return obs, float(reward), terminated, truncated, info
