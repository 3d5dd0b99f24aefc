"""``envSwingupCustom`` and ``envSwingup``: evorobotpy2's cart-pole swing-up (its
``bin/envSwingupCustom.py`` and ``bin/envSwingup.py``, the same environment, itself adapted
from estool's ``cartpole_swingup``; read for the facts, written here from them).

- **Physics**: a 0.5 kg cart on a track, a 0.5 kg pole of length 0.6 m hinged on it, gravity
  9.82 m/s², cart friction 0.1; the action, clipped to [−1, 1], pushes the cart with up to
  10 N. Euler steps of 0.01 s: the position and the angle move with the old velocities,
  then the velocities with the accelerations.
- **Observation** (``Box(5,)``, float32): the cart's position and velocity, cos θ and sin θ
  of the pole's angle (θ = 0 upright), its angular velocity.
- **Action** (``Box(-1, 1, (1,))``, float32).
- **Reward**: ``(cos θ + 1)/2 · cos(x / 2.4 · π/2)``: 1 with the pole up over the track's
  centre, falling to 0 hanging down or at the track's ends.
- **Episode end**: ``terminated`` when the cart leaves ±2.4 m; truncated after 1,000 steps
  (evorobotpy2 counted them in the environment; gymnasium's ``TimeLimit`` does it here).
- **Reset**: the state drawn from normal distributions of standard deviation 0.2 around
  (0, 0, π, 0), the pole hanging down, from the environment's own ``np_random``
  (``reset(seed=)``; evorobotpy2 drew from numpy's global generator, which its seeding did
  not reach).

Versions: evorobotpy2's two ids, one environment.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

GRAVITY, CART_MASS, POLE_MASS, POLE_LENGTH = 9.82, 0.5, 0.5, 0.6
FORCE, DT, FRICTION, X_LIMIT = 10.0, 0.01, 0.1, 2.4


class SwingupEnv(gym.Env):
    """evorobotpy2's cart-pole swing-up (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, render_mode: str | None = None, width: int = 480, height: int = 240):
        high = np.full(5, np.finfo(np.float32).max, dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.render_mode, self.width, self.height = render_mode, width, height
        self.state = (0.0, 0.0, math.pi, 0.0)

    def _obs(self) -> np.ndarray:
        x, x_dot, theta, theta_dot = self.state
        return np.array([x, x_dot, math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        drawn = self.np_random.normal(loc=[0.0, 0.0, math.pi, 0.0], scale=[0.2, 0.2, 0.2, 0.2])
        self.state = tuple(float(v) for v in drawn)
        return self._obs(), {}

    def step(self, action):
        # in single precision, as evorobotpy2 scaled its float32 action in place
        force = float(
            np.clip(np.asarray(action, dtype=np.float32).reshape(-1)[0], -1, 1) * np.float32(FORCE)
        )
        x, x_dot, theta, theta_dot = self.state
        s, c = math.sin(theta), math.cos(theta)
        total, mpl = POLE_MASS + CART_MASS, POLE_MASS * POLE_LENGTH
        x_acc = (
            -2 * mpl * theta_dot**2 * s
            + 3 * POLE_MASS * GRAVITY * s * c
            + 4 * force
            - 4 * FRICTION * x_dot
        ) / (4 * total - 3 * POLE_MASS * c**2)
        theta_acc = (
            -3 * mpl * theta_dot**2 * s * c
            + 6 * total * GRAVITY * s
            + 6 * (force - FRICTION * x_dot) * c
        ) / (4 * POLE_LENGTH * total - 3 * mpl * c**2)
        x, theta = x + x_dot * DT, theta + theta_dot * DT
        x_dot, theta_dot = x_dot + x_acc * DT, theta_dot + theta_acc * DT
        self.state = (x, x_dot, theta, theta_dot)
        terminated = x < -X_LIMIT or x > X_LIMIT
        reward = (math.cos(theta) + 1.0) / 2.0 * math.cos(x / X_LIMIT * (math.pi / 2.0))
        return self._obs(), float(reward), terminated, False, {"distance": x}

    def render(self):
        from .er.draw import double_pole

        x, _, theta, _ = self.state
        # one pole of length 0.6 m, drawn as the double pole's first (half-length 0.3)
        return double_pole(
            (x, 0.0, theta, 0.0, 0.0, 0.0), (POLE_LENGTH / 2, 0.0), self.width, self.height
        )
