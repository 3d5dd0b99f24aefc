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

WORLD = 3000.0
SPEEDS = (500.0 * 0.80, 500.0)  # the predator is 20% slower
START = ((WORLD / 3.0, 0.0), (WORLD / 3.0 * 2.0, np.pi))  # (x, heading) of each robot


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
        self.width, self.height = width, height
        if int(steps) < 1:
            raise ValueError(f"steps must be >= 1 (the time sensor's horizon), got {steps}")
        self.steps_max = int(steps)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (48,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.render_mode = render_mode
        self.objects = world.walls(WORLD, WORLD)
        self.robots = [
            world.Robot(r, world.MARXBOT, max_speed=SPEEDS[r], wheels=0) for r in range(2)
        ]
        self.step_count = 0
        world.table("marxbot-wall")

    def _obs(self) -> np.ndarray:
        out = []
        for ro in self.robots:
            sectors, blob, _, _ = world.camera(ro, self.robots)
            out += [
                world.infrared(ro, self.objects, self.robots),
                sectors,
                [blob],
                world.ground_gradient(ro, WORLD, WORLD),
                [self.step_count / self.steps_max, 1.0],
            ]
        return np.concatenate([np.asarray(x, dtype=np.float64) for x in out]).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.step_count = 0
        for ro, (x, d) in zip(self.robots, START, strict=True):
            ro.x, ro.y, ro.dir = x, WORLD / 2.0, d
        return self._obs(), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(-1)
        self.step_count += 1
        reward, caught = 0.0, False
        for r, ro in enumerate(self.robots):
            if world.move(ro, a[2 * r : 2 * r + 2], self.objects, self.robots) > 0:
                caught = True
                reward = 1.0 - self.step_count / self.steps_max
        return self._obs(), reward, caught, False, {}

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
