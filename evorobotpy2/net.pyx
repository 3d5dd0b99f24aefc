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


cdef class CompiledNet:
    """What every network here offers compiled rollouts (``net.pxd``): one activation
    from C buffers, the same arithmetic as :meth:`activate`."""

    cdef int c_activate(self, const float *x, float *out) except -1:
        raise NotImplementedError

    cdef int c_reset(self) except -1:
        return 0


cdef class Evonet(CompiledNet):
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
    cdef object _rng_seed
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
        self.c_nin, self.c_nout = self.ninputs, self.noutputs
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
        """Reseed the generator of the action noise (made when the noise first needs it:
        an episode without noise costs no generator)."""
        self._rng = None
        self._rng_seed = seed
        self._noisepos = _NOISE_BLOCK

    cdef inline double _gauss(self):
        if self._noisepos >= _NOISE_BLOCK:
            if self._rng is None:
                self._rng = np.random.default_rng(self._rng_seed)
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

    cdef int c_activate(self, const float *x, float *out) except -1:
        self._forward(x, out)
        return 0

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

    @property
    def neurons(self):
        """float64 (ninputs + nhiddens*nlayers + noutputs,): every neuron's activation after
        the last :meth:`activate`, evonet's order (the inputs as the network saw them,
        normalised and clipped; the hidden layers; the outputs before any action noise)."""
        return np.array(self._act, dtype=np.float64)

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
    cdef const double[::1] v = arr
    cdef Py_ssize_t i
    cdef double x
    for i in range(n):  # a loop, not np.isfinite: a genotype is set once an evaluation
        x = v[i]
        if x - x != 0.0:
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


# ---------------------------------------------------------------------- evonet's block machine
ARCHITECTURES = {0: "feedforward", 1: "recurrent", 2: "fully recurrent", 3: "LSTM"}
cdef enum:
    _CONNECT = 0  # netinputs of [post, post + npost) from activations of [pre, pre + npre)
    _UPDATE = 1  # activations of [post, post + npost) from their netinputs
    _LSTM = 2  # LSTM units [post, post + npost), gates fed by [pre, pre + npre)


def _blocks(int architecture, int ninputs, list layers, int noutputs):
    """evonet's description of a network as blocks (kind, post, npost, pre, npre), in the
    order they are run; ``layers``: the hidden layers' sizes."""
    cdef int nh = sum(layers)
    out = [(_UPDATE, 0, ninputs, 0, 0)]
    h, o = ninputs, ninputs + nh
    if architecture == 0:
        pre, npre = 0, ninputs
        for size in layers:
            out += [(_CONNECT, pre + npre, size, pre, npre), (_UPDATE, pre + npre, size, 0, 0)]
            pre, npre = pre + npre, size
        out += [(_CONNECT, o, noutputs, pre, npre), (_UPDATE, o, noutputs, 0, 0)]
    elif architecture == 1:
        # the hidden layer and the outputs each feed back to themselves (last step's values)
        out += [(_CONNECT, h, nh, 0, ninputs), (_CONNECT, h, nh, h, nh), (_UPDATE, h, nh, 0, 0)]
        out += [(_CONNECT, o, noutputs, h, nh), (_CONNECT, o, noutputs, o, noutputs)]
        out += [(_UPDATE, o, noutputs, 0, 0)]
    elif architecture == 2:
        # hiddens and outputs from every neuron (inputs now, the others from the last step)
        out += [(_CONNECT, h, nh + noutputs, 0, ninputs + nh + noutputs)]
        out += [(_UPDATE, h, nh + noutputs, 0, 0)]
    else:
        out += [(_LSTM, h, nh, 0, ninputs + nh), (_UPDATE, h, nh, 0, 0)]
        out += [(_CONNECT, o, noutputs, h, nh), (_UPDATE, o, noutputs, 0, 0)]
    return out


cdef inline double _logistic(double x) noexcept nogil:
    return 1.0 / (1.0 + exp(-x))


