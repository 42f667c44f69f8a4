"""Parameter counts: the formula of the spec and the genotypes shipped with the original."""
import pytest

from evonet_support import make_net


def formula(I, H, O, net_type, bias, rand_act=0, nbins=1, nnetworks=1, heterogeneous=0,
            layers=(None,)):
    O = O * nbins
    if net_type == 0:
        sizes = [I] + ([H] if H and layers == (None,) else [m for m in layers if m]) + [O]
        weights = sum(a * b for a, b in zip(sizes[1:], sizes[:-1], strict=True))
    elif net_type == 1:
        weights = H * I + H * H + O * H + O * O
    elif net_type == 2:
        weights = (H + O) * (I + H + O)
    else:
        weights = 4 * H * (I + H) + O * H
    single = bias * (H + O) + weights + (O if rand_act == 2 else 0)
    return single * (nnetworks if heterogeneous else 1)


@pytest.mark.parametrize("net_type", [0, 1, 2, 3])
@pytest.mark.parametrize("bias", [0, 1])
@pytest.mark.parametrize("rand_act", [0, 1, 2])
@pytest.mark.parametrize("sizes", [(4, 10, 2), (7, 0, 3), (3, 5, 1)])
def test_count_matches_formula(net_type, bias, rand_act, sizes):
    I, H, O = sizes
    n, _ = make_net(ninputs=I, nhiddens=H, noutputs=O, netType=net_type, bias=bias,
                    randAct=rand_act)
    assert n.computeParameters() == formula(I, H, O, net_type, bias, rand_act)


def test_counts_with_networks_bins_and_layers():
    n, _ = make_net(nnetworks=3, heterogeneous=1, ninputs=4, nhiddens=6, noutputs=2)
    assert n.computeParameters() == 3 * formula(4, 6, 2, 0, 1)
    n, _ = make_net(nnetworks=3, heterogeneous=0, ninputs=4, nhiddens=6, noutputs=2)
    assert n.computeParameters() == formula(4, 6, 2, 0, 1)
    n, _ = make_net(ninputs=4, nhiddens=6, noutputs=2, nbins=5)
    assert n.computeParameters() == formula(4, 6, 2, 0, 1, nbins=5)
    assert n.nneurons() == 4 + 6 + 10 and n.noutputs() == 2
    n, _ = make_net(ninputs=4, nhiddens=7, noutputs=2, nlayers=2)   # layers 4 and 3
    assert n.computeParameters() == 9 + 4 * 4 + 3 * 4 + 2 * 3


@pytest.mark.parametrize("kwargs,expected", [
    (dict(ninputs=3, nhiddens=10, noutputs=1, netType=3, bias=1), 541),            # ErDpole
    (dict(ninputs=15, nhiddens=50, noutputs=3, netType=0, bias=1), 953),           # Hopper
    (dict(ninputs=6, nhiddens=50, noutputs=3, netType=0, bias=1, randAct=2), 506),  # Acrobot
    (dict(nnetworks=2, heterogeneous=1, ninputs=24, nhiddens=25, noutputs=2, netType=3,
          bias=1), 9954),                                                           # ErPredprey
])
def test_shipped_genotype_sizes(kwargs, expected):
    n, _ = make_net(**kwargs)
    assert n.computeParameters() == expected


def test_range_fixes_and_warnings():
    with pytest.warns(UserWarning, match="nlayers"):
        n, _ = make_net(netType=1, nlayers=3, ninputs=4, nhiddens=6, noutputs=2)
    assert n.computeParameters() == formula(4, 6, 2, 1, 1)
    with pytest.warns(UserWarning, match="nbins"):
        n, _ = make_net(nbins=50, ninputs=4, nhiddens=6, noutputs=2)
    assert n.nneurons() == 12
    with pytest.warns(UserWarning, match="wInit"):
        make_net(wInit=7)
    n, _ = make_net(randAct=9, ninputs=4, nhiddens=6, noutputs=2)   # silently 0
    assert n.computeParameters() == formula(4, 6, 2, 0, 1)


@pytest.mark.parametrize("kwargs", [dict(netType=4), dict(actFunct=5), dict(outType=-1),
                                    dict(ninputs=0), dict(noutputs=0), dict(nnetworks=0),
                                    dict(nhiddens=-1)])
def test_invalid_arguments_raise(kwargs):
    with pytest.raises(ValueError):
        make_net(**kwargs)


def test_description_names_the_architecture():
    n, _ = make_net(ninputs=8, nhiddens=10, noutputs=2, netType=3, outType=2, randAct=1)
    d = n.description()
    assert d.startswith("Network 8->10->2 LSTM") and "with bias" in d and "output:tanh" in d
    n, _ = make_net(ninputs=4, nhiddens=7, noutputs=2, nlayers=2, bias=0)
    assert n.description().startswith("Network 4->4->3->2 feed-forward without bias")


def test_description_of_a_network_without_hidden_units_names_no_hidden_layer():
    n, _ = make_net(ninputs=44, nhiddens=0, noutputs=17, outType=3)
    d = n.description()
    assert d.startswith("Network 44->17 feed-forward with bias output:linear"), d
    assert "hidden" not in d
