"""evorobotpy2.net against evonet's recordings, and its own contract."""

from pathlib import Path

import numpy as np
import pytest

from evorobotpy2.net import Evonet

DATA = Path(__file__).resolve().parent / "data"

RECORDINGS = sorted((DATA / "net").glob("net_*.npz"))


def net_from_recording(d, **extra):
    return Evonet(
        int(d["ninputs"]),
        int(d["nhiddens"]),
        int(d["noutputs"]),
        nlayers=int(d["nlayers"]),
        bias=int(d["bias"]),
        afunction=int(d["afunction"]),
        out_type=int(d["out_type"]),
        normalize=int(d["normalize"]),
        clip=int(d["clip"]),
        **extra,
    )


@pytest.mark.parametrize("path", RECORDINGS, ids=lambda p: p.stem)
def test_outputs_match_evonet_recordings(path):
    d = np.load(path)
    net = net_from_recording(d)
    assert net.nparams == int(d["nparams"])
    net.set_genotype(d["genotype"])
    if "normvector" in d.files:
        net.set_normalization(d["normvector"])
    outputs = np.array([net.activate(x) for x in d["inputs"]])
    assert outputs.dtype == np.float32
    np.testing.assert_allclose(outputs, d["outputs"], atol=1e-5, rtol=0)


def test_recordings_cover_what_they_are_used_for():
    """The recordings exercise both bias settings, two hidden layers, every output type but
    binary, normalisation and clipping: the checks above are not five copies of one."""
    kinds = [
        {k: int(np.load(p)[k]) for k in ("bias", "nlayers", "out_type", "normalize", "clip")}
        for p in RECORDINGS
    ]
    assert {k["bias"] for k in kinds} == {0, 1}
    assert max(k["nlayers"] for k in kinds) == 2
    assert {k["out_type"] for k in kinds} >= {1, 2, 3}
    assert any(k["normalize"] and k["clip"] for k in kinds)


ACTIVATIONS = {
    1: lambda x: 1.0 / (1.0 + np.exp(-x)),
    2: np.tanh,
    3: lambda x: x,
    4: lambda x: np.where(x >= 0.5, 1.0, -1.0),
}


def numpy_forward(genotype, sizes, bias, afunction, out_type, x, norm=None, clip=False):
    """The documented layout computed with numpy: the biases of every hidden and output
    unit first (layer by layer), then each layer's weights, receiving unit by receiving
    unit; inputs normalised, clipped to [-5, 5] and held in float32."""
    x = np.asarray(x, np.float64)
    if norm is not None:
        n = len(x)
        x = (x - norm[:n]) / norm[n:]
    if clip:
        x = np.clip(x, -5, 5)
    a = x.astype(np.float32).astype(np.float64)
    nbias = sum(sizes[1:]) if bias else 0
    biases, weights = genotype[:nbias], genotype[nbias:]
    b = w = 0
    for layer in range(1, len(sizes)):
        nrec, nsend = sizes[layer], sizes[layer - 1]
        matrix = weights[w : w + nrec * nsend].reshape(nrec, nsend)
        w += nrec * nsend
        v = matrix @ a + (biases[b : b + nrec] if bias else 0.0)
        b += nrec
        a = ACTIVATIONS[out_type if layer == len(sizes) - 1 else afunction](v)
    return a.astype(np.float32)


@pytest.mark.parametrize("nlayers", [0, 1, 2])
@pytest.mark.parametrize("bias", [0, 1])
@pytest.mark.parametrize("afunction,out_type", [(2, 3), (1, 2), (3, 1), (2, 4)])
def test_outputs_match_an_independent_numpy_forward_pass(nlayers, bias, afunction, out_type):
    rng = np.random.default_rng(100 * nlayers + 10 * bias + out_type)
    ninputs, nhiddens, noutputs = 7, 9, 3
    net = Evonet(
        ninputs,
        nhiddens if nlayers else 0,
        noutputs,
        nlayers=max(nlayers, 1),
        bias=bias,
        afunction=afunction,
        out_type=out_type,
        normalize=1,
        clip=1,
    )
    sizes = [ninputs, *[nhiddens] * nlayers, noutputs]
    genotype = rng.normal(0, 0.7, net.nparams)
    net.set_genotype(genotype)
    norm = np.concatenate([rng.normal(0, 1, ninputs), rng.uniform(0.2, 2, ninputs)])
    net.set_normalization(norm)
    xs = rng.normal(0, 3, (40, ninputs)).astype(np.float32)
    xs[0, 0] = 1e4  # far outside: clipped
    for x in xs:  # one after the other: no state carried from one call to the next
        want = numpy_forward(genotype, sizes, bias, afunction, out_type, x, norm, clip=True)
        np.testing.assert_allclose(net.activate(x), want, atol=2e-6, rtol=0)