cdef class BlockNet(CompiledNet):
    """evonet's recurrent architectures, two hidden layers of different sizes and several
    networks at once, as evonet runs them (its block machine; the recordings of
    ``tests/data/net`` pin it down).

    BlockNet(ninputs, nhiddens, noutputs, *, architecture=0, nlayers=1, nhiddens2=0,
             nnetworks=1, heterogeneous=0, bias=0, afunction=2, out_type=2, winit=0,
             wrange=1.0, clip=0, normalize=0, action_noise=0, action_noise_range=0.01,
             seed=0)

    Per network: ``ninputs`` inputs, ``noutputs`` outputs; ``nhiddens`` hidden units in each
    of ``nlayers`` layers (evonet's convention: the total is ``nhiddens * nlayers``; with
    ``nlayers = 2`` and ``nhiddens2 > 0`` the second layer has ``nhiddens2`` units and the
    first the rest of the total). ``architecture``: 0 feedforward, 1 a hidden layer and
    outputs that each feed back to themselves, 2 hiddens and outputs fed by every neuron,
    3 an LSTM layer (evonet's: forget, input and output gates and a tanh cell input per
    unit, forget bias +1, hidden units linear); recurrent architectures have one layer.
    ``nnetworks`` networks run on consecutive slices of the inputs and outputs, sharing one
    parameter set (``heterogeneous = 0``) or each with its own (1; the genotype holds them
    one after the other). The state (activations, LSTM cells) carries from one
    :meth:`activate` to the next until :meth:`reset`.

    Genotype of a network: with ``bias = 1`` one bias per hidden and output unit (an LSTM
    layer's biases are held but unused, as in evonet), then each connection block's
    weights, receiving unit by receiving unit, one weight per sending neuron (an LSTM
    block: per unit, per gate in the order forget, input, output, cell, one weight per
    sending neuron), then with ``action_noise = 2`` the outputs' log standard deviations.

    Fixed on purpose (evonet's defects): net inputs start from zero at every step when
    ``bias = 0`` (evonet carries them over); the normalisation statistics are collected
    from each network's own raw inputs (evonet reads the first network's, after they were
    normalised); normc initialisation (``winit = 1``) of an LSTM block covers all its
    weights, per unit and gate.
    """

    cdef readonly int ninputs, nhiddens, noutputs, nlayers, nhiddens2, architecture
    cdef readonly int nnetworks, heterogeneous, bias, afunction, out_type
    cdef readonly int winit, clip, normalize, action_noise, nparams
    cdef readonly double wrange, action_noise_range
    cdef readonly int nneurons, chunk
    cdef int _nblocks, _nh
    cdef cnp.intp_t[:, ::1] _block
    cdef int[::1] _ntype
    cdef double[::1] _params
    cdef double[:, ::1] _act
    cdef double[:, ::1] _cell
    cdef double[::1] _netin
    cdef double[:, ::1] _gates  # an LSTM block's four gate sums per unit
    cdef double[::1] _mean
    cdef double[::1] _std
    cdef double[::1] _sum
    cdef double[::1] _sumsq
    cdef double _count
    cdef bint _collect
    cdef object _rng
    cdef object _rng_seed
    cdef double[::1] _noise
    cdef Py_ssize_t _noisepos
    cdef Py_ssize_t _logstd_start

    def __init__(self, ninputs, nhiddens, noutputs, *, architecture=0, nlayers=1, nhiddens2=0,
                 nnetworks=1, heterogeneous=0, bias=0, afunction=2, out_type=2, winit=0,
                 wrange=1.0, clip=0, normalize=0, action_noise=0, action_noise_range=0.01,
                 seed=0):
        self.ninputs = _check_int("ninputs", ninputs, 1)
        self.nhiddens = _check_int("nhiddens", nhiddens, 0)
        self.noutputs = _check_int("noutputs", noutputs, 1)
        self.architecture = _check_choice("architecture", architecture, set(ARCHITECTURES))
        self.nlayers = _check_int("nlayers", nlayers, 0)
        self.nhiddens2 = _check_int("nhiddens2", nhiddens2, 0)
        self.nnetworks = _check_int("nnetworks", nnetworks, 1)
        self.c_nin, self.c_nout = self.nnetworks * self.ninputs, self.nnetworks * self.noutputs
        self.heterogeneous = _check_choice("heterogeneous", heterogeneous, {0, 1})
        self.bias = _check_choice("bias", bias, {0, 1})
        self.afunction = _check_choice("afunction", afunction, set(AFUNCTIONS))
        self.out_type = _check_choice("out_type", out_type, set(AFUNCTIONS))
        self.winit = _check_choice("winit", winit, {0, 1, 2})
        self.clip = _check_choice("clip", clip, {0, 1})
        self.normalize = _check_choice("normalize", normalize, {0, 1})
        self.action_noise = _check_choice("action_noise", action_noise, {0, 1, 2})
        self.wrange = _check_positive("wrange", wrange)
        self.action_noise_range = _check_nonnegative("action_noise_range", action_noise_range)
        if self.architecture > 0 and self.nlayers > 1:
            raise ValueError(
                f"architecture {self.architecture} ({ARCHITECTURES[self.architecture]}) has one "
                f"hidden layer, got nlayers = {self.nlayers}"
            )
        if self.architecture > 0 and self.nhiddens == 0:
            raise ValueError(f"architecture {self.architecture} needs hidden units (nhiddens > 0)")
        total = self.nhiddens * self.nlayers if self.nhiddens else 0
        if self.nhiddens2 and not (self.nlayers == 2 and self.nhiddens2 < total):
            raise ValueError(
                f"nhiddens2 = {self.nhiddens2}: the second of two hidden layers (nlayers = 2), "
                f"fewer than the {total} hidden units in all"
            )
        if total == 0:
            layers = []
        elif self.nhiddens2:
            layers = [total - self.nhiddens2, self.nhiddens2]
        else:
            layers = [self.nhiddens] * max(self.nlayers, 1)
        self._nh = sum(layers)
        self.nneurons = self.ninputs + self._nh + self.noutputs
        blocks = _blocks(self.architecture, self.ninputs, layers, self.noutputs)
        self._block = np.array(blocks, dtype=np.intp)
        self._nblocks = len(blocks)
        hidden_kind = 3 if self.architecture == 3 else self.afunction
        types = [0] * self.ninputs + [hidden_kind] * self._nh + [self.out_type] * self.noutputs
        self._ntype = np.array(types, dtype=np.intc)
        chunk = (self._nh + self.noutputs) if self.bias else 0
        for kind, _, npost, _, npre in blocks:
            chunk += npost * npre * (4 if kind == _LSTM else 1 if kind == _CONNECT else 0)
        self._logstd_start = chunk
        if self.action_noise == 2:
            chunk += self.noutputs
        self.chunk = chunk
        self.nparams = chunk * (self.nnetworks if self.heterogeneous else 1)
        self._params = np.zeros(self.nparams, dtype=np.float64)
        self._act = np.zeros((self.nnetworks, self.nneurons), dtype=np.float64)
        self._cell = np.zeros((self.nnetworks, self.nneurons), dtype=np.float64)
        self._netin = np.zeros(self.nneurons, dtype=np.float64)
        self._gates = np.zeros((max(self.nneurons, 1), 4), dtype=np.float64)
        self._mean = np.zeros(self.ninputs, dtype=np.float64)
        self._std = np.ones(self.ninputs, dtype=np.float64)
        self._sum = np.zeros(self.ninputs, dtype=np.float64)
        self._sumsq = np.zeros(self.ninputs, dtype=np.float64)
        self._collect = False
        self.reset_normalization()
        self._noise = np.zeros(<int>_NOISE_BLOCK, dtype=np.float64)
        self.seed(seed)

    @property
    def blocks(self):
        """The blocks (kind, post, npost, pre, npre) in the order they run: kind 0 connects,
        1 updates activations, 2 runs LSTM units."""
        return [tuple(int(x) for x in row) for row in np.asarray(self._block)]

    # ------------------------------------------------------------------ genotype
    def set_genotype(self, g):
        cdef double[::1] src = _as_vector("genotype", g, self.nparams)
        self._params[:] = src

    def get_genotype(self):
        return np.asarray(self._params).copy()

    def init_weights(self, seed):
        """Draw a fresh genotype, install it and return it: biases 0; per connection
        block, ``winit`` 0 xavier (gaussian of std ``sqrt(2/(fan_in + npost))``, the fan-in
        counting every block that feeds the same units, as evonet does), 1 norm-incoming
        (each receiving unit's incoming weights, per gate for LSTM units, scaled to norm 1,
        or 0.01 for the outputs when ``out_type = 3``), 2 uniform in [-wrange, wrange]; the
        log-stds of ``action_noise = 2`` start at 0."""
        rng = np.random.default_rng(seed)
        g = np.zeros(self.nparams, dtype=np.float64)
        blocks = self.blocks
        fan_in = {}
        for kind, post, npost, pre, npre in blocks:
            if kind != _UPDATE:
                fan_in[(post, npost)] = fan_in.get((post, npost), 0) + npre
        for n in range(self.nnetworks if self.heterogeneous else 1):
            pos = n * self.chunk + ((self._nh + self.noutputs) if self.bias else 0)
            for kind, post, npost, pre, npre in blocks:
                if kind == _UPDATE:
                    continue
                gates = 4 if kind == _LSTM else 1
                shape = (npost, gates, npre)
                if self.winit == 0:
                    std = sqrt(2.0 / (fan_in[(post, npost)] + npost))
                    w = rng.normal(0.0, std, size=shape)
                elif self.winit == 1:
                    w = rng.normal(0.0, 1.0, size=shape)
                    outputs = post == self.ninputs + self._nh
                    target = 0.01 if (outputs and self.out_type == 3) else 1.0
                    w *= target / np.sqrt(np.sum(w * w, axis=2, keepdims=True))
                else:
                    w = rng.uniform(-self.wrange, self.wrange, size=shape)
                g[pos:pos + w.size] = w.ravel()
                pos += w.size
        np.asarray(self._params)[:] = g
        return g

    # ------------------------------------------------------------------ state and noise
    def reset(self):
        """evonet's resetNet: every activation and LSTM cell back to 0."""
        self.c_reset()

    cdef int c_reset(self) except -1:
        cdef Py_ssize_t n, i
        for n in range(self.nnetworks):
            for i in range(self.nneurons):
                self._act[n, i] = 0.0
                self._cell[n, i] = 0.0
        return 0

    def seed(self, seed):
        self._rng = None  # made when the noise first needs it (as Evonet's)
        self._rng_seed = seed
        self._noisepos = _NOISE_BLOCK

    cdef inline double _gauss(self):
        if self._noisepos >= _NOISE_BLOCK:
            if self._rng is None:
                self._rng = np.random.default_rng(self._rng_seed)
            self._noise = self._rng.standard_normal(<int>_NOISE_BLOCK)
            self._noisepos = 0
        self._noisepos += 1
        return self._noise[self._noisepos - 1]

    # ------------------------------------------------------------------ activation
    def activate(self, obs):
        """One step of every network on ``obs`` (float32, ``nnetworks * ninputs`` values:
        each network's inputs in turn); returns the outputs (float32, ``nnetworks *
        noutputs``)."""
        cdef cnp.ndarray arr = _as_input(obs, self.nnetworks * self.ninputs)
        cdef cnp.npy_intp dims = self.nnetworks * self.noutputs
        cdef cnp.ndarray out = cnp.PyArray_EMPTY(1, &dims, cnp.NPY_FLOAT32, 0)
        cdef const float *x = <const float *>cnp.PyArray_DATA(arr)
        cdef float *y = <float *>cnp.PyArray_DATA(out)
        cdef int n
        for n in range(self.nnetworks):
            self._step(n, x + n * self.ninputs, y + n * self.noutputs)
        return out

    cdef int c_activate(self, const float *x, float *out) except -1:
        cdef int n
        for n in range(self.nnetworks):
            self._step(n, x + n * self.ninputs, out + n * self.noutputs)
        return 0

    cdef void _step(self, int n, const float *x, float *out):
        cdef double *act = &self._act[n, 0]
        cdef double *cell = &self._cell[n, 0]
        cdef double *net = &self._netin[0]
        cdef const double *p0 = &self._params[0] + (n * self.chunk if self.heterogeneous else 0)
        cdef const double *p = p0
        cdef const double *a
        cdef double *gs
        cdef Py_ssize_t i, j, t, g, b, kind, post, npost, pre, npre, nin = self.ninputs
        cdef Py_ssize_t h = self.ninputs + self._nh
        cdef double v, s, prev, s0_, s1_, s2_, s3_
        cdef int nt
        # inputs: statistics from the raw values, then normalised and clipped (in single
        # precision, as evonet holds them)
        for i in range(nin):
            v = x[i]
            if v - v != 0.0:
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
            net[i] = <float>v  # the update block copies it into the activation
        if self._collect:
            self._count += 1.0
        for i in range(nin, self.nneurons):
            net[i] = 0.0
        if self.bias:
            for i in range(nin, self.nneurons):
                net[i] = p[0]
                p += 1
        for b in range(self._nblocks):
            kind = self._block[b, 0]
            post = self._block[b, 1]
            npost = self._block[b, 2]
            pre = self._block[b, 3]
            npre = self._block[b, 4]
            if kind == _CONNECT:
                a = act + pre
                # four receiving units at a time: four independent sums keep the FPU busy,
                # each unit's sum still added in its own order (the same numbers)
                t = 0
                while t + 4 <= npost:
                    s0_ = net[post + t]
                    s1_ = net[post + t + 1]
                    s2_ = net[post + t + 2]
                    s3_ = net[post + t + 3]
                    for i in range(npre):
                        v = a[i]
                        s0_ += v * p[i]
                        s1_ += v * p[npre + i]
                        s2_ += v * p[2 * npre + i]
                        s3_ += v * p[3 * npre + i]
                    p += 4 * npre
                    net[post + t] = s0_
                    net[post + t + 1] = s1_
                    net[post + t + 2] = s2_
                    net[post + t + 3] = s3_
                    t += 4
                while t < npost:
                    s = net[post + t]
                    for i in range(npre):
                        s += a[i] * p[i]
                    p += npre
                    net[post + t] = s
                    t += 1
            elif kind == _LSTM:
                a = act + pre
                gs = &self._gates[0, 0]
                # first every unit's four gate sums (each in its own order), then every
                # unit's activation: the units' exp calls and divisions, independent of
                # one another, overlap in the processor (the same numbers)
                for t in range(npost):
                    s0_ = 0.0
                    s1_ = 0.0
                    s2_ = 0.0
                    s3_ = 0.0
                    for i in range(npre):
                        v = a[i]
                        s0_ += v * p[i]
                        s1_ += v * p[npre + i]
                        s2_ += v * p[2 * npre + i]
                        s3_ += v * p[3 * npre + i]
                    p += 4 * npre
                    gs[4 * t] = s0_
                    gs[4 * t + 1] = s1_
                    gs[4 * t + 2] = s2_
                    gs[4 * t + 3] = s3_
                for t in range(npost):
                    prev = cell[post + t]
                    cell[post + t] = (prev * _logistic(gs[4 * t] + 1.0)
                                      + _activation(2, gs[4 * t + 3]) * _logistic(gs[4 * t + 1]))
                    net[post + t] = _activation(2, cell[post + t]) * _logistic(gs[4 * t + 2])
            else:
                for t in range(post, post + npost):
                    nt = self._ntype[t]
                    act[t] = net[t] if nt == 0 else _activation(nt, net[t])
        for j in range(self.noutputs):
            v = act[h + j]
            if self.action_noise == 1:
                v += self._gauss() * self.action_noise_range
            elif self.action_noise == 2:
                v += self._gauss() * exp(p0[self._logstd_start + j])
            out[j] = <float>v

    @property
    def neurons(self):
        """float64 (nnetworks * nneurons,): every neuron's activation after the last
        :meth:`activate`, network after network, evonet's order in each (inputs as the
        network saw them, hidden units, outputs before any action noise)."""
        return np.array(self._act, dtype=np.float64).ravel()

    # ------------------------------------------------------------------ normalisation
    @property
    def normalization(self):
        return np.concatenate([np.asarray(self._mean), np.asarray(self._std)])

    def set_normalization(self, v):
        arr = _as_vector("normalization vector", v, 2 * self.ninputs)
        std = arr[self.ninputs:]
        if np.any(std <= 0.0):
            raise ValueError("normalization vector: standard deviations must be > 0")
        np.asarray(self._mean)[:] = arr[:self.ninputs]
        np.asarray(self._std)[:] = std

    def collect_normalization(self, flag):
        self._collect = bool(flag)

    def update_normalization(self):
        cdef Py_ssize_t i
        cdef double m
        for i in range(self.ninputs):
            m = self._sum[i] / self._count
            self._mean[i] = m
            self._std[i] = sqrt(max(self._sumsq[i] / self._count - m * m, 0.01))

    def clear_normalization_data(self):
        self._count = 0.0
        self._sum[:] = 0.0
        self._sumsq[:] = 0.0

    def reset_normalization(self):
        self._count = 0.01
        self._sum[:] = 0.0
        self._sumsq[:] = 0.01
        self._mean[:] = 0.0
        self._std[:] = 1.0

    @property
    def normalization_data(self):
        return np.concatenate([[self._count], np.asarray(self._sum), np.asarray(self._sumsq)])

    def set_normalization_data(self, v):
        arr = _as_vector("normalization data", v, 1 + 2 * self.ninputs)
        if not arr[0] >= 0.0:
            raise ValueError("normalization data: the count must be >= 0")
        self._count = arr[0]
        np.asarray(self._sum)[:] = arr[1:1 + self.ninputs]
        np.asarray(self._sumsq)[:] = arr[1 + self.ninputs:]

    def __repr__(self):
        return (f"BlockNet({self.ninputs}, {self.nhiddens}, {self.noutputs}, "
                f"architecture={self.architecture}, nlayers={self.nlayers}, "
                f"nhiddens2={self.nhiddens2}, nnetworks={self.nnetworks}, "
                f"heterogeneous={self.heterogeneous}, nparams={self.nparams})")
