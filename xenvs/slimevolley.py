"""SlimeVolley: the ``slimevolleygym`` game through the gymnasium API, standard and symmetric.

The trained agent plays against the package's built-in baseline policy (a tiny fixed RNN),
as in the package and in Milano & Nolfi's study. The package controls its right-hand slime
and the study speaks of the left one; the game is the same seen in a mirror (observations
are given from each agent's own point of view), so nothing depends on the side.

- Action space: ``Box(-1, 1, (3,))``: forward, backward, jump, each pressed when its value
  is > 0 (the package's own reading of a float action), so continuous policies use it as is.
  ``metadata["button_actions"]`` says so, and the RL side gives its policies a
  ``MultiBinary(3)`` space (three coin flips) through a wrapper.
- Observation space: ``Box(..., (12,))`` float32: the package's 12 state values (agent,
  ball and opponent positions and speeds, from the agent's point of view, divided by 10).
- Reward: +1 when the opponent misses the ball, −1 when the agent does (``reward =
  "game"``, the default). ``reward = "survival"`` adds 0.01 at every step (the package's
  ``survival_bonus``, which it describes as easier to train).
- Episode end: terminated when a side has lost its 5 lives, truncated after 3000 steps
  (``ending = "lives"``, the default). ``ending = "time"`` plays the whole 3000 steps: when
  a side loses its last life, both sides get their 5 lives back and play on (the next
  serve is played, the serve pairing continues), so the episode's score is every point
  won minus every point lost in 3000 steps (EvoJAX's version of the game).
- Training and evaluation: ``reward`` and ``ending`` choose what *training* sees (readings
  of a study that does not say which game it trained on). An episode reset with
  ``options={"evaluation": True}`` is the standard game whatever they say (±1 per point,
  5 lives), the one that post-evaluations, replays and figures report; the project's
  rollout loop asks for it in every episode that measures an agent.
- Serves: every point starts with the ball launched from above the net with a horizontal
  speed drawn from uniform(−20, 20) (its sign says to which side) and a vertical one from
  uniform(10, 25), as in the package. The launch drawn after a game's last point is never
  played.
- Seeding: ``reset(seed=s)`` seeds gymnasium's ``np_random``, from which every launch is
  drawn; ``reset()`` continues the generator. The baseline policy's state is reset with
  every episode, so that an episode depends on its seed only.
- ``SlimeVolleySymmetric-v0``: launches come in mirrored pairs (the second of a pair keeps
  the vertical speed and negates the horizontal one: same speed, angle turned by 180°), so
  that both sides receive as many balls at the same angles. ``pairing`` says what is paired:

  - ``"serves"`` (default): serve 2k+1 of a game is the mirror image of serve 2k. Every game
    is balanced on its own (the played serves to each side differ by at most one),
    whatever the agents do and however many episodes an evaluation has. This is the
    reading of the study that fits its appendix (one episode per evaluation).
  - ``"episodes"``: episodes come in pairs, counted from the last ``reset(seed=...)``,
    which always starts a new pair. Even episodes (0, 2, ...) launch at random; in the odd
    episode that follows, the k-th launch mirrors the k-th launch of the episode before,
    however that one ended (lost lives, the time limit, or a reset before its end);
    launches beyond those are random. Needs two episodes per evaluation.
- ``info``: ``launches`` (the (vx, vy) launches of this episode so far, the one in play
  last), ``episode_index`` (the episode's index since the last seeded reset), ``lives``
  and ``opponent_lives``, ``points_won`` and ``points_lost`` (this episode's, over all its
  games), ``games`` (the games finished in this episode: 0 or 1, more with ``ending =
  "time"``). No key is one that gymnasium's wrappers or stable-baselines3 reserve.
- Rendering: ``rgb_array`` (drawn with the package's pixel renderer, no display needed) and
  ``human`` (the same frames in a pygame window).
- Pickling: the environment pickles whole in the middle of an episode (Python and numpy
  state only, its generator included), and says so with ``metadata["picklable"]``: an RL
  checkpoint keeps its episodes in play, so that a resumed run continues them exactly.
- Versions: v0. (Before the serve pairing existed, ``SlimeVolleySymmetric-v0`` paired
  episodes only, and an episode cut by the time limit was not recorded for its pair. The
  ``reward`` and ``ending`` options and the ``evaluation`` reset option came later; their
  defaults are the game as it was. ``info["episode_index"]`` was ``info["episode"]``, the
  key stable-baselines3 and gymnasium's ``RecordEpisodeStatistics`` reserve for a finished
  episode's statistics: SB3 read the index as statistics and failed.)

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

PAIRINGS = ("serves", "episodes")
REWARDS = ("game", "survival")
ENDINGS = ("lives", "time")
SURVIVAL_BONUS = 0.01  # per step, slimevolleygym's survival_bonus
Launch = tuple[float, float]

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


def mirror(launch: Launch) -> Launch:
    return (-launch[0], launch[1])


class _Launcher:
    """Stands in for the game's random generator: draws, records and mirrors launches.

    The game asks for ``uniform(-20, 20)`` then ``uniform(10, 25)`` at every launch. A
    launch that mirrors another draws nothing from the generator.
    """

    def __init__(self) -> None:
        self.rng: np.random.Generator | None = None
        self.launches: list[Launch] = []
        self._template: list[Launch] = []
        self._pair_serves = False
        self._pending: Launch | None = None

    def start_episode(
        self, rng: np.random.Generator, *, pair_serves: bool, template: list[Launch]
    ) -> None:
        """Launches of the next episode: serve pairs within it, or mirrors of ``template``."""
        self.rng, self._pair_serves, self._template = rng, pair_serves, template
        self.launches, self._pending = [], None

    def _next_launch(self, low: float, high: float) -> Launch:
        k = len(self.launches)
        if self._pair_serves and k % 2 == 1:
            return mirror(self.launches[k - 1])
        if k < len(self._template):
            return mirror(self._template[k])
        assert self.rng is not None
        vx = float(self.rng.uniform(low=low, high=high))
        return vx, float(self.rng.uniform(low=10.0, high=25.0))

    def uniform(self, low: float, high: float) -> float:
        if self.rng is None:  # the game's construction: a placeholder never played
            return 0.5 * (low + high)
        if self._pending is None:  # the horizontal speed: the game asks for it first
            self._pending = self._next_launch(low, high)
            return self._pending[0]
        launch, self._pending = self._pending, None
        self.launches.append(launch)
        return launch[1]


class SlimeVolleyEnv(gym.Env):
    metadata = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": 50,
        "button_actions": True,
        "picklable": True,
    }

    def __init__(
        self,
        render_mode: str | None = None,
        symmetric: bool = False,
        pairing: str = "serves",
        reward: str = "game",
        ending: str = "lives",
    ) -> None:
        if render_mode not in (None, "human", "rgb_array"):
            raise ValueError(
                f"render_mode must be None, 'human' or 'rgb_array', got {render_mode!r}"
            )
        for name, value, valid in (
            ("pairing", pairing, PAIRINGS),
            ("reward", reward, REWARDS),
            ("ending", ending, ENDINGS),
        ):
            if value not in valid:
                raise ValueError(f"{name} must be one of {', '.join(valid)}, got {value!r}")
        sv = load_slimevolley()  # a module: not kept on the environment, which pickles
        self.render_mode = render_mode
        self.symmetric = symmetric
        self.pairing = pairing
        self.reward_mode, self.ending = reward, ending
        # What the episode in play counts (the standard game when it is an evaluation).
        self._bonus, self._play_on = 0.0, False
        self._won = self._lost = self._games = 0
        self._game_env = sv.SlimeVolleyEnv()
        self._game_env.t_limit = 1 << 62  # gymnasium's TimeLimit truncates (3000 steps)
        self._launcher = _Launcher()
        self._game_env.game = sv.Game(np_random=self._launcher)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        high = np.full(12, np.finfo(np.float32).max, dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self._episode = -1
        self._window = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        # The episode that ends here, however it ended, is the one an odd episode mirrors.
        previous = self._launcher.launches
        self._episode = 0 if seed is not None or self._episode < 0 else self._episode + 1
        mirror_previous = self.symmetric and self.pairing == "episodes" and self._episode % 2 == 1
        self._launcher.start_episode(
            self.np_random,
            pair_serves=self.symmetric and self.pairing == "serves",
            template=list(previous) if mirror_previous else [],
        )
        standard = bool(options and options.get("evaluation"))
        self._bonus = SURVIVAL_BONUS if self.reward_mode == "survival" and not standard else 0.0
        self._play_on = self.ending == "time" and not standard
        self._won = self._lost = self._games = 0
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
        self._won += reward > 0
        self._lost += reward < 0
        terminated = game.agent_left.life <= 0 or game.agent_right.life <= 0
        if terminated:
            self._games += 1
            if self._play_on:  # a new game in the same episode; observations hold no lives
                game.agent_left.life = game.agent_right.life = load_slimevolley().MAXLIVES
                terminated = False
        if self.render_mode == "human":
            self._show()
        return (
            np.asarray(obs, dtype=np.float32),
            float(reward) + self._bonus,
            bool(terminated),
            False,
            self._info(),
        )

    def _info(self) -> dict[str, Any]:
        game = self._game_env.game
        return {
            "launches": list(self._launcher.launches),
            "episode_index": self._episode,
            "lives": game.agent_right.life,
            "opponent_lives": game.agent_left.life,
            "points_won": self._won,
            "points_lost": self._lost,
            "games": self._games,
        }

    def _frame(self) -> np.ndarray:
        sv = load_slimevolley()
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
