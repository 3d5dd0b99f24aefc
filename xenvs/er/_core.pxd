# The cores' C-level interface, for compiled rollouts (evorobotpy2/_fastrollout.pyx): the
# double pole's and ErDiscrim's cores are CompiledCores whose reset() and step() are these.

cdef class CompiledCore:
    cdef readonly int nobs, nact  # values of an observation and of an action (0: none)

    # reset(seed) into obs (nobs float32 values)
    cdef int c_reset(self, object seed, float *obs) except -1
    # step(action) from nact float32 values; the next observation into obs, the reward
    # into reward; returns 1 when the episode ends (terminated), else 0
    cdef int c_step(self, const float *action, float *obs, double *reward) except -1