def test_bias0_net_inputs_do_not_carry_over():
    d = np.load(DATA / "net" / "net_tanh_out_nobias.npz")
    net = net_from_recording(d)
    net.set_genotype(d["genotype"])
    x = d["inputs"][0]
    first = net.activate(x)
    for other in d["inputs"][1:20]:
        net.activate(other)
    np.testing.assert_array_equal(net.activate(x), first)


@pytest.mark.parametrize(
    "shape,bias,noise,expected",
    [
        ((15, 50, 3, 1), 1, 0, 53 + 15 * 50 + 50 * 3),
        ((15, 50, 3, 1), 0, 0, 15 * 50 + 50 * 3),
        ((8, 16, 2, 2), 1, 0, 16 + 16 + 2 + 8 * 16 + 16 * 16 + 16 * 2),
        ((15, 50, 3, 1), 1, 2, 953 + 3),
        ((4, 0, 2, 1), 1, 0, 2 + 4 * 2),
    ],
)
def test_nparams(shape, bias, noise, expected):
    ni, nh, no, nl = shape
    assert Evonet(ni, nh, no, nlayers=nl, bias=bias, action_noise=noise).nparams == expected


def test_genotype_layout_biases_first_then_weights_by_receiving_neuron():
    net = Evonet(2, 2, 1, bias=1, afunction=3, out_type=3)
    # biases h0 h1 o0, then w(h0<-x0) w(h0<-x1) w(h1<-x0) w(h1<-x1), then w(o<-h0) w(o<-h1)
    g = np.array([0.5, -1.0, 0.25, 1.0, 2.0, 3.0, 4.0, 10.0, 100.0])
    net.set_genotype(g)
    x = np.array([1.0, -1.0], dtype=np.float32)
    h0 = 0.5 + 1.0 - 2.0
    h1 = -1.0 + 3.0 - 4.0
    assert net.activate(x)[0] == pytest.approx(0.25 + 10 * h0 + 100 * h1)


def test_input_clip_and_binary_and_logistic():
    net = Evonet(1, 0, 1, bias=0, out_type=3, clip=1)
    net.set_genotype(np.array([1.0]))
    assert net.activate(np.array([100.0], np.float32))[0] == 5.0
    assert net.activate(np.array([-100.0], np.float32))[0] == -5.0
    binary = Evonet(1, 0, 1, out_type=4)
    binary.set_genotype(np.array([1.0]))
    assert binary.activate(np.array([0.5], np.float32))[0] == 1.0
    assert binary.activate(np.array([0.49], np.float32))[0] == -1.0
    logistic = Evonet(1, 0, 1, out_type=1)
    logistic.set_genotype(np.array([1.0]))
    assert logistic.activate(np.array([0.0], np.float32))[0] == pytest.approx(0.5)


def test_normalization_statistics_as_evonet_keeps_them():
    rng = np.random.default_rng(0)
    net = Evonet(3, 4, 2, normalize=1)
    xs = rng.normal([1.0, -2.0, 0.0], [2.0, 0.5, 0.01], size=(50, 3)).astype(np.float32)
    net.collect_normalization(True)
    for x in xs:
        net.activate(x)
    net.collect_normalization(False)
    net.activate(xs[0])  # not collected
    net.update_normalization()
    x64 = xs.astype(np.float64)
    count = 0.01 + len(xs)
    mean = x64.sum(0) / count
    std = np.sqrt(np.maximum((0.01 + (x64**2).sum(0)) / count - mean**2, 0.01))
    np.testing.assert_allclose(net.normalization, np.concatenate([mean, std]), rtol=1e-12)
    assert net.normalization[5] == pytest.approx(0.1)  # the 0.01 floor on the variance
    net.reset_normalization()
    np.testing.assert_array_equal(net.normalization, [0, 0, 0, 1, 1, 1])
    np.testing.assert_array_equal(net.normalization_data, [0.01, 0, 0, 0, 0.01, 0.01, 0.01])


def test_normalization_is_applied():
    net = Evonet(2, 0, 2, out_type=3, normalize=1)
    net.set_genotype(np.array([1.0, 0.0, 0.0, 1.0]))
    net.set_normalization(np.array([1.0, 2.0, 2.0, 4.0]))
    out = net.activate(np.array([3.0, 10.0], np.float32))
    np.testing.assert_allclose(out, [1.0, 2.0])


