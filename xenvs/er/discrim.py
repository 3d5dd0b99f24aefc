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

import math

import gymnasium as gym
import numpy as np

from . import world
from .taus2 import Taus2

WORLD = 400.0
NOISE = 0.03


class ErDiscrim(gym.Env):
    """evorobotpy2's discrimination task (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10, "picklable": True}

    def __init__(self, render_mode: str | None = None, width: int = 400, height: int = 400) -> None:
        self.width, self.height = width, height
        self._sensors = np.zeros(8)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (8,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.render_mode = render_mode
        self.rng = Taus2(0)
        self.objects = [
            world.EnvObject(world.SCYLINDER, WORLD / 2, WORLD / 2, r=12.5),
            *world.walls(WORLD, WORLD),
        ]
        self.robot = world.Robot(0)
        world.table("khepera-wall")  # a missing table is an error when the world is made

    def _obs(self) -> np.ndarray:
        sensors = world.infrared(self.robot, self.objects, [])
        self._sensors = sensors
        return np.array([float(s) + self.rng.gaussian(NOISE) for s in sensors], dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.rng.set(seed)
        cyl, ro, rng = self.objects[0], self.robot, self.rng
        cyl.x = rng.flat(100.0, WORLD - 100.0)
        cyl.y = rng.flat(100.0, WORLD / 2.0)
        ro.dir = rng.flat(0.0, world.PI2)
        ro.x = WORLD * 0.5 + rng.flat(-50, 50)
        ro.y = WORLD * 0.8 + rng.flat(-50, 50)
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(-1)
        done = world.move(self.robot, a, self.objects, []) != 0
        obs = self._obs()
        reward = 0.0
        if not done:
            cyl, ro = self.objects[0], self.robot
            dist = math.sqrt((cyl.x - ro.x) ** 2 + (cyl.y - ro.y) ** 2)
            reward = 1.0 if dist < ro.radius + cyl.r + 60 else 0.0
        return obs, reward, done, False, {}

    def render(self):
        from .draw import arena

        wall = world.table("khepera-wall")
        reach = wall.start + wall.ndistances * wall.step
        return arena(
            WORLD,
            WORLD,
            [self.robot],
            self.objects,
            [self._sensors],
            reach,
            self.width,
            self.height,
        )
