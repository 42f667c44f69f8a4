"""An independent NumPy model of one evonet network, written from the specification.

It slices the same genotype layout into matrices and applies the equations of each
architecture with NumPy (np.tanh, matrix products), so agreement with the C++ loops
is a real check of both the layout and the arithmetic. Noise, bins and normalisation
are left to the caller: `step` takes already processed inputs and returns the
activation vector [inputs, hiddens, output neurons].
"""
import numpy as np

FEED_FORWARD, RECURRENT, FULLY_RECURRENT, LSTM = 0, 1, 2, 3


def activation(code, a):
    if code == 1:
        return sigmoid(a)
    if code == 2:
        return np.tanh(a)
    if code == 4:
        return np.where(a >= 0.5, 1.0, -1.0)
    return np.array(a, dtype=np.float64)  # 0 copy, 3 linear


def sigmoid(a):
    with np.errstate(over="ignore"):   # exp overflow -> inf -> 0, the right limit
        return 1.0 / (1.0 + np.exp(-np.asarray(a, dtype=np.float64)))


def layer_sizes(nhiddens, nlayers):
    """Hidden units split into consecutive layers, the first H % L one unit larger."""
    if nhiddens == 0:
        return []
    nlayers = min(max(nlayers, 1), nhiddens)
    return [nhiddens // nlayers + (i < nhiddens % nlayers) for i in range(nlayers)]


class NumpyEvonet:
    def __init__(self, ninputs, nhiddens, noutputs, net_type=0, act_hidden=2, act_output=3,
                 bias=1, nlayers=1, nbins=1, rand_act=0):
        self.I, self.H, self.O = ninputs, nhiddens, noutputs * nbins
        self.net_type, self.bias, self.rand_act = net_type, bias, rand_act
        self.act_hidden = 3 if net_type == LSTM else act_hidden
        self.act_output = act_output
        self.layers = layer_sizes(nhiddens, nlayers if net_type == FEED_FORWARD else 1)
        self.shapes = self._weight_shapes()
        self.reset()

    def _weight_shapes(self):
        I, H, O = self.I, self.H, self.O
        if self.net_type == FEED_FORWARD:
            sizes = [I] + self.layers + [O]
            return [(sizes[k + 1], sizes[k]) for k in range(len(sizes) - 1)]
        if self.net_type == RECURRENT:
            return [(H, I), (H, H), (O, H), (O, O)]
        if self.net_type == FULLY_RECURRENT:
            return [(H + O, I + H + O)]
        return [(H, 4, I + H), (O, H)]

    def nparams(self):
        n = self.bias * (self.H + self.O) + sum(int(np.prod(s)) for s in self.shapes)
        return n + (self.O if self.rand_act == 2 else 0)

    def split(self, params):
        """(hidden biases, output biases, [weight arrays], log-stds) of one network."""
        params = np.asarray(params, dtype=np.float64)
        pos = 0
        if self.bias:
            bh, bo = params[:self.H], params[self.H:self.H + self.O]
            pos = self.H + self.O
        else:
            bh, bo = np.zeros(self.H), np.zeros(self.O)
        weights = []
        for shape in self.shapes:
            n = int(np.prod(shape))
            weights.append(params[pos:pos + n].reshape(shape))
            pos += n
        logstd = params[pos:pos + self.O] if self.rand_act == 2 else None
        return bh, bo, weights, logstd

    def reset(self):
        self.h = np.zeros(self.H)
        self.o = np.zeros(self.O)
        self.c = np.zeros(self.H)

    def step(self, params, x):
        bh, bo, W, _ = self.split(params)
        x = np.asarray(x, dtype=np.float64)
        f, g = self.act_hidden, self.act_output
        if self.net_type == FEED_FORWARD:
            v, start = x, 0
            hidden = []
            for k, m in enumerate(self.layers):
                v = activation(f, bh[start:start + m] + W[k] @ v)
                hidden.append(v)
                start += m
            h = np.concatenate(hidden) if hidden else np.zeros(0)
            o = activation(g, bo + W[-1] @ v)
        elif self.net_type == RECURRENT:
            h = activation(f, bh + W[0] @ x + W[1] @ self.h)
            o = activation(g, bo + W[2] @ h + W[3] @ self.o)
        elif self.net_type == FULLY_RECURRENT:
            net = np.concatenate([bh, bo]) + W[0] @ np.concatenate([x, self.h, self.o])
            h = activation(f, net[:self.H])
            o = activation(g, net[self.H:])
        else:
            z = np.concatenate([x, self.h])
            gates = W[0] @ z                                   # (H, 4)
            forget = sigmoid(gates[:, 0] + 1.0)
            inp, out = sigmoid(gates[:, 1]), sigmoid(gates[:, 2])
            self.c = self.c * forget + np.tanh(gates[:, 3]) * inp
            h = np.tanh(self.c) * out                          # hidden biases unused
            o = activation(g, bo + W[1] @ h)
        self.h, self.o = h, o
        return np.concatenate([x, h, o])