def test_init_weights_xavier_normc_uniform():
    xavier = Evonet(40, 60, 3, bias=1, winit=0)
    g = xavier.init_weights(1)
    np.testing.assert_array_equal(g[:63], 0.0)
    w1 = g[63 : 63 + 40 * 60]
    assert w1.std() == pytest.approx(np.sqrt(2 / 100), rel=0.1)
    np.testing.assert_array_equal(xavier.get_genotype(), g)

    normc = Evonet(10, 20, 3, bias=1, winit=1, out_type=3)
    g = normc.init_weights(2)
    w1 = g[23 : 23 + 200].reshape(20, 10)
    w2 = g[223:].reshape(3, 20)
    np.testing.assert_allclose(np.linalg.norm(w1, axis=1), 1.0)
    np.testing.assert_allclose(np.linalg.norm(w2, axis=1), 0.01)
    tanh_out = Evonet(10, 20, 3, bias=1, winit=1, out_type=2).init_weights(2)
    np.testing.assert_allclose(np.linalg.norm(tanh_out[223:].reshape(3, 20), axis=1), 1.0)

    uniform = Evonet(10, 20, 3, winit=2, wrange=0.3).init_weights(3)
    assert uniform.min() >= -0.3 and uniform.max() <= 0.3 and uniform.std() > 0.1

    assert not np.array_equal(Evonet(5, 5, 2).init_weights(1), Evonet(5, 5, 2).init_weights(2))
    np.testing.assert_array_equal(Evonet(5, 5, 2).init_weights(7), Evonet(5, 5, 2).init_weights(7))


def test_parametric_noise_logstds_start_at_zero_and_are_used():
    net = Evonet(3, 5, 2, bias=1, action_noise=2, out_type=3, seed=4)
    g = net.init_weights(0)
    np.testing.assert_array_equal(g[-2:], 0.0)
    zero = np.zeros(3, np.float32)
    samples = np.array([net.activate(zero) for _ in range(4000)])
    np.testing.assert_allclose(samples.std(axis=0), [1.0, 1.0], rtol=0.06)
    g[-2:] = [np.log(0.1), np.log(3.0)]
    net.set_genotype(g)
    samples = np.array([net.activate(zero) for _ in range(4000)])
    np.testing.assert_allclose(samples.std(axis=0), [0.1, 3.0], rtol=0.06)


def test_gaussian_action_noise_range_and_seeding():
    net = Evonet(3, 5, 2, bias=1, action_noise=1, action_noise_range=0.01, out_type=3)
    net.init_weights(0)
    x = np.ones(3, np.float32)
    clean = Evonet(3, 5, 2, bias=1, out_type=3)
    clean.set_genotype(net.get_genotype())
    net.seed(11)
    a = np.array([net.activate(x) for _ in range(3000)])
    assert (a - clean.activate(x)).std() == pytest.approx(0.01, rel=0.06)
    net.seed(11)
    b = np.array([net.activate(x) for _ in range(3000)])
    np.testing.assert_array_equal(a, b)
    net.seed(12)
    assert not np.array_equal(a[:10], np.array([net.activate(x) for _ in range(10)]))


def test_bad_arguments_raise_clear_errors():
    with pytest.raises(ValueError, match="afunction"):
        Evonet(3, 5, 2, afunction=7)
    with pytest.raises(TypeError, match="ninputs"):
        Evonet(3.5, 5, 2)
    with pytest.raises(ValueError, match="ninputs"):
        Evonet(0, 5, 2)
    net = Evonet(3, 5, 2)
    with pytest.raises(ValueError, match=r"genotype must have shape \(25,\)"):
        net.set_genotype(np.zeros(31))
    with pytest.raises(TypeError, match="genotype"):
        net.set_genotype("abc")
    with pytest.raises(ValueError, match=r"observation must have shape \(3,\)"):
        net.activate(np.zeros(4, np.float32))
    with pytest.raises(ValueError, match="standard deviations"):
        net.set_normalization(np.zeros(6))
    # Other dtypes and lists are converted, not refused.
    net.set_genotype(np.zeros(25))
    np.testing.assert_array_equal(net.activate([1, 2, 3]), net.activate(np.ones(3) * [1, 2, 3]))


def test_nonfinite_inputs_are_counted():
    net = Evonet(2, 2, 1)
    assert net.nonfinite_inputs == 0
    net.activate(np.array([np.nan, 1.0], np.float32))
    net.activate(np.array([np.inf, 1.0], np.float32))
    assert net.nonfinite_inputs == 2
