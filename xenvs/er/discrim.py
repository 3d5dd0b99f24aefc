"""``ErDiscrim``: evorobotpy2's wall/cylinder discrimination (its ``lib/discrim.cpp``, read
for the facts; written here from them, on :mod:`xenvs.er.world`).

- **World**: a 400 × 400 mm arena walled on its four sides, a cylinder of radius 12.5 mm
  and one Khepera robot (radius 27.5 mm, wheels 53 mm apart, at most 144 mm/s).
- **Observation** (``Box(8,)``, float32): the eight sampled infrared sensors (in [0, 1]),
  each plus gaussian noise of standard deviation 0.03.
- **Action** (``Box(-1, 1, (2,))``, float32): the left and right wheels' speeds as shares
  of the maximum, used as given (a step is 0.1 s).
- **Reward**: 1 for a step that ends with the robot's centre within 100 mm of the
  cylinder's (its radius + the cylinder's + 60 mm), 0 otherwise; a step that collides
  (with a wall or the cylinder: the robot is put back) gives 0 and ends the episode
  (``terminated``). No time limit of its own (evorobotpy2's ``maxsteps``: 500 in its
  ``ErDiscrim.ini``).
- **Reset**: the cylinder anywhere in x ∈ [100, 300], y ∈ [100, 200]; the robot at (200,
  320) ± 50 mm in each axis, any heading; drawn from the environment's ``taus2`` generator
  (:mod:`xenvs.er.taus2`), in that order, then the first observation's noise:
  ``reset(seed=S)`` seeds it (evorobotpy2's ``env.seed(S)``), ``reset()`` continues it.
- **Data**: evorobotpy2's Khepera tables (``khepera-wall``, ``-cylinder``, ``-scylinder``;
  :mod:`xenvs.er.world`).
- **Conformance**: ``tests/data/er/ErDiscrim_seed1.npz`` (episodes of evorobotpy2's
  compiled module), to 1e-5.

Versions: the only one, evorobotpy2's (id ``ErDiscrim``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from . import world
from ._core import DiscrimCore
from .core_env import CoreEnv

WORLD = 400.0


class ErDiscrim(CoreEnv):
    """evorobotpy2's discrimination task (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10, "picklable": True}

    def __init__(self, render_mode: str | None = None, width: int = 400, height: int = 400) -> None:
        self.width, self.height = width, height
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (8,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.render_mode = render_mode
        objects = [
            world.EnvObject(world.SCYLINDER, WORLD / 2, WORLD / 2, r=12.5),
            *world.walls(WORLD, WORLD),
        ]
        self.core = DiscrimCore(
            WORLD, WORLD, objects, [world.Robot(0)], world.tables(world.KHEPERA)
        )

    def render(self):
        from .draw import arena

        wall = world.table("khepera-wall")
        reach = wall.start + wall.ndistances * wall.step
        core = self.core
        return arena(
            WORLD,
            WORLD,
            core.get_robots(),
            core.get_objects(),
            [core.last_sensors()],
            reach,
            self.width,
            self.height,
        )
