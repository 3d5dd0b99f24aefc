"""SlimeVolley: the ``slimevolleygym`` game through the gymnasium API, standard and symmetric.

The trained agent plays the right side against the package's built-in baseline policy (a
tiny fixed RNN), as in the package and in Milano & Nolfi's study.

- Action space: ``Box(-1, 1, (3,))``: forward, backward, jump, each pressed when its value
  is > 0 (the package's own reading of a float action), so continuous policies use it as is.
- Observation space: ``Box(..., (12,))`` float32: the package's 12 state values (agent,
  ball and opponent positions and speeds, from the agent's point of view, divided by 10).
- Reward: +1 when the opponent misses the ball, −1 when the agent does.
- Episode end: terminated when a side has lost its 5 lives; truncated after 3000 steps.
- Seeding: ``reset(seed=s)`` seeds gymnasium's ``np_random``, from which every ball launch
  is drawn (the package's uniform(−20, 20) horizontal and uniform(10, 25) vertical speed);
  the baseline policy's state is reset with every episode, so that an episode depends on its
  seed only.
- ``SlimeVolleySymmetric-v0``: episodes come in pairs, counted from the last
  ``reset(seed=...)``. Even episodes (0, 2, ...) launch the ball at random; in the odd
  episode that follows, the k-th launch is the mirror image of the k-th launch of the
  previous episode (horizontal speed negated, vertical kept); launches beyond those of the
  previous episode are random.
- ``info``: ``launches`` (the (vx, vy) launches of this episode so far), ``episode``
  (index since the last seeded reset), ``lives`` and ``opponent_lives``.
- Rendering: ``rgb_array`` (drawn with the package's pixel renderer, no display needed) and
  ``human`` (the same frames in a pygame window).
- Versions: v0.

The package needs the old ``gym`` at import time: it is imported when an environment is
first made, with gym's import-time notices kept out of the user's output.
"""

from __future__ import annotations

import contextlib
import io
import warnings
from typing import Any

import gymnasium as gym
import numpy as np

_module = None


def load_slimevolley():
    """Import ``slimevolleygym.slimevolley`` once, silencing gym's notices."""
    global _module
    if _module is None:
        with (
            contextlib.redirect_stderr(io.StringIO()),
            contextlib.redirect_stdout(io.StringIO()),
            warnings.catch_warnings(),
        ):
            warnings.simplefilter("ignore")
            from slimevolleygym import slimevolley
        _module = slimevolley
    return _module


class _Launcher:
    """Stands in for the game's random generator: draws, records and mirrors launches.

    The game asks for ``uniform(-20, 20)`` then ``uniform(10, 25)`` at every launch.
    """

    def __init__(self) -> None:
        self.rng: np.random.Generator | None = None
        self.mirror: list[tuple[float, float]] = []
        self.launches: list[tuple[float, float]] = []
        self._vx: float | None = None

    def start_episode(self, rng: np.random.Generator, mirror: list[tuple[float, float]]) -> None:
        self.rng, self.mirror, self.launches, self._vx = rng, mirror, [], None

    def uniform(self, low: float, high: float) -> float:
        if self.rng is None:  # the game's construction: a placeholder never played
            return 0.5 * (low + high)
        k = len(self.launches)
        if self._vx is None:  # horizontal speed
            if k < len(self.mirror):
                self._vx = -self.mirror[k][0]
            else:
                self._vx = float(self.rng.uniform(low=low, high=high))
            return self._vx
        vy = self.mirror[k][1] if k < len(self.mirror) else float(self.rng.uniform(low, high))
        self.launches.append((self._vx, vy))
        self._vx = None
        return vy


class SlimeVolleyEnv(gym.Env):
    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}

    def __init__(self, render_mode: str | None = None, symmetric: bool = False) -> None:
        if render_mode not in (None, "human", "rgb_array"):
            raise ValueError(
                f"render_mode must be None, 'human' or 'rgb_array', got {render_mode!r}"
            )
        sv = load_slimevolley()
        self._sv = sv
        self.render_mode = render_mode
        self.symmetric = symmetric
        self._game_env = sv.SlimeVolleyEnv()
        self._game_env.t_limit = 1 << 62  # gymnasium's TimeLimit truncates (3000 steps)
        self._launcher = _Launcher()
        self._game_env.game = sv.Game(np_random=self._launcher)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        high = np.full(12, np.finfo(np.float32).max, dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self._episode = -1
        self._previous: list[tuple[float, float]] = []
        self._window = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._episode = 0 if seed is not None or self._episode < 0 else self._episode + 1
        odd = self.symmetric and self._episode % 2 == 1
        self._launcher.start_episode(self.np_random, self._previous if odd else [])
        self._game_env.policy.reset()
        obs = self._game_env.reset()
        if self.render_mode == "human":
            self._show()
        return np.asarray(obs, dtype=np.float32), self._info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = np.asarray(action, dtype=np.float32)
        if a.shape != (3,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action must be 3 finite values, got {action!r}")
        obs, reward, _, _ = self._game_env.step(a)
        game = self._game_env.game
        terminated = game.agent_left.life <= 0 or game.agent_right.life <= 0
        if terminated:
            self._previous = list(self._launcher.launches)
        if self.render_mode == "human":
            self._show()
        return (
            np.asarray(obs, dtype=np.float32),
            float(reward),
            bool(terminated),
            False,
            self._info(),
        )

    def _info(self) -> dict[str, Any]:
        game = self._game_env.game
        return {
            "launches": list(self._launcher.launches),
            "episode": self._episode,
            "lives": game.agent_right.life,
            "opponent_lives": game.agent_left.life,
        }

    def _frame(self) -> np.ndarray:
        sv = self._sv
        pixel_mode = sv.PIXEL_MODE
        sv.PIXEL_MODE = True  # the package's numpy renderer; restored at once
        try:
            return np.ascontiguousarray(self._game_env.game.display(None))
        finally:
            sv.PIXEL_MODE = pixel_mode

    def render(self) -> np.ndarray | None:
        if self.render_mode == "rgb_array":
            return self._frame()
        return None

    def _show(self) -> None:
        import pygame

        frame = self._frame()
        if self._window is None:
            pygame.init()
            self._window = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
        pygame.surfarray.blit_array(self._window, frame.swapaxes(0, 1))
        pygame.event.pump()
        pygame.display.flip()

    def close(self) -> None:
        if self._window is not None:
            import pygame

            pygame.display.quit()
            self._window = None
