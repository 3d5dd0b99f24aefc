"""``ErDpole``: evorobotpy2's double-pole balancing on a cart (its ``lib/dpole.cpp``, read
for the facts; written here from them).

- **Physics**: a cart of 1 kg on a 4.8 m track carries two hinged poles, of half-lengths
  0.5 m and 0.25 m and masses 0.1 kg and 0.05 kg (hinge friction 2·10⁻⁶, gravity −9.8
  m/s²); the action, in [−1, 1], is a force of ±10 N. Each step integrates 0.02 s: two
  4th-order Runge-Kutta steps of 0.01 s of the equations of Wieland (1991).
- **Observation** (``Box(3,)``, float32): the cart's position / 4.8 and the two poles'
  angles / 0.52 rad. No velocities: the network must estimate them (a recurrent one).
- **Action** (``Box(-1, 1, (1,))``, float32): the force's share; used as given (evorobotpy2
  does not clip it).
- **Reward**: 1 for every step after which the cart is within ±2.4 m and both poles within
  ±36° (0.628329 rad), 0 for the step that leaves them; that step ends the episode
  (``terminated``). No time limit of its own: evorobotpy2's ``maxsteps`` ends an episode
  (1,000 in its ``ErDpole.ini``).
- **Reset**: the six state variables drawn uniformly from ±(1.944 m, 1.215 m/s,
  0.10472 rad, 0.135088 rad/s) (the poles alike), from the environment's ``taus2``
  generator (:mod:`xenvs.er.taus2`, as evorobotpy2's GSL one): ``reset(seed=S)`` seeds it
  (evorobotpy2's ``env.seed(S)``), ``reset()`` continues its stream.
- **Conformance**: ``tests/data/er/ErDpole_seed1.npz``, episodes of evorobotpy2's compiled
  module, are reproduced to 1e-5.

Versions: the only one, evorobotpy2's (id ``ErDpole``, as its ini files name it).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from ._core import DpoleCore
from .core_env import CoreEnv

LENGTH_1, LENGTH_2 = 0.5, 0.25  # the poles' half-lengths (the physics: _core.DpoleCore)


class ErDpole(CoreEnv):
    """evorobotpy2's double pole (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "picklable": True}

    def __init__(self, render_mode: str | None = None, width: int = 480, height: int = 240) -> None:
        self.width, self.height = width, height
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.render_mode = render_mode
        self.core = DpoleCore()

    @property
    def state(self) -> list[float]:
        return self.core.state

    def render(self):
        from .draw import double_pole

        return double_pole(self.state, (LENGTH_1, LENGTH_2), self.width, self.height)
