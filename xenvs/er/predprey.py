"""``ErPredprey``: evorobotpy2's predator and prey (its ``lib/predprey.cpp``, read for the
facts; written here from them, on :mod:`xenvs.er.world`).

- **World**: a 3 × 3 m walled arena, its floor darker from the centre outwards; two
  marXbots (radius 85 mm, wheels 104 mm apart): the predator (robot 0, at most 400 mm/s)
  starts at (1000, 1500) facing +x, the prey (robot 1, at most 500 mm/s) at (2000, 1500)
  facing −x. Nothing is random.
- **Observation** (``Box(48,)``, float32): per robot, one after the other, 24 values: its
  8 sampled infrared sensors (marXbot tables; the other robot counts as a cylinder), its
  camera's 8 sectors and the angular size of the other robot's blob
  (:func:`xenvs.er.world.camera`), its 5 ground sensors
  (:func:`xenvs.er.world.ground_gradient`), the time (steps so far / ``steps``) and a
  constant 1.
- **Action** (``Box(-1, 1, (4,))``, float32): per robot, its left and right wheels' speeds
  as shares of its maximum (a step is 0.1 s); a robot that would hit a wall stays where
  it was.
- **Reward** (the predator's; the prey's is its opposite, which a coevolution gives it):
  when the robots touch (the episode ends, ``terminated``), ``1 − steps / steps_max``: the
  sooner the capture, the higher; 0 for every other step.
- **Time**: the time sensor counts to ``steps`` (default 1000; evorobotpy2's ini sets it
  with ``maxsteps``, which this project passes in: evorobotpy2 read it from a file named
  ``ErPredprey.ini`` in the current folder, whatever ini it ran). No time limit of its
  own (evorobotpy2's ``maxsteps``).
- **Conformance**: ``tests/data/er/ErPredprey_seed1.npz`` (evorobotpy2's compiled module,
  its time sensor at 2000 steps), to 1e-5.

Versions: the only one, evorobotpy2's (id ``ErPredprey``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from . import world
from ._core import PredpreyCore

WORLD = 3000.0
SPEEDS = (500.0 * 0.80, 500.0)  # the predator is 20% slower
WHEELS = 0  # each wheel's speed


class ErPredprey(gym.Env):
    """evorobotpy2's predator and prey (the module docstring is its specification)."""

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "picklable": True,
        "episode_steps_kwarg": "steps",
        "nrobots": 2,
    }

    def __init__(
        self,
        steps: int = 1000,
        render_mode: str | None = None,
        width: int = 400,
        height: int = 400,
    ) -> None:
        if int(steps) < 1:
            raise ValueError(f"steps must be >= 1 (the time sensor's horizon), got {steps}")
        self.width, self.height = width, height
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (48,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.render_mode = render_mode
        robots = [
            world.Robot(r, world.MARXBOT, max_speed=SPEEDS[r], wheels=WHEELS) for r in range(2)
        ]
        self.core = PredpreyCore(
            WORLD, WORLD, world.walls(WORLD, WORLD), robots, world.tables(world.MARXBOT), int(steps)
        )

    @property
    def steps_max(self) -> int:
        return self.core.steps_max

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        return self.core.reset(seed), {}

    def step(self, action):
        obs, reward, terminated = self.core.step(action)
        return obs, reward, terminated, False, {}

    def render(self):
        from .draw import arena

        wall = world.table("marxbot-wall")
        core = self.core
        return arena(
            WORLD,
            WORLD,
            core.get_robots(),
            core.get_objects(),
            [core.infrared(r) for r in range(2)],
            wall.start + wall.ndistances * wall.step,
            self.width,
            self.height,
            gradient=True,
            camera_sectors=[core.camera(r)[0] for r in range(2)],
        )
