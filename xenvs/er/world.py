"""The robot world of evorobotpy2's C++ environments (its ``lib/robot-env.cpp``, read for
the facts): a rectangular arena of walls and cylinders, wheeled robots (Khepera, e-puck,
marXbot) moving by differential drive, and their sensors, which read evorobotpy2's
*sampled* tables: infrared (and light) readings recorded from real robots at 180 angles
and a range of distances from a wall, a cylinder or a light. This module holds the world's
description (objects, robots, tables); its arithmetic (motion, collisions, sensors) is
compiled, in :mod:`xenvs.er._core`.

Invariants the environments rely on:

- **Units**: millimetres, radians, 0.1 s per step. Angles are measured as evorobotpy2 does
  (``angv``: the direction from the robot to the object, shifted by π; relative angles in
  [0, 2π)).
- **Motion**: the first two outputs in [−1, 1] set the wheels to ``output × maxSpeed ×
  0.1`` mm per step (``Robot.wheels`` 0; 1 and 2 read a speed and a turn); a robot that
  overlaps a wall, a cylinder or another robot after a step is put back where it was (its
  direction too), and the step reports the collision (0, ``-(object + 1)``, or ``robot +
  1``).
- **Camera** (marXbots): eight sectors of 45°, sector ``s`` centred at ``22.5° + 45°·s`` of
  the other robot's relative angle (evorobotpy2's ``mangrelr(angv(...))``, sectors 0 and 7
  wrapping around 0), each ``1 − |offset| / 45°`` when the other robot's centre is within
  45° of its centre, and the angular size of its blob, ``2·(π/2 − atan(distance /
  radius))``.
- **Ground** (marXbots): four sensors 5° either side of the front and the back, at 0.9 of
  the radius, on a floor whose shade is the distance to the centre over the half-diagonal;
  their mean last, after each one's ``0.5 + 10 × (shade − mean)``.
- **Sensors**: eight infrared values in [0, 1], the sum (in single precision, as the
  tables are stored) of every nearby object's sampled pattern at the rounded angle and
  distance, capped at 1; other robots count as cylinders.
- **Tables**: :func:`samples` reads them once per process from :data:`SAMPLES_DIR` (or the
  folder named by ``EVOROBOTPY2_SAMPLES``); a missing table is a clear error naming where
  it looked.

Rounding follows C's ``round`` (halves away from zero), not Python's.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cache

import numpy as np

PI2 = 2.0 * math.pi
UPDATE = 0.1  # seconds per step
SAMPLES_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "samples")
SAMPLES_ENV = "EVOROBOTPY2_SAMPLES"

# robot kind -> (radius, axle length, maximum wheel speed in mm/s)
KHEPERA, EPUCK, MARXBOT = "khepera", "epuck", "marxbot"
BODIES = {KHEPERA: (27.5, 53.0, 144.0), EPUCK: (35.0, 55.0, 200.0), MARXBOT: (85.0, 104.0, 360.0)}

WALL, CYLINDER, SCYLINDER, LIGHTBULB, RTARGET, STARGET = range(6)


@dataclass(frozen=True)
class Table:
    """One sampled table: ``data[distance, angle, sensor]`` (float32), the first distance
    ``start`` mm and the step between distances ``step`` mm."""

    data: np.ndarray
    start: int
    step: int

    @property
    def ndistances(self) -> int:
        return self.data.shape[0]


def samples_dir() -> str:
    return os.environ.get(SAMPLES_ENV) or SAMPLES_DIR


@cache
def _load(path: str) -> Table:
    with open(path) as fh:
        words = fh.read().split()
    nsensors, nangles, ndist, start, step = (int(w) for w in words[:5])
    values, pos = [], 5
    for d in range(ndist):
        if words[pos] != "TURN":
            raise ValueError(f"{path}: expected TURN before distance {d}, found {words[pos]!r}")
        pos += 2
        values.extend(words[pos : pos + nangles * nsensors])
        pos += nangles * nsensors
    if pos >= len(words) or words[pos] != "END":
        raise ValueError(f"{path}: the number of samples is inconsistent (no END after them)")
    data = np.array(values, dtype=np.float32).reshape(ndist, nangles, nsensors)
    return Table(data, start, step)


def table(name: str) -> Table:
    """The sampled table ``name`` (``khepera-wall``, ...), loaded once per process."""
    folder = samples_dir()
    path = os.path.join(folder, f"{name}.sample")
    if not os.path.isfile(path):
        raise FileNotFoundError(
            f"{path}: evorobotpy2's sampled sensor table {name}.sample is missing (looked for "
            f"in {folder}; the package ships them in {SAMPLES_DIR}, and {SAMPLES_ENV} may name "
            "another folder, e.g. an evorobotpy2 checkout's bin/)"
        )
    return _load(os.path.abspath(path))


@dataclass
class EnvObject:
    kind: int
    x: float
    y: float
    x2: float = 0.0
    y2: float = 0.0
    r: float = 0.0
    color: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class Robot:
    """A robot: its body (``kind``: radius, axle, top speed, which an environment may
    change), pose and last wheel speeds. ``wheels``: how the first two outputs drive the
    wheels (0 each wheel's speed; 1 a speed and a turn, the slower wheel down to minus the
    faster; 2 a speed and a turn, the slower wheel at least half the faster)."""

    idn: int
    kind: str = KHEPERA
    x: float = 100.0
    y: float = 100.0
    dir: float = 0.0
    left: float = 0.0
    right: float = 0.0
    dx: float = 0.0
    dy: float = 0.0
    wheels: int = 0
    max_speed: float = 0.0

    def __post_init__(self) -> None:
        self.max_speed = self.max_speed or BODIES[self.kind][2]

    @property
    def radius(self) -> float:
        return BODIES[self.kind][0]

    @property
    def axle(self) -> float:
        return BODIES[self.kind][1]


def body_of(radius: float) -> str:
    """The robot kind of a body radius (the compiled core keeps the radius only)."""
    return next(kind for kind, body in BODIES.items() if body[0] == radius)


def tables(kind: str):
    """The compiled core's tables of robot ``kind`` (wall, cylinder, small cylinder)."""
    from ._core import Tables

    return Tables(table(f"{kind}-wall"), table(f"{kind}-cylinder"), table(f"{kind}-scylinder"))


def walls(worldx: float, worldy: float) -> list[EnvObject]:
    """The four walls around a ``worldx × worldy`` arena, in evorobotpy2's order."""
    return [
        EnvObject(WALL, 0.0, 0.0, worldx, 0.0),
        EnvObject(WALL, 0.0, 0.0, 0.0, worldy),
        EnvObject(WALL, worldx, 0.0, worldx, worldy),
        EnvObject(WALL, 0.0, worldy, worldx, worldy),
    ]
