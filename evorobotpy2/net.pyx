# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""evonet's feedforward policy network, in Cython.

Behaviour follows evorobotpy2's evonet (architecture 0, one network), as pinned down by the
recordings in ``tests/data/net``: the genotype holds first one bias per non-input neuron
(hidden layers in order, then outputs) when ``bias = 1``, then the weights layer by layer,
receiving neuron by receiving neuron, one weight per sending neuron; with ``action_noise = 2``
the last ``noutputs`` values are the log standard deviations of the action noise.

Fixed on purpose: evonet never clears the net inputs when ``bias = 0`` (they carry over from
one activation to the next); here every activation starts from zero.
"""

cimport numpy as cnp
from libc.math cimport exp, sqrt

import numpy as np

cnp.import_array()

AFUNCTIONS = {1: "logistic", 2: "tanh", 3: "linear", 4: "binary"}
cdef enum:
    _NOISE_BLOCK = 4096  # normals drawn from the generator at a time


cdef inline double _activation(int kind, double x) noexcept nogil:
    if kind == 2:
        # glibc's tanh costs about three exp calls; this identity is exact to ~1e-16 absolute
        # and saturates cleanly (exp overflow gives 1, underflow gives -1).
        return 1.0 - 2.0 / (exp(2.0 * x) + 1.0)
    if kind == 3:
        return x
    if kind == 1:
        return 1.0 / (1.0 + exp(-x))
    return 1.0 if x >= 0.5 else -1.0


def _check_int(str name, value, int low, high=None):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < low or (high is not None and value > high):
        valid = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be {valid}, got {value}")
    return int(value)


def _check_choice(str name, value, choices):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value not in choices:
        raise ValueError(f"{name} must be one of {sorted(choices)}, got {value!r}")
    return int(value)


cdef class Evonet:
    """A feedforward network with evonet's genotype layout.

    Evonet(ninputs, nhiddens, noutputs, *, nlayers=1, bias=0, afunction=2, out_type=2,
           winit=0, wrange=1.0, clip=0, normalize=0, action_noise=0,
           action_noise_range=0.01, seed=0)

    ``nhiddens`` units in each of ``nlayers`` hidden layers (``nhiddens = 0`` or
    ``nlayers = 0``: inputs connect to outputs directly). ``afunction`` (hidden layers) and
    ``out_type`` (outputs): 1 logistic, 2 tanh, 3 linear, 4 binary. ``normalize = 1``:
    inputs become ``(x - mean) / std``; ``clip = 1``: inputs are then clipped to [-5, 5].
    ``action_noise``: 0 none, 1 ``N(0,1) * action_noise_range`` added to each output,
    2 ``N(0,1) * exp(log_std_i)`` with evolved log-stds. Noise comes from the network's own
    generator (``numpy.random.default_rng(seed)``, reseeded by :meth:`seed`).
    """

    cdef readonly int ninputs, nhiddens, noutputs, nlayers, bias, afunction, out_type
    cdef readonly int winit, clip, normalize, action_noise, nparams
    cdef readonly double wrange, action_noise_range
    cdef readonly long nonfinite_inputs  # NaN or infinite input values met so far
    cdef int _nhidlayers, _nlayersw
    cdef double[::1] _params
    cdef double[::1] _act
    cdef double[::1] _mean
    cdef double[::1] _std
    cdef double[::1] _sum
    cdef double[::1] _sumsq
    cdef double _count
    cdef bint _collect
    cdef object _rng
    cdef double[::1] _noise
    cdef Py_ssize_t _noisepos
    cdef cnp.intp_t[::1] _layer_size
    cdef cnp.intp_t[::1] _act_start
    cdef cnp.intp_t[::1] _bias_start
    cdef cnp.intp_t[::1] _w_start
    cdef Py_ssize_t _logstd_start

    def __init__(self, ninputs, nhiddens, noutputs, *, nlayers=1, bias=0, afunction=2,
                 out_type=2, winit=0, wrange=1.0, clip=0, normalize=0, action_noise=0,
                 action_noise_range=0.01, seed=0):
        self.ninputs = _check_int("ninputs", ninputs, 1)
        self.nhiddens = _check_int("nhiddens", nhiddens, 0)
        self.noutputs = _check_int("noutputs", noutputs, 1)
        self.nlayers = _check_int("nlayers", nlayers, 0)
        self.bias = _check_choice("bias", bias, {0, 1})
        self.afunction = _check_choice("afunction", afunction, set(AFUNCTIONS))
        self.out_type = _check_choice("out_type", out_type, set(AFUNCTIONS))
        self.winit = _check_choice("winit", winit, {0, 1, 2})
        self.clip = _check_choice("clip", clip, {0, 1})
        self.normalize = _check_choice("normalize", normalize, {0, 1})
        self.action_noise = _check_choice("action_noise", action_noise, {0, 1, 2})
        self.wrange = _check_positive("wrange", wrange)
        self.action_noise_range = _check_nonnegative("action_noise_range", action_noise_range)

        self._nhidlayers = self.nlayers if self.nhiddens > 0 else 0
        nlay = self._nhidlayers + 2
        sizes = [self.ninputs] + [self.nhiddens] * self._nhidlayers + [self.noutputs]
        self._layer_size = np.array(sizes, dtype=np.intp)
        self._act_start = (np.cumsum(sizes) - np.array(sizes)).astype(np.intp)
        bias_start = [0] * nlay
        w_start = [0] * nlay
        pos = 0
        for layer in range(1, nlay):
            bias_start[layer] = pos
            if self.bias:
                pos += sizes[layer]
        for layer in range(1, nlay):
            w_start[layer] = pos
            pos += sizes[layer] * sizes[layer - 1]
        self._bias_start = np.array(bias_start, dtype=np.intp)
        self._w_start = np.array(w_start, dtype=np.intp)
        self._logstd_start = pos
        if self.action_noise == 2:
            pos += self.noutputs
        self.nparams = pos
        self._nlayersw = nlay

        self._params = np.zeros(self.nparams, dtype=np.float64)
        self._act = np.zeros(sum(sizes), dtype=np.float64)
        self._mean = np.zeros(self.ninputs, dtype=np.float64)
        self._std = np.ones(self.ninputs, dtype=np.float64)
        self._sum = np.zeros(self.ninputs, dtype=np.float64)
        self._sumsq = np.zeros(self.ninputs, dtype=np.float64)
        self._collect = False
        self.reset_normalization()
        self._noise = np.zeros(<int>_NOISE_BLOCK, dtype=np.float64)
        self.seed(seed)

    # ------------------------------------------------------------------ genotype
    def set_genotype(self, g):
        """Copy ``g`` (float64, length :attr:`nparams`) into the network."""
        cdef double[::1] src = _as_vector("genotype", g, self.nparams)
        self._params[:] = src

    def get_genotype(self):
        """A copy of the current genotype."""
        return np.asarray(self._params).copy()

    def init_weights(self, seed):
        """Draw a fresh genotype as evonet does, install it and return it.

        Biases are 0; ``winit`` 0 xavier (gaussian, std ``sqrt(2/(fan_in+fan_out))``),
        1 norm-incoming (gaussian, each receiving neuron's incoming weights scaled to norm
        1.0, or 0.01 for the output layer when ``out_type = 3``), 2 uniform in
        [-wrange, wrange]. With ``action_noise = 2`` the log-stds start at 0.0.
        """
        rng = np.random.default_rng(seed)
        g = np.zeros(self.nparams, dtype=np.float64)
        cdef int layer
        for layer in range(1, self._nlayersw):
            nrec = self._layer_size[layer]
            nsend = self._layer_size[layer - 1]
            start = self._w_start[layer]
            if self.winit == 0:
                w = rng.normal(0.0, sqrt(2.0 / (nsend + nrec)), size=(nrec, nsend))
            elif self.winit == 1:
                w = rng.normal(0.0, 1.0, size=(nrec, nsend))
                target = 0.01 if (layer == self._nlayersw - 1 and self.out_type == 3) else 1.0
                w *= target / np.sqrt(np.sum(w * w, axis=1, keepdims=True))
            else:
                w = rng.uniform(-self.wrange, self.wrange, size=(nrec, nsend))
            g[start:start + nrec * nsend] = w.ravel()
        np.asarray(self._params)[:] = g
        return g

    # ------------------------------------------------------------------ noise
    def seed(self, seed):
        """Reseed the generator of the action noise."""
        self._rng = np.random.default_rng(seed)
        self._noisepos = _NOISE_BLOCK

    cdef inline double _gauss(self):
        if self._noisepos >= _NOISE_BLOCK:
            self._noise = self._rng.standard_normal(<int>_NOISE_BLOCK)
            self._noisepos = 0
        self._noisepos += 1
        return self._noise[self._noisepos - 1]

    # ------------------------------------------------------------------ activation
    def activate(self, obs):
        """Run the network on ``obs`` (float32, shape (ninputs,)); return the outputs
        (float32, shape (noutputs,))."""
        cdef cnp.ndarray arr
        if (cnp.PyArray_Check(obs) and cnp.PyArray_TYPE(<cnp.ndarray>obs) == cnp.NPY_FLOAT32
                and cnp.PyArray_NDIM(<cnp.ndarray>obs) == 1
                and cnp.PyArray_DIM(<cnp.ndarray>obs, 0) == self.ninputs
                and cnp.PyArray_IS_C_CONTIGUOUS(<cnp.ndarray>obs)):
            arr = <cnp.ndarray>obs
        else:
            arr = _as_input(obs, self.ninputs)
        cdef cnp.npy_intp dims = self.noutputs
        cdef cnp.ndarray out = cnp.PyArray_EMPTY(1, &dims, cnp.NPY_FLOAT32, 0)
        self._forward(<const float *>cnp.PyArray_DATA(arr), <float *>cnp.PyArray_DATA(out))
        return out

    cdef void _forward(self, const float *x, float *out):
        cdef double *act = &self._act[0]
        cdef const double *p = &self._params[0]
        cdef const double *w
        cdef const double *a
        cdef Py_ssize_t i, j, layer, nrec, nsend, a0, s0, b0, w0, nin = self.ninputs
        cdef double v, s0_, s1_, s2_, s3_
        cdef int kind
        cdef int last = self._nlayersw - 1
        for i in range(nin):
            v = x[i]
            if v - v != 0.0:  # NaN or infinite; counted so callers can end the episode
                self.nonfinite_inputs += 1
            if self._collect:
                self._sum[i] += v
                self._sumsq[i] += v * v
            if self.normalize:
                v = (v - self._mean[i]) / self._std[i]
            if self.clip:
                if v > 5.0:
                    v = 5.0
                elif v < -5.0:
                    v = -5.0
            # evonet keeps its (normalised) inputs in single precision; rounding here too
            # makes replays of evorobotpy2 genotypes follow the same trajectories.
            act[i] = <float>v
        if self._collect:
            self._count += 1.0
        for layer in range(1, self._nlayersw):
            nrec = self._layer_size[layer]
            nsend = self._layer_size[layer - 1]
            a0 = self._act_start[layer]
            a = act + self._act_start[layer - 1]
            b0 = self._bias_start[layer]
            w0 = self._w_start[layer]
            kind = self.out_type if layer == last else self.afunction
            for j in range(nrec):
                w = p + w0 + j * nsend
                # Four partial sums: independent additions keep the FPU pipeline full.
                s0_ = p[b0 + j] if self.bias else 0.0
                s1_ = 0.0
                s2_ = 0.0
                s3_ = 0.0
                i = 0
                while i + 4 <= nsend:
                    s0_ += w[i] * a[i]
                    s1_ += w[i + 1] * a[i + 1]
                    s2_ += w[i + 2] * a[i + 2]
                    s3_ += w[i + 3] * a[i + 3]
                    i += 4
                while i < nsend:
                    s0_ += w[i] * a[i]
                    i += 1
                act[a0 + j] = _activation(kind, (s0_ + s1_) + (s2_ + s3_))
        a0 = self._act_start[last]
        for j in range(self.noutputs):
            v = act[a0 + j]
            if self.action_noise == 1:
                v += self._gauss() * self.action_noise_range
            elif self.action_noise == 2:
                v += self._gauss() * exp(p[self._logstd_start + j])
            out[j] = <float>v

    # ------------------------------------------------------------------ normalisation
    @property
    def normalization(self):
        """float64 (2*ninputs,): the means, then the standard deviations."""
        return np.concatenate([np.asarray(self._mean), np.asarray(self._std)])

    def set_normalization(self, v):
        """Install a normalisation vector (means, then standard deviations)."""
        arr = _as_vector("normalization vector", v, 2 * self.ninputs)
        std = arr[self.ninputs:]
        if np.any(std <= 0.0):
            raise ValueError("normalization vector: standard deviations must be > 0")
        np.asarray(self._mean)[:] = arr[:self.ninputs]
        np.asarray(self._std)[:] = std

    def collect_normalization(self, flag):
        """While ``flag`` is true, :meth:`activate` accumulates input statistics."""
        self._collect = bool(flag)

    def update_normalization(self):
        """Recompute means and standard deviations from the statistics collected so far:
        ``std = sqrt(max(sumsq/count - mean**2, 0.01))``."""
        cdef Py_ssize_t i
        cdef double m
        for i in range(self.ninputs):
            m = self._sum[i] / self._count
            self._mean[i] = m
            self._std[i] = sqrt(max(self._sumsq[i] / self._count - m * m, 0.01))

    def clear_normalization_data(self):
        """Set the collected statistics to exact zeros (count included), so that what is
        collected next can be read back as one episode's own sums."""
        self._count = 0.0
        self._sum[:] = 0.0
        self._sumsq[:] = 0.0

    def reset_normalization(self):
        """Forget the collected statistics (count 0.01, sums 0, sums of squares 0.01) and
        return to the identity normalisation (means 0, standard deviations 1)."""
        self._count = 0.01
        self._sum[:] = 0.0
        self._sumsq[:] = 0.01
        self._mean[:] = 0.0
        self._std[:] = 1.0

    @property
    def normalization_data(self):
        """float64 (1 + 2*ninputs,): the collected count, sums and sums of squares."""
        return np.concatenate([[self._count], np.asarray(self._sum), np.asarray(self._sumsq)])

    def set_normalization_data(self, v):
        """Install collected statistics (as returned by :attr:`normalization_data`)."""
        arr = _as_vector("normalization data", v, 1 + 2 * self.ninputs)
        if not arr[0] >= 0.0:
            raise ValueError("normalization data: the count must be >= 0")
        self._count = arr[0]
        np.asarray(self._sum)[:] = arr[1:1 + self.ninputs]
        np.asarray(self._sumsq)[:] = arr[1 + self.ninputs:]

    def __repr__(self):
        return (f"Evonet({self.ninputs}, {self.nhiddens}, {self.noutputs}, "
                f"nlayers={self.nlayers}, bias={self.bias}, afunction={self.afunction}, "
                f"out_type={self.out_type}, nparams={self.nparams})")


def _check_positive(str name, value):
    v = _check_real(name, value)
    if not v > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return v


def _check_nonnegative(str name, value):
    v = _check_real(name, value)
    if not v >= 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return v


def _check_real(str name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def _as_vector(str what, g, Py_ssize_t n):
    try:
        arr = np.ascontiguousarray(g, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{what} must be a numeric array, got {type(g).__name__}") from exc
    if arr.ndim != 1 or arr.shape[0] != n:
        raise ValueError(f"{what} must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} holds non-finite values")
    return arr


def _as_input(obs, Py_ssize_t n):
    try:
        arr = np.ascontiguousarray(obs, dtype=np.float32)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"observation must be a numeric array, got {type(obs).__name__}") from exc
    if arr.ndim != 1 or arr.shape[0] != n:
        raise ValueError(f"observation must have shape ({n},), got {arr.shape}")
    return arr
