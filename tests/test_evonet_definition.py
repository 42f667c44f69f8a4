"""A network by named fields: PyEvonet(**keywords) over the defaults of the C++ definition
(evo::EvonetDef), beside the reference's 20 positional arguments, giving the same network."""
import numpy as np
import pytest

import net
from evonet_support import DEFAULTS


def outputs(n, steps=20, seed=3):
    """Actions and activations of `n` over a few steps of fixed random inputs and weights."""
    rng = np.random.default_rng(seed)
    genotype = rng.normal(0.0, 1.0, n.computeParameters())
    obs = np.zeros(n.ninputs() * n.nnetworks(), np.float32)
    act = np.zeros(n.noutputs() * n.nnetworks(), np.float32)
    neu = np.zeros(n.nneurons() * n.nnetworks())
    n.copyGenotype(genotype), n.copyInput(obs), n.copyOutput(act), n.copyNeuronact(neu)
    n.seed(5)
    n.resetNet()
    out = []
    for _ in range(steps):
        obs[:] = rng.uniform(-2, 2, obs.size)
        n.updateNet()
        out.append(np.concatenate([act, neu]))
    return np.concatenate(out)


def test_defaults_are_the_policy_section_defaults_and_in_constructor_order():
    d = net.NETWORK_DEFAULTS
    assert list(d) == list(DEFAULTS)     # the reference constructor's order
    assert (d["nnetworks"], d["nhiddens"], d["nlayers"], d["bias"], d["netType"]) == (1, 50, 1, 0, 0)
    assert (d["actFunct"], d["outType"], d["wInit"], d["randAct"], d["nbins"]) == (2, 2, 0, 0, 1)
    assert (d["randActR"], d["wrange"], d["low"], d["high"]) == (0.01, 1.0, -1.0, 1.0)


def test_keywords_build_the_network_the_20_arguments_build():
    keywords = dict(ninputs=3, nhiddens=10, noutputs=1, bias=1, netType=3, randAct=1)
    by_name = net.PyEvonet(**keywords)
    positional = net.PyEvonet(*[dict(net.NETWORK_DEFAULTS, **keywords)[k] for k in DEFAULTS])
    assert by_name.computeParameters() == positional.computeParameters() == 541   # ErDpole's
    assert by_name.description() == positional.description()
    np.testing.assert_array_equal(outputs(by_name), outputs(positional))


def test_every_field_can_be_named():
    full = dict(DEFAULTS, nnetworks=2, heterogeneous=1, netType=2, outType=1, randAct=2,
                nbins=3, low=-2.0, high=2.0)
    a = net.PyEvonet(**full)
    b = net.PyEvonet(*full.values())
    assert a.definition() == b.definition() == full
    assert (a.nnetworks(), a.noutputs(), a.nneurons()) == (2, 2, 4 + 10 + 6)
    np.testing.assert_array_equal(outputs(a), outputs(b))
    # a definition rebuilds its network
    np.testing.assert_array_equal(outputs(net.PyEvonet(**a.definition())), outputs(b))


def test_bad_definitions_raise_one_line_errors():
    with pytest.raises(TypeError, match="nimputs"):
        net.PyEvonet(nimputs=3, noutputs=1)
    with pytest.raises(TypeError, match="ninputs has no default"):
        net.PyEvonet(noutputs=1)
    with pytest.raises(TypeError, match="noutputs has no default"):
        net.PyEvonet(ninputs=1)
    with pytest.raises(TypeError, match="not both"):
        net.PyEvonet(1, ninputs=3, noutputs=1)
    with pytest.raises(TypeError, match="20 positional"):
        net.PyEvonet(1, 0, 3)
    with pytest.raises(TypeError):
        net.PyEvonet(ninputs="three", noutputs=1)
    with pytest.raises(ValueError, match="netType"):
        net.PyEvonet(ninputs=3, noutputs=1, netType=7)
    with pytest.raises(ValueError, match="ninputs must be >= 1"):
        net.PyEvonet(ninputs=0, noutputs=1)
