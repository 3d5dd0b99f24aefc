"""evorobotpy2's C++ environments (its ``lib/*.cpp``), written here from their facts, each a
gymnasium environment under evorobotpy2's own id, registered by :mod:`xenvs`:

- ``ErDpole`` (:mod:`.dpole`): the double pole on a cart;
- ``ErDiscrim`` (:mod:`.discrim`): a Khepera telling a cylinder from the walls;
- ``ErPredprey`` (:mod:`.predprey`) and ``ErStaybehind`` (:mod:`.staybehind`): two marXbots,
  on the arena they share (:mod:`.pair`).

They share the gymnasium face of :mod:`.core_env`, the robot world of :mod:`.world`
(arena, differential drive, collisions, the sampled sensor tables of :mod:`.world`'s
``samples/``) and GSL's ``taus2`` generator (:mod:`.taus2`). Each reproduces episodes
recorded from evorobotpy2's compiled module (``tests/data/er``), where evorobotpy2 is not at
fault; each module docstring says where it is, and what this project does instead.
"""
