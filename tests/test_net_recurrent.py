"""evonet's recurrent architectures, two hidden layers of different sizes and two networks
at once (:class:`evorobotpy2.net.BlockNet`), against the recordings of evorobotpy2's own
compiled evonet in ``tests/data/net`` (copied from the project's conformance set): each
is a sequence of inputs, the network reset before the steps listed in
``reset_before_step`` and its state carried in between; outputs within 1e-5."""

from pathlib import Path

import numpy as np
import pytest

from evorobotpy2.net import BlockNet

DATA = Path(__file__).resolve().parent / "data" / "net"
SEQUENCES = sorted(
    p
    for p in DATA.glob("*.npz")
    if not p.name.startswith("net_")  # the feedforward recordings: tests/test_net.py
)


def _net(d) -> BlockNet:
    get = lambda k, default=0: int(d[k]) if k in d.files else default  # noqa: E731
    return BlockNet(
        get("ninputs"),
        get("nhiddens"),
        get("noutputs"),
        architecture=get("architecture"),
        nlayers=get("nlayers", 1),
        nhiddens2=get("nhiddens2"),
        nnetworks=get("nrobots", 1),
        heterogeneous=get("heterogeneous"),
        bias=get("bias"),
        afunction=get("afunction", 2),
        out_type=get("out_type", 2),
    )


# evonet never clears the net inputs when bias = 0: an output unit's net input then keeps
# adding up from step to step (resetNet does not clear it either). That defect is fixed
# here, so this recording, made with it, is compared through it (below).
CARRIES_OVER = {"lstm_arch3_tanh_nobias"}


def _run(path) -> tuple[np.ndarray, np.lib.npyio.NpzFile]:
    d = np.load(path)
    net = _net(d)
    assert net.nparams == int(d["nparams"])
    net.set_genotype(d["genotype"])
    resets = set(int(s) for s in d["reset_before_step"])
    got = []
    for step, x in enumerate(d["inputs"]):
        if step in resets:
            net.reset()
        got.append(net.activate(x))
    return np.array(got), d


@pytest.mark.parametrize(
    "path", [p for p in SEQUENCES if p.stem not in CARRIES_OVER], ids=lambda p: p.stem
)
def test_sequences_match_evonet_recordings(path):
    got, d = _run(path)
    np.testing.assert_allclose(got, d["outputs"], atol=1e-5, rtol=0)


def test_without_biases_the_net_inputs_start_from_zero_at_every_step():
    """The LSTM network without biases and with linear outputs: evonet's recorded outputs
    are the running sums of the correct ones (its output net inputs were never cleared),
    so their step-to-step increments are exactly what this network gives; the first step,
    before anything carried over, matches as it is."""
    got, d = _run(DATA / "lstm_arch3_tanh_nobias.npz")
    assert int(d["bias"]) == 0 and int(d["out_type"]) == 3
    recorded = d["outputs"]
    np.testing.assert_allclose(got[0], recorded[0], atol=1e-5, rtol=0)
    increments = np.diff(recorded, axis=0, prepend=np.zeros((1, recorded.shape[1])))
    np.testing.assert_allclose(got, increments, atol=1e-5, rtol=0)
    assert np.abs(got - recorded).max() > 1.0  # the defect is large; it is not copied


def test_the_recordings_cover_every_architecture_and_team():
    seen = {
        (
            int(np.load(p).get("architecture", 0)),
            int(np.load(p)["nrobots"]) if "nrobots" in np.load(p).files else 1,
        )
        for p in SEQUENCES
    }
    assert {(1, 1), (2, 1), (3, 1), (0, 1), (0, 2), (3, 2)} <= seen
    assert len(SEQUENCES) == 9


def test_state_carries_until_reset_and_a_reset_replays_the_sequence():
    net = BlockNet(3, 4, 2, architecture=1, bias=1)
    net.init_weights(1)
    xs = np.random.default_rng(0).normal(size=(5, 3)).astype(np.float32)
    first = [net.activate(x) for x in xs]
    assert not np.allclose(first[0], net.activate(xs[0]))  # the state changed the answer
    net.reset()
    np.testing.assert_array_equal(np.array(first), np.array([net.activate(x) for x in xs]))


