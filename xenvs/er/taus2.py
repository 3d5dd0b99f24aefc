"""GSL's ``taus2`` generator and the distributions evorobotpy2's C++ environments draw from
(its ``utilities.cpp`` wraps ``gsl_rng_taus2``): written here from the generator's published
definition (L'Ecuyer's 1996 three-component combined Tausworthe generator, with GSL's
seeding), checked against GSL's own draws (``tests/data/er/gsl_taus2.npz``).

- :meth:`Taus2.set` seeds as ``gsl_rng_set`` does: a seed of 0 becomes 1; the three
  components come from the linear congruential ``69069·s mod 2³²`` chain, each raised above
  its minimum (2, 8, 16); six draws warm the generator up.
- :meth:`get`: a 32-bit integer; :meth:`uniform` it over 2³² in [0, 1); :meth:`uniform_int`
  ``gsl_rng_uniform_int`` (rejection on the scaled draw); :meth:`flat` ``gsl_ran_flat``;
  :meth:`gaussian` ``gsl_ran_gaussian`` (the Marsaglia polar method, two uniform draws per
  try, ``y·sqrt(-2 ln r²/r²)``).

Invariant: the same seed gives the same draws, in the same order, as GSL; the state is three
Python ints, so an environment that holds a generator pickles whole.
"""

from __future__ import annotations

import math

MASK = 0xFFFFFFFF


class Taus2:
    """One ``taus2`` stream; ``Taus2(seed)`` is ``gsl_rng_set(rng, seed)``."""

    __slots__ = ("s1", "s2", "s3")

    def __init__(self, seed: int = 0) -> None:
        self.set(seed)

    def set(self, seed: int) -> None:
        s = int(seed) & MASK  # GSL takes an unsigned long; evorobotpy2 passes an int
        if s == 0:
            s = 1
        s1 = (69069 * s) & MASK
        if s1 < 2:
            s1 += 2
        s2 = (69069 * s1) & MASK
        if s2 < 8:
            s2 += 8
        s3 = (69069 * s2) & MASK
        if s3 < 16:
            s3 += 16
        self.s1, self.s2, self.s3 = s1, s2, s3
        for _ in range(6):
            self.get()

    def get(self) -> int:
        s1, s2, s3 = self.s1, self.s2, self.s3
        s1 = (((s1 & 4294967294) << 12) & MASK) ^ ((((s1 << 13) & MASK) ^ s1) >> 19)
        s2 = (((s2 & 4294967288) << 4) & MASK) ^ ((((s2 << 2) & MASK) ^ s2) >> 25)
        s3 = (((s3 & 4294967280) << 17) & MASK) ^ ((((s3 << 3) & MASK) ^ s3) >> 11)
        self.s1, self.s2, self.s3 = s1, s2, s3
        return s1 ^ s2 ^ s3

    def uniform(self) -> float:
        return self.get() / 4294967296.0

    def uniform_pos(self) -> float:
        while True:
            x = self.uniform()
            if x != 0.0:
                return x

    def uniform_int(self, n: int) -> int:
        """An integer in [0, n), as ``gsl_rng_uniform_int``."""
        if not 0 < n <= MASK:
            raise ValueError(f"uniform_int: n must be in [1, 2**32 - 1], got {n}")
        scale = MASK // n
        while True:
            k = self.get() // scale
            if k < n:
                return k

    def flat(self, a: float, b: float) -> float:
        """``gsl_ran_flat(a, b)``: ``a·(1 − u) + b·u``."""
        u = self.uniform()
        return a * (1.0 - u) + b * u

    def gaussian(self, sigma: float) -> float:
        while True:
            x = -1.0 + 2.0 * self.uniform_pos()
            y = -1.0 + 2.0 * self.uniform_pos()
            r2 = x * x + y * y
            if r2 <= 1.0 and r2 != 0.0:
                return sigma * y * math.sqrt(-2.0 * math.log(r2) / r2)

    # evorobotpy2's RandomGenerator, by its own method names
    def get_int(self, low: int, high: int) -> int:
        """An integer in [low, high] (both included)."""
        return self.uniform_int(high - low + 1) + low

    def get_double(self, low: float, high: float) -> float:
        return self.flat(low, high)

    def get_gaussian(self, sigma: float, mean: float = 0.0) -> float:
        return self.gaussian(sigma) + mean

    def __getstate__(self):
        return (self.s1, self.s2, self.s3)

    def __setstate__(self, state) -> None:
        self.s1, self.s2, self.s3 = state
