"""``ErDpole``: evorobotpy2's double-pole balancing on a cart (its ``lib/dpole.cpp``, read
for the facts; written here from them).

- **Physics**: a cart of 1 kg on a 4.8 m track carries two hinged poles, of half-lengths
  0.5 m and 0.25 m and masses 0.1 kg and 0.05 kg (hinge friction 2·10⁻⁶, gravity −9.8
  m/s²); the action, in [−1, 1], is a force of ±10 N. Each step integrates 0.02 s: two
  4th-order Runge-Kutta steps of 0.01 s of the equations of Wieland (1991).
- **Observation** (``Box(3,)``, float32): the cart's position / 4.8 and the two poles'
  angles / 0.52 rad. No velocities: the network must estimate them (a recurrent one).
- **Action** (``Box(-1, 1, (1,))``, float32): the force's share; used as given (evorobotpy2
  does not clip it).
- **Reward**: 1 for every step after which the cart is within ±2.4 m and both poles within
  ±36° (0.628329 rad), 0 for the step that leaves them; that step ends the episode
  (``terminated``). No time limit of its own: evorobotpy2's ``maxsteps`` ends an episode
  (1,000 in its ``ErDpole.ini``).
- **Reset**: the six state variables drawn uniformly from ±(1.944 m, 1.215 m/s,
  0.10472 rad, 0.135088 rad/s) (the poles alike), from the environment's ``taus2``
  generator (:mod:`xenvs.er.taus2`, as evorobotpy2's GSL one): ``reset(seed=S)`` seeds it
  (evorobotpy2's ``env.seed(S)``), ``reset()`` continues its stream.
- **Conformance**: ``tests/data/er/ErDpole_seed1.npz``, episodes of evorobotpy2's compiled
  module, are reproduced to 1e-5.

Versions: the only one, evorobotpy2's (id ``ErDpole``, as its ini files name it).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from .taus2 import Taus2

MASSPOLE_1, LENGTH_1 = 0.1, 0.5
MASSPOLE_2, LENGTH_2 = 0.05, 0.25
MUP = 0.000002
GRAVITY = -9.8
MASSCART = 1.0
FORCE_MAG = 10.0
TAU = 0.01
THIRTY_SIX_DEGREES = 0.628329
TRACK_EDGE = 2.4
STATE_RANGES = (1.944, 1.215, 0.10472, 0.135088, 0.10472, 0.135088)


def _derivatives(force: float, st: list[float], d: list[float]) -> None:
    """The cart's and the poles' accelerations (d[1], d[3], d[5]) in state ``st``."""
    c1, s1 = math.cos(st[2]), math.sin(st[2])
    c2, s2 = math.cos(st[4]), math.sin(st[4])
    gs1, gs2 = GRAVITY * s1, GRAVITY * s2
    ml1, ml2 = LENGTH_1 * MASSPOLE_1, LENGTH_2 * MASSPOLE_2
    t1, t2 = MUP * st[3] / ml1, MUP * st[5] / ml2
    fi1 = ml1 * st[3] * st[3] * s1 + 0.75 * MASSPOLE_1 * c1 * (t1 + gs1)
    fi2 = ml2 * st[5] * st[5] * s2 + 0.75 * MASSPOLE_2 * c2 * (t2 + gs2)
    mi1 = MASSPOLE_1 * (1 - 0.75 * c1 * c1)
    mi2 = MASSPOLE_2 * (1 - 0.75 * c2 * c2)
    d[1] = (force * FORCE_MAG + fi1 + fi2) / (mi1 + mi2 + MASSCART)
    d[3] = -0.75 * (d[1] * c1 + gs1 + t1) / LENGTH_1
    d[5] = -0.75 * (d[1] * c2 + gs2 + t2) / LENGTH_2


def _rk4(f: float, y: list[float], dydx: list[float]) -> list[float]:
    hh, h6 = TAU * 0.5, TAU / 6.0
    dym, dyt = [0.0] * 6, [0.0] * 6
    yt = [y[i] + hh * dydx[i] for i in range(6)]
    _derivatives(f, yt, dyt)
    dyt[0], dyt[2], dyt[4] = yt[1], yt[3], yt[5]
    yt = [y[i] + hh * dyt[i] for i in range(6)]
    _derivatives(f, yt, dym)
    dym[0], dym[2], dym[4] = yt[1], yt[3], yt[5]
    yt = [y[i] + TAU * dym[i] for i in range(6)]
    dym = [dym[i] + dyt[i] for i in range(6)]
    _derivatives(f, yt, dyt)
    dyt[0], dyt[2], dyt[4] = yt[1], yt[3], yt[5]
    return [y[i] + h6 * (dydx[i] + dyt[i] + 2.0 * dym[i]) for i in range(6)]


class ErDpole(gym.Env):
    """evorobotpy2's double pole (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "picklable": True}

    def __init__(self, render_mode: str | None = None, width: int = 480, height: int = 240) -> None:
        self.width, self.height = width, height
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.render_mode = render_mode
        self.rng = Taus2(0)
        self.state = [0.0] * 6

    def _obs(self) -> np.ndarray:
        s = self.state
        return np.array((s[0] / 4.8, s[2] / 0.52, s[4] / 0.52), dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.rng.set(seed)
        self.state = [self.rng.flat(-r, r) for r in STATE_RANGES]
        return self._obs(), {}

    def step(self, action):
        f = float(np.float32(np.asarray(action, dtype=np.float32).reshape(-1)[0]))
        st = self.state
        dydx = [0.0] * 6
        for _ in range(2):
            dydx[0], dydx[2], dydx[4] = st[1], st[3], st[5]
            _derivatives(f, st, dydx)
            st = _rk4(f, st, dydx)
        self.state = st
        out = (
            abs(st[0]) > TRACK_EDGE
            or abs(st[2]) > THIRTY_SIX_DEGREES
            or abs(st[4]) > THIRTY_SIX_DEGREES
        )
        return self._obs(), 0.0 if out else 1.0, out, False, {}

    def render(self):
        from .draw import double_pole

        return double_pole(self.state, (LENGTH_1, LENGTH_2), self.width, self.height)
