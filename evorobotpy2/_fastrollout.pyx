# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""Compiled episodes: a network of :mod:`evorobotpy2.net` acting in a compiled world of
:mod:`xenvs.er` with no Python between them (evorobotpy2's own loop is two compiled calls
a step; so is this one).

Invariant: an episode here is, number for number, the one :func:`evorobotpy2.rollout.
run_episode` runs with that network's ``activate`` as its policy and the world's
``reset``/``step`` as its environment: the same calls in the same order, on the same
float32 observations and actions (``tests/test_fastrollout.py`` checks it).
"""

from libc.math cimport isfinite

cimport numpy as cnp

from evorobotpy2.net cimport CompiledNet
from xenvs.er._core cimport CompiledCore

import numpy as np

cnp.import_array()


def fits(CompiledCore core, CompiledNet net):
    """Whether ``net``'s activation feeds ``core``'s step exactly (a core with compiled
    steps, its observation the network's inputs and the network's outputs its action)."""
    return core.nobs > 0 and core.nobs == net.c_nin and core.nact == net.c_nout


cdef int _run(CompiledCore core, CompiledNet net, int maxsteps, object seed, float *obs,
              float *act, double *total, int *steps) except -1:
    """One episode into ``total`` and ``steps``; returns 1 when it was finite, else 0."""
    cdef double reward = 0.0
    cdef int done, t
    cdef long bad = net.nonfinite_inputs
    total[0] = 0.0
    steps[0] = 0
    core.c_reset(seed, obs)
    for t in range(maxsteps):
        net.c_activate(obs, act)
        if net.nonfinite_inputs != bad:
            return 0
        done = core.c_step(act, obs, &reward)
        steps[0] += 1
        if not isfinite(reward):
            return 0
        total[0] += reward
        if done:
            break
    return 1


def episode(CompiledCore core, CompiledNet net, int maxsteps, object seed):
    """Reset ``core`` with ``seed`` (None: continue its generator), then up to ``maxsteps``
    steps of ``net``'s action; returns (total reward, steps, finite). A NaN or infinite
    input ends the episode before its step, a NaN or infinite reward after it, both not
    finite, as :func:`~evorobotpy2.rollout.run_episode` does."""
    if not fits(core, net):
        raise ValueError("the network's inputs and outputs do not fit the world's")
    cdef cnp.ndarray obs = np.zeros(core.nobs, dtype=np.float32)
    cdef cnp.ndarray act = np.zeros(core.nact, dtype=np.float32)
    cdef double total
    cdef int steps
    cdef int finite = _run(core, net, maxsteps, seed, <float *>cnp.PyArray_DATA(obs),
                           <float *>cnp.PyArray_DATA(act), &total, &steps)
    return total, steps, bool(finite)


def episodes(CompiledCore core, CompiledNet net, int maxsteps, object seed, int n,
             bint stateful):
    """``n`` episodes as an evaluation runs them: the first reset with ``seed``, the others
    continuing the world's generator; ``stateful``: the network's state reset before each
    (evonet's resetNet). Returns their mean reward (numpy's: ``np.mean`` of the
    episodes' rewards, its pairwise sum divided by ``n``), their steps in all, and whether
    all were finite."""
    if not fits(core, net):
        raise ValueError("the network's inputs and outputs do not fit the world's")
    cdef cnp.ndarray obs = np.zeros(core.nobs, dtype=np.float32)
    cdef cnp.ndarray act = np.zeros(core.nact, dtype=np.float32)
    cdef cnp.ndarray rewards = np.zeros(n, dtype=np.float64)
    cdef cnp.ndarray steps = np.zeros(n, dtype=np.int64)
    cdef double *r = <double *>cnp.PyArray_DATA(rewards)
    cdef long long *s = <long long *>cnp.PyArray_DATA(steps)
    cdef float *o = <float *>cnp.PyArray_DATA(obs)
    cdef float *a = <float *>cnp.PyArray_DATA(act)
    cdef bint finite = True
    cdef double total
    cdef int k, done
    for k in range(n):
        if stateful:
            net.c_reset()
        if not _run(core, net, maxsteps, seed if k == 0 else None, o, a, &total, &done):
            finite = False
        r[k] = total
        s[k] = done
    return float(np.add.reduce(rewards)) / n, int(np.add.reduce(steps)), finite
