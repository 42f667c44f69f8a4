"""Shared helpers for the evonet tests: build a PyEvonet by keyword and register buffers."""
import numpy as np

import net

# The reference's 20 positional constructor arguments, in order, with test defaults.
DEFAULTS = dict(nnetworks=1, heterogeneous=0, ninputs=4, nhiddens=10, noutputs=2, nlayers=1,
                nhiddens2=0, bias=1, netType=0, actFunct=2, outType=3, wInit=0, clip=0,
                normalize=0, randAct=0, randActR=0.01, wrange=1.0, nbins=1, low=-1.0, high=1.0)


def make_net(**kwargs):
    unknown = set(kwargs) - set(DEFAULTS)
    assert not unknown, unknown
    args = {**DEFAULTS, **kwargs}
    return net.PyEvonet(*[args[k] for k in DEFAULTS]), args


class Rig:
    """A network with every buffer allocated at its documented size and registered."""

    def __init__(self, **kwargs):
        self.net, self.args = make_net(**kwargs)
        a = self.args
        nn = a["nnetworks"]
        self.nneurons = a["ninputs"] + a["nhiddens"] + a["noutputs"] * max(a["nbins"], 1)
        self.genotype = np.zeros(self.net.computeParameters())
        self.obs = np.zeros(a["ninputs"] * nn, dtype=np.float32)
        self.act = np.zeros(a["noutputs"] * nn, dtype=np.float32)
        self.neuronact = np.zeros(self.nneurons * nn)
        self.normvec = np.zeros(2 * a["ninputs"])
        self.net.copyGenotype(self.genotype)
        self.net.copyInput(self.obs)
        self.net.copyOutput(self.act)
        self.net.copyNeuronact(self.neuronact)
        self.net.copyNormalization(self.normvec)

    def step(self, obs):
        self.obs[:] = obs
        self.net.updateNet()
        return self.act.copy(), self.neuronact.copy()
