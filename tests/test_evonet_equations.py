"""Outputs and activations of every architecture equal the independent NumPy model."""
import numpy as np
import pytest

from evonet_support import Rig
from numpy_evonet import NumpyEvonet

STEPS = 20
# (netType, ninputs, nhiddens, noutputs, nlayers)
ARCHITECTURES = {
    "ff-no-hidden": (0, 5, 0, 3, 1),
    "ff-1-layer": (0, 4, 10, 2, 1),
    "ff-2-layers": (0, 6, 7, 3, 2),
    "ff-3-layers": (0, 3, 12, 2, 3),
    "recurrent": (1, 4, 6, 2, 1),
    "fully-recurrent": (2, 4, 10, 2, 1),
    "lstm": (3, 6, 10, 1, 1),
    "lstm-wide": (3, 8, 5, 3, 1),
}
# (hidden, output) activation codes: 0 copy, 1 logistic, 2 tanh, 3 linear, 4 binary
ACTIVATIONS = [(2, 3), (1, 2), (3, 1), (4, 4), (0, 2)]


def run_both(arch, bias, acts, nnetworks=1, heterogeneous=0, seed=0):
    net_type, nin, nhid, nout, nlayers = ARCHITECTURES[arch]
    rig = Rig(nnetworks=nnetworks, heterogeneous=heterogeneous, ninputs=nin, nhiddens=nhid,
              noutputs=nout, nlayers=nlayers, bias=bias, netType=net_type,
              actFunct=acts[0], outType=acts[1])
    rng = np.random.default_rng(seed)
    # scale ~1/sqrt(fan-in): tanh units vary, linear recurrent units stay moderate
    rig.genotype[:] = rng.normal(0.0, 1.2 / np.sqrt(nin + nhid + nout), rig.genotype.size)
    models = [NumpyEvonet(nin, nhid, nout, net_type, acts[0], acts[1], bias, nlayers)
              for _ in range(nnetworks)]
    nsingle = models[0].nparams()
    assert rig.genotype.size == nsingle * (nnetworks if heterogeneous else 1)
    rig.net.resetNet()
    for _ in range(STEPS):
        obs = rng.uniform(-2.0, 2.0, nin * nnetworks).astype(np.float32)
        actions, activations = rig.step(obs)
        for n, model in enumerate(models):
            params = rig.genotype[n * nsingle:(n + 1) * nsingle] if heterogeneous else rig.genotype
            expected = model.step(params, obs[n * nin:(n + 1) * nin])
            got = activations[n * rig.nneurons:(n + 1) * rig.nneurons]
            # rtol only matters for unbounded (linear recurrent) units that grow large
            np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-6)
            np.testing.assert_allclose(actions[n * nout:(n + 1) * nout], expected[-nout:],
                                       rtol=1e-6, atol=1e-6)   # actions are float32


@pytest.mark.parametrize("arch", list(ARCHITECTURES))
@pytest.mark.parametrize("bias", [1, 0])
@pytest.mark.parametrize("acts", ACTIVATIONS)
def test_single_network_matches_numpy(arch, bias, acts):
    run_both(arch, bias, acts)


@pytest.mark.parametrize("arch", list(ARCHITECTURES))
@pytest.mark.parametrize("heterogeneous", [0, 1])
def test_several_networks_match_numpy(arch, heterogeneous):
    run_both(arch, 1, (2, 3), nnetworks=3, heterogeneous=heterogeneous, seed=7)


def test_reset_restarts_the_recurrent_state():
    rig = Rig(ninputs=3, nhiddens=4, noutputs=2, netType=3)
    rig.genotype[:] = np.random.default_rng(1).normal(0, 1, rig.genotype.size)
    obs = np.array([0.5, -1.0, 2.0], dtype=np.float32)
    first = rig.step(obs)[1]
    assert not np.array_equal(rig.step(obs)[1], first)   # cell state carried over
    rig.net.resetNet()
    assert np.all(rig.neuronact == 0.0)
    np.testing.assert_array_equal(rig.step(obs)[1], first)


def test_tanh_saturates_exactly_beyond_ten():
    rig = Rig(ninputs=1, nhiddens=0, noutputs=3, bias=1, outType=2)
    # output k: bias b_k, weight w_k; input 1 -> net input b_k + w_k
    rig.genotype[:] = [0.0, 0.0, 0.0, 10.5, -11.0, 4.0]
    _, act = rig.step([1.0])
    assert act[1] == 1.0 and act[2] == -1.0
    e = np.exp(-8.0)
    assert act[3] == pytest.approx((1 - e) / (1 + e), abs=1e-15)


def test_binary_threshold_is_half():
    rig = Rig(ninputs=1, nhiddens=0, noutputs=3, bias=1, outType=4)
    rig.genotype[:] = [0.5, 0.4999, -3.0, 0.0, 0.0, 0.0]
    actions, _ = rig.step([0.0])
    np.testing.assert_array_equal(actions, [1.0, -1.0, -1.0])


def test_without_bias_net_inputs_restart_every_step():
    # A constant input must give a constant output from a feed-forward network.
    rig = Rig(ninputs=2, nhiddens=3, noutputs=1, bias=0, netType=0, actFunct=3, outType=3)
    rig.genotype[:] = np.arange(1, rig.genotype.size + 1) / 10.0
    outs = [rig.step([1.0, 2.0])[0][0] for _ in range(5)]
    assert outs == [outs[0]] * 5
    # h = [0.1*1+0.2*2, 0.3+0.8, 0.5+1.2] = [0.5, 1.1, 1.7]; o = 0.7*0.5+0.8*1.1+0.9*1.7
    assert outs[0] == pytest.approx(0.35 + 0.88 + 1.53, abs=1e-6)


@pytest.mark.parametrize("out_type", [1, 2])
def test_activation_functions_over_a_wide_range(out_type):
    # 401 outputs of a 1-input linear layer: net input = weight, from -60 to 60
    net_inputs = np.linspace(-60.0, 60.0, 401)
    rig = Rig(ninputs=1, nhiddens=0, noutputs=net_inputs.size, bias=0, outType=out_type)
    rig.genotype[:] = net_inputs
    _, act = rig.step([1.0])
    if out_type == 1:
        expected = 1.0 / (1.0 + np.exp(-net_inputs))
    else:
        e = np.exp(-2.0 * net_inputs)
        expected = np.where(np.abs(net_inputs) > 10, np.sign(net_inputs), (1 - e) / (1 + e))
    np.testing.assert_allclose(act[1:], expected, rtol=1e-14, atol=1e-300)
