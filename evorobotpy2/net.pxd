# The networks' C-level interface, for compiled rollouts (evorobotpy2/_fastrollout.pyx):
# every network of net.pyx is a CompiledNet.

cdef class CompiledNet:
    # the input and output values of one activate() (every network's, for a team)
    cdef int c_nin, c_nout
    cdef readonly long nonfinite_inputs  # NaN or infinite input values met so far

    # activate() without Python: c_nin inputs from x, c_nout outputs to out
    cdef int c_activate(self, const float *x, float *out) except -1
    # reset() without Python (a network without state: nothing)
    cdef int c_reset(self) except -1