def test_homogeneous_networks_share_one_parameter_set_and_heterogeneous_hold_one_each():
    one = BlockNet(4, 5, 2, architecture=3)
    same = BlockNet(4, 5, 2, architecture=3, nnetworks=2)
    each = BlockNet(4, 5, 2, architecture=3, nnetworks=2, heterogeneous=1)
    assert same.nparams == one.nparams and each.nparams == 2 * one.nparams
    g = one.init_weights(3)
    same.set_genotype(g)
    each.set_genotype(np.concatenate([g, -g]))
    x = np.arange(4, dtype=np.float32) / 4
    y = one.activate(x)
    np.testing.assert_array_equal(same.activate(np.concatenate([x, x])), np.concatenate([y, y]))
    both = each.activate(np.concatenate([x, x]))
    np.testing.assert_array_equal(both[:2], y)
    assert not np.allclose(both[2:], y)


def test_two_layers_of_different_sizes_follow_evonets_hidden_total():
    net = BlockNet(5, 16, 1, nlayers=2, nhiddens2=6, bias=1)
    # 32 hidden units in all (16 per layer x 2): 26 in the first layer, 6 in the second
    assert [b[2] for b in net.blocks if b[0] == 1] == [5, 26, 6, 1]
    assert net.nparams == 33 + 5 * 26 + 26 * 6 + 6


def test_init_weights_every_mode_fills_every_weight():
    for winit in (0, 1, 2):
        net = BlockNet(4, 6, 2, architecture=3, bias=1, winit=winit, action_noise=2)
        g = net.init_weights(7)
        biases, weights, logstds = g[:8], g[8:-2], g[-2:]
        assert not biases.any() and not logstds.any()
        assert np.count_nonzero(weights) == weights.size
        if winit == 1:  # each unit's gate weights have norm 1 (LSTM) then the outputs'
            lstm = weights[: 6 * 4 * 10].reshape(6, 4, 10)
            np.testing.assert_allclose(np.linalg.norm(lstm, axis=2), 1.0)


def test_bad_shapes_are_clear_errors():
    with pytest.raises(ValueError, match="one hidden layer"):
        BlockNet(3, 4, 2, architecture=1, nlayers=2)
    with pytest.raises(ValueError, match="nhiddens2 = 6: the second of two hidden layers"):
        BlockNet(3, 4, 2, nhiddens2=6)
    with pytest.raises(ValueError, match="needs hidden units"):
        BlockNet(3, 0, 2, architecture=3)
    with pytest.raises(ValueError, match="observation must have shape \\(6,\\)"):
        BlockNet(3, 4, 2, nnetworks=2).activate(np.zeros(3, np.float32))


LSTM_INI = """
[EXP]
environment = CartPole-v1

[ALGO]
maxmsteps = 0.02
sampleSize = 6

[POLICY]
nhiddens = 5
architecture = {architecture}
bias = 1
maxsteps = 300
"""


@pytest.mark.parametrize("architecture", [1, 2, 3])
def test_a_recurrent_policy_trains_to_the_same_files_twice_and_replays(
    architecture, write_ini, es, tmp_path
):
    ini = write_ini(LSTM_INI.format(architecture=architecture))
    for out in ("a", "b"):
        proc = es("-f", ini, "-s", 2, "-o", tmp_path / out)
        assert proc.returncode == 0, proc.stderr
    for name in ("statS2.npy", "bestgS2.npy", "S2.fit"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    replay = es("-t", tmp_path / "a" / "bestgS2.npy")
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout


def test_an_impossible_network_is_a_clear_ini_error(write_ini, es):
    ini = write_ini(LSTM_INI.format(architecture=3) + "nlayers = 2\n")
    proc = es("-f", ini)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "[POLICY]: architecture 3 (LSTM) has one hidden layer, got nlayers = 2" in proc.stderr
    two = write_ini(LSTM_INI.format(architecture=0) + "nrobots = 2\n", "two.ini")
    proc = es("-f", two)
    assert (
        proc.returncode == 2 and "[POLICY] nrobots = 2: the environment CartPole-v1" in proc.stderr
    )
