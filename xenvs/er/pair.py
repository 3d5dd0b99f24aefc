"""Two marXbots in a 3 × 3 m walled arena: the part of ``ErPredprey`` and ``ErStaybehind``
that is one and the same (evorobotpy2 wrote it twice, in ``lib/predprey.cpp`` and
``lib/staybehind.cpp``).

Invariants:

- a subclass names only what differs between the two games: its compiled core
  (``core_class``), its observation's length, the two robots' top speeds and the wheel
  mode; its module docstring is its specification;
- both robots start at (1000, 1500) facing +x and (2000, 1500) facing −x, set by the core;
  ``steps`` is the time sensor's horizon (evorobotpy2's ``maxsteps``, passed in by this
  project), at least 1;
- seeding and the episode's end are :class:`xenvs.er.core_env.CoreEnv`'s.
"""

from __future__ import annotations

from typing import ClassVar

import gymnasium as gym
import numpy as np

from . import world
from .core_env import CoreEnv

WORLD = 3000.0  # the arena's side, mm


class MarxbotPair(CoreEnv):
    """Two marXbots in a walled arena with a gradient floor (subclasses set the class
    attributes below)."""

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "picklable": True,
        "episode_steps_kwarg": "steps",
        "nrobots": 2,
    }
    core_class: ClassVar[type]
    observation_size: ClassVar[int]
    speeds: ClassVar[tuple[float, float]]  # mm/s, robot 0 then robot 1
    wheels: ClassVar[int]  # world.Robot's wheel mode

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
        self.observation_space = gym.spaces.Box(
            -np.inf, np.inf, (self.observation_size,), np.float32
        )
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.render_mode = render_mode
        robots = [
            world.Robot(r, world.MARXBOT, max_speed=self.speeds[r], wheels=self.wheels)
            for r in range(2)
        ]
        self.core = self.core_class(
            WORLD, WORLD, world.walls(WORLD, WORLD), robots, world.tables(world.MARXBOT), int(steps)
        )

    @property
    def steps_max(self) -> int:
        return self.core.steps_max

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
