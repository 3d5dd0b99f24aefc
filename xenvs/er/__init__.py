"""evorobotpy2's C++ environments (its ``lib/*.cpp``), written here from their facts: the
double pole (:mod:`.dpole`), and the generator they all draw from, GSL's ``taus2``
(:mod:`.taus2`). Each is a gymnasium environment under evorobotpy2's own id (``ErDpole``),
registered by :mod:`xenvs`; each reproduces episodes recorded from evorobotpy2's compiled
module (``tests/data/er``)."""
