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

from typing import ClassVar

from ._core import StaybehindCore
from .pair import MarxbotPair


class ErStaybehind(MarxbotPair):
    """evorobotpy2's stay-behind game (the module docstring is its specification)."""

    core_class: ClassVar[type] = StaybehindCore
    observation_size: ClassVar[int] = 64
    speeds: ClassVar[tuple[float, float]] = (500.0, 500.0)
    wheels: ClassVar[int] = 2  # a speed and a turn, the slower wheel at least half the faster
