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
32-bit integers, so an environment that holds a generator pickles whole. The generator is
compiled (:mod:`xenvs.er._core`), with the worlds that draw from it.
"""

from __future__ import annotations

from ._core import Taus2

__all__ = ["Taus2"]
