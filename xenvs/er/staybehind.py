"""``ErStaybehind``: evorobotpy2's stay-behind game (its ``lib/staybehind.cpp``, read for
the facts; written here from them, on :mod:`xenvs.er.world`).

- **World**: a 3 × 3 m walled arena, its floor darker from the centre outwards; two
  marXbots (radius 85 mm, at most 500 mm/s) start at (1000, 1500) facing +x (robot 0) and
  (2000, 1500) facing −x (robot 1).
- **Observation** (``Box(64,)``, float32): per robot, one after the other, 32 values: its 8
  sampled infrared sensors (marXbot tables; the other robot counts as a cylinder), its
  camera's 8 sectors and the angular size of the other robot's blob
  (:func:`xenvs.er.world.camera`), then the *other* robot's 8 camera sectors (how it sees
  this one), its 5 ground sensors (:func:`xenvs.er.world.ground_gradient`), the time
  (steps so far / ``steps``) and a constant 1.
- **Action** (``Box(-1, 1, (4,))``, float32): per robot, a speed (first value: from 0 at −1
  to the maximum at 1) and a turn (second value: −1 full left, 1 full right), the slower
  wheel at least half the faster (evorobotpy2's ``motorwheelstype = 2``, which its code
  names and never implements: there the robots never move; this reading follows its own
  comment). A step is 0.1 s.
- **Blocking**: every step, a free robot is blocked with probability 1% and a blocked one
  freed with probability 5% (drawn from the environment's ``taus2`` generator,
  :mod:`xenvs.er.taus2`, robot by robot, as evorobotpy2 draws them); a blocked robot does
  not move.
- **Reward** (robot 0's; robot 1's is its opposite in a coevolution): 0.01 for a step after
  which robot 0 is behind robot 1: they face the same way (headings within 45°), robot 0
  has robot 1 within 45° of its front, at between 340 and 600 mm; as in evorobotpy2, the
  angle and the distance are those the cameras saw before the step. A robot that hits a
  wall or the other robot stays where it was, and the episode ends (``terminated``), with
  0.
- **Time**: the time sensor counts to ``steps`` (default 1000; this project passes the
  ini's ``maxsteps``: evorobotpy2 read it from a file named ``ErPredprey.ini`` in the current
  folder). No time limit of its own.
- **Seeding**: ``reset(seed=S)`` seeds the generator (evorobotpy2's ``env.seed(S)``),
  ``reset()`` continues it; the starting poses are fixed.
- **Conformance**: ``tests/data/er/ErStaybehind_seed1.npz`` (evorobotpy2's compiled module,
  whose robots did not move): reproduced to 1e-5 with every speed at 0 (first values −1),
  the one difference being the motion that evorobotpy2 lacked.

Versions: the only one, evorobotpy2's id ``ErStaybehind``, with the motion fixed.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from . import world
from .taus2 import Taus2

WORLD = 3000.0
NEAR, FAR = 4 * 85.0, 600.0
START = ((WORLD / 3.0, 0.0), (WORLD / 3.0 * 2.0, math.pi))  # (x, heading) of each robot


class ErStaybehind(gym.Env):
    """evorobotpy2's stay-behind game (the module docstring is its specification)."""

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
        self.width, self.height = width, height
        if int(steps) < 1:
            raise ValueError(f"steps must be >= 1 (the time sensor's horizon), got {steps}")
        self.steps_max = int(steps)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (64,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.render_mode = render_mode
        self.rng = Taus2(0)
        self.objects = world.walls(WORLD, WORLD)
        self.robots = [world.Robot(r, world.MARXBOT, max_speed=500.0, wheels=2) for r in range(2)]
        self.blocked = [False, False]
        self.step_count = 0
        self.seen = (0.0, 0.0, 0.0)  # robot 0's and 1's angle to the other, their distance
        world.table("marxbot-wall")

    def _obs(self) -> np.ndarray:
        views = [world.camera(ro, self.robots) for ro in self.robots]
        self.seen = (views[0][2], views[1][2], views[1][3])
        out = []
        for r, ro in enumerate(self.robots):
            sectors, blob, _, _ = views[r]
            out += [
                world.infrared(ro, self.objects, self.robots),
                sectors,
                [blob],
                views[1 - r][0],
                world.ground_gradient(ro, WORLD, WORLD),
                [self.step_count / self.steps_max, 1.0],
            ]
        return np.concatenate([np.asarray(x, dtype=np.float64) for x in out]).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.rng.set(seed)
        self.blocked = [False, False]
        self.step_count = 0
        for ro, (x, d) in zip(self.robots, START, strict=True):
            ro.x, ro.y, ro.dir = x, WORLD / 2.0, d
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(-1)
        self.step_count += 1
        done = False
        for r, ro in enumerate(self.robots):
            if not self.blocked[r] and self.rng.flat(0.0, 1.0) < 0.01:
                self.blocked[r] = True
            if self.blocked[r] and self.rng.flat(0.0, 1.0) < 0.05:
                self.blocked[r] = False
            if self.blocked[r]:
                continue
            if world.move(ro, a[2 * r : 2 * r + 2], self.objects, self.robots):
                done = True
        first, second = self.robots
        offset = first.dir - second.dir
        if offset < 0:
            offset += 2.0 * math.pi
        angle0, _, dist = self.seen
        quarter = math.pi / 4.0
        behind = (
            not done
            and NEAR < dist < FAR
            and (offset < quarter or offset > 2.0 * math.pi - quarter)
            and (angle0 < quarter or angle0 > 2.0 * math.pi - quarter)
        )
        return self._obs(), 0.01 if behind else 0.0, done, False, {}

    def render(self):
        from .draw import arena

        wall = world.table("marxbot-wall")
        reach = wall.start + wall.ndistances * wall.step
        sensors = [world.infrared(ro, self.objects, self.robots) for ro in self.robots]
        cameras = [world.camera(ro, self.robots)[0] for ro in self.robots]
        return arena(
            WORLD,
            WORLD,
            self.robots,
            self.objects,
            sensors,
            reach,
            self.width,
            self.height,
            gradient=True,
            camera_sectors=cameras,
        )
