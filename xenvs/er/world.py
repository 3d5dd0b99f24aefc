"""The robot world of evorobotpy2's C++ environments (its ``lib/robot-env.cpp``, read for
the facts): a rectangular arena of walls and cylinders, wheeled robots (Khepera, e-puck,
marXbot) moving by differential drive, and their sensors, which read evorobotpy2's
*sampled* tables: infrared (and light) readings recorded from real robots at 180 angles
and a range of distances from a wall, a cylinder or a light.

Invariants the environments rely on:

- **Units**: millimetres, radians, 0.1 s per step. Angles are measured as evorobotpy2 does
  (``angv``: the direction from the robot to the object, shifted by π; relative angles in
  [0, 2π)).
- **Motion**: the first two outputs in [−1, 1] set the wheels to ``output × maxSpeed ×
  0.1`` mm per step; a robot that overlaps a wall, a cylinder or another robot after a
  step is put back where it was (its direction too), and the step reports the collision
  (:func:`move`'s return: 0, ``-(object + 1)``, or ``robot + 1``).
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


def c_round(x: float) -> int:
    """C's round(): halves away from zero."""
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def angv(x1: float, y1: float, x2: float, y2: float) -> float:
    return math.atan2(y2 - y1, x2 - x1) + math.pi


def mangrelr(absolute: float, orient: float) -> float:
    relative = absolute - orient
    if relative < 0.0:
        relative += PI2
    return relative


def angdelta(a1: float, a2: float) -> float:
    da = a2 - a1
    if da > math.pi:
        da = PI2 - da
    if da < -math.pi:
        da = da + PI2
    return da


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


def _wall_point(ob: EnvObject, x: float, y: float) -> tuple[float, float]:
    """The wall's nearest point to (x, y), as evorobotpy2 takes it (axis-aligned walls)."""
    px = x if ob.x <= x <= ob.x2 else ob.x
    py = y if ob.y <= y <= ob.y2 else ob.y
    return px, py


def move(ro: Robot, actions, objects: list[EnvObject], robots: list[Robot]) -> int:
    """One step of differential drive from the first two outputs (as ``ro.wheels`` says),
    then the collision check (a colliding robot goes back); returns 0, ``-(object + 1)``
    or ``robot + 1``."""
    olddir = ro.dir
    speed = ro.max_speed * UPDATE
    a0, a1 = float(actions[0]), float(actions[1])
    if ro.wheels == 0:
        ro.left, ro.right = a0 * speed, a1 * speed
    else:
        dspeed = ((a0 + 1.0) / 2.0) * speed
        dturn = (a1 + 1.0) / 2.0
        # mode 1: the slower wheel from -dspeed to dspeed; mode 2 (which evorobotpy2's
        # staybehind asks for and never implemented): from dspeed / 2 to dspeed
        gain = 4.0 if ro.wheels == 1 else 1.0
        if dturn < 0.5:
            ro.left, ro.right = dspeed * (1.0 - (0.5 - dturn) * gain), dspeed
        else:
            ro.left, ro.right = dspeed, dspeed * (1.0 - (dturn - 0.5) * gain)
    half = math.pi / 2.0
    if abs(ro.left - ro.right) < 0.00001:
        dx = math.cos(ro.dir) * ro.right
        dy = math.sin(ro.dir) * ro.right
    elif ro.left < ro.right:
        turn = (ro.right - ro.left) / ro.axle
        ro.dir += turn
        pivot = ro.left / turn + ro.axle / 2.0
        dx = (math.cos(ro.dir - half) - math.cos(olddir - half)) * pivot
        dy = (math.sin(ro.dir - half) - math.sin(olddir - half)) * pivot
    else:
        turn = (ro.left - ro.right) / ro.axle
        ro.dir -= turn
        pivot = ro.right / turn + ro.axle / 2.0
        dx = (math.cos(ro.dir + half) - math.cos(olddir + half)) * pivot
        dy = (math.sin(ro.dir + half) - math.sin(olddir + half)) * pivot
    ro.x += dx
    ro.y += dy
    ro.dx, ro.dy = dx, dy
    collided = 0
    for n, ob in enumerate(objects):
        if ob.kind == WALL:
            px, py = _wall_point(ob, ro.x, ro.y)
            dist = math.sqrt((ro.x - px) ** 2 + (ro.y - py) ** 2) - ro.radius
        elif ob.kind in (CYLINDER, SCYLINDER):
            dist = math.sqrt((ro.x - ob.x) ** 2 + (ro.y - ob.y) ** 2) - (ro.radius + ob.r)
        else:
            continue
        if dist <= 0.0:
            collided = -n - 1
    for other in robots:
        if other.idn != ro.idn:
            dist = math.sqrt((ro.x - other.x) ** 2 + (ro.y - other.y) ** 2) - ro.radius * 2.0
            if dist < 0.0:
                collided = other.idn + 1
    if collided:
        ro.dir = olddir
        ro.x -= dx
        ro.y -= dy
    if ro.dir >= PI2:
        ro.dir -= PI2
    if ro.dir < 0.0:
        ro.dir += PI2
    return collided


def _add(act: np.ndarray, t: Table, idist: int, relang: int) -> None:
    idist = min(max(idist, 0), t.ndistances - 1)
    act += t.data[idist, relang]


