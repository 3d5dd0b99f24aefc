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

from typing import ClassVar

from ._core import PredpreyCore
from .pair import MarxbotPair


class ErPredprey(MarxbotPair):
    """evorobotpy2's predator and prey (the module docstring is its specification)."""

    core_class: ClassVar[type] = PredpreyCore
    observation_size: ClassVar[int] = 48
    speeds: ClassVar[tuple[float, float]] = (500.0 * 0.80, 500.0)  # the predator is 20% slower
    wheels: ClassVar[int] = 0  # each wheel's speed