def _relang(angle: float) -> int:
    relang = c_round(angle / PI2 * 180.0)
    return 0 if relang == 180 else relang


def infrared(ro: Robot, objects: list[EnvObject], robots: list[Robot]) -> np.ndarray:
    """The robot's eight sampled infrared readings (float32, capped at 1)."""
    prefix = ro.kind
    wall, cyl, scyl = (
        table(f"{prefix}-wall"),
        table(f"{prefix}-cylinder"),
        table(f"{prefix}-scylinder"),
    )
    act = np.zeros(8, dtype=np.float32)
    for ob in objects:
        if ob.kind == WALL:
            px, py = _wall_point(ob, ro.x, ro.y)
            dist = math.sqrt((ro.x - px) ** 2 + (ro.y - py) ** 2)
            if dist < wall.start + ro.radius + wall.ndistances * wall.step:
                angle = mangrelr(angv(px, py, ro.x, ro.y), ro.dir)
                if angle > PI2:
                    angle -= PI2
                idist = c_round((dist - ro.radius - wall.start) / wall.step)
                _add(act, wall, idist, _relang(angle))
        elif ob.kind in (SCYLINDER, CYLINDER):
            t = scyl if ob.kind == SCYLINDER else cyl
            dist = math.sqrt((ro.x - ob.x) ** 2 + (ro.y - ob.y) ** 2) - (ro.radius + ob.r - t.start)
            angle = mangrelr(angv(ob.x, ob.y, ro.x, ro.y), ro.dir)
            if dist < t.ndistances * t.step:
                _add(act, t, c_round(dist / t.step), _relang(angle))
    for other in robots:
        if other.idn == ro.idn:
            continue
        dist = math.sqrt((ro.x - other.x) ** 2 + (ro.y - other.y) ** 2) - ro.radius * 2.0
        angle = mangrelr(angv(other.x, other.y, ro.x, ro.y), ro.dir)
        if angle > PI2:
            angle -= PI2
        if dist < cyl.ndistances * cyl.step:
            # evorobotpy2 scales this distance by the wall table's step
            _add(act, cyl, c_round(dist / wall.step), _relang(angle))
    np.minimum(act, np.float32(1.0), out=act)
    return act


def camera(ro: Robot, robots: list[Robot]) -> tuple[np.ndarray, float, float, float]:
    """The marXbot's omnidirectional camera seeing the other robot: eight sectors of 45°,
    sector ``s`` centred at ``22.5° + 45°·s`` of the relative angle (evorobotpy2's
    ``mangrelr(angv(...))``, the sectors 0 and 7 wrapping around 0), each ``1 − |offset| /
    45°`` when the other robot's centre is within 45° of its centre, and the angular size
    of the other robot's blob, ``2·(π/2 − atan(distance / radius))``.
    Returns (sectors, blob, the other robot's relative angle, its distance)."""
    act = np.zeros(8)
    pi8 = PI2 / 8.0
    angle = dist = 0.0
    for other in robots:
        if other.idn == ro.idn:
            continue
        dist = math.sqrt((ro.x - other.x) ** 2 + (ro.y - other.y) ** 2)
        angle = mangrelr(angv(other.x, other.y, ro.x, ro.y), ro.dir)
        centre = PI2 / 16.0
        for s in range(8):
            b = angle
            if s == 0 and angle > math.pi:
                b = angle - PI2
            if s == 7 and angle < math.pi:
                b = angle + PI2
            if abs(b - centre) < pi8:
                act[s] = 1.0 - abs(b - centre) / pi8
            centre += pi8
    blob = (math.pi / 2.0 - math.atan(dist / ro.radius)) * 2.0
    return act, blob, angle, dist


def ground_gradient(ro: Robot, worldx: float, worldy: float) -> np.ndarray:
    """The marXbot's four ground sensors on a floor that darkens from the centre outwards:
    their mean shade (the distance to the centre over the half-diagonal), last, after each
    one's difference from it (0.5 + 10 × difference)."""
    wx, wy = worldx / 2.0, worldy / 2.0
    maxdist = math.sqrt(wx * wx + wy * wy)
    reach = ro.radius * 0.9
    shades = []
    for offset in (-0.0872, 0.0872, -0.0872 + math.pi, 0.0872 + math.pi):
        x = ro.x + math.cos(ro.dir + offset) * reach
        y = ro.y + math.sin(ro.dir + offset) * reach
        shades.append(math.sqrt((x - wx) ** 2 + (y - wy) ** 2) / maxdist)
    mean = (shades[0] + shades[1] + shades[2] + shades[3]) / 4.0
    return np.array([0.5 + (s - mean) * 10.0 for s in shades] + [mean])


def walls(worldx: float, worldy: float) -> list[EnvObject]:
    """The four walls around a ``worldx × worldy`` arena, in evorobotpy2's order."""
    return [
        EnvObject(WALL, 0.0, 0.0, worldx, 0.0),
        EnvObject(WALL, 0.0, 0.0, 0.0, worldy),
        EnvObject(WALL, worldx, 0.0, worldx, worldy),
        EnvObject(WALL, 0.0, worldy, worldx, worldy),
    ]
