#!/usr/bin/env python3
"""Speed of net.PyEvonet.updateNet: calls per second from Python, and steps per second of
the C++ loop alone (updateNetRepeated), for the sizes the project has targets for.

The original library did 2.4M calls/s (4-10-2 FF), 557k (6-10-1 LSTM) and 273k (28-50-8 FF)
on the reference machine, one core; targets: no slower, 2x, 2x.
Usage: python3 tests/bench/bench_evonet.py [seconds per measurement]
"""
import sys
import time

import numpy as np

import net

# name: (ninputs, nhiddens, noutputs, netType, calls/s of the original)
CASES = {
    "4-10-2 FF": (4, 10, 2, 0, 2.4e6),
    "6-10-1 LSTM": (6, 10, 1, 3, 557e3),
    "28-50-8 FF": (28, 50, 8, 0, 273e3),
}
TARGET = {"4-10-2 FF": 1.0, "6-10-1 LSTM": 2.0, "28-50-8 FF": 2.0}


def build(nin, nhid, nout, net_type):
    # tanh hidden, linear outputs, bias, xavier init: the policies' usual setting
    n = net.PyEvonet(1, 0, nin, nhid, nout, 1, 0, 1, net_type, 2, 3, 0, 0, 0, 0, 0.0, 0.0,
                     1, -1.0, 1.0)
    buffers = (np.zeros(n.computeParameters()), np.random.default_rng(0).uniform(
        -1, 1, nin).astype(np.float32), np.zeros(nout, np.float32), np.zeros(n.nneurons()))
    n.copyGenotype(buffers[0])
    n.copyInput(buffers[1])
    n.copyOutput(buffers[2])
    n.copyNeuronact(buffers[3])
    n.seed(1)
    n.initWeights()
    return n, buffers


def rate(fn, seconds):
    """Calls per second of fn(k) (k calls), best of 3 runs of about seconds/3 each.

    CPU time of this thread, so that other processes sharing the cores do not count.
    """
    calls = 1000
    while True:                                    # calibrate: a run of >= 50 ms
        t = time.thread_time()
        fn(calls)
        elapsed = time.thread_time() - t
        if elapsed > 0.05:
            break
        calls *= 4
    reps = max(1, int(calls * (seconds / 3) / elapsed))
    best = 0.0
    for _ in range(3):
        t = time.thread_time()
        fn(reps)
        best = max(best, reps / (time.thread_time() - t))
    return best


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 1.5
    print(f"{'network':<14}{'python calls/s':>16}{'C++ loop steps/s':>18}"
          f"{'original':>12}{'ratio':>8}{'target':>8}")
    for name, (nin, nhid, nout, net_type, original) in CASES.items():
        n, buffers = build(nin, nhid, nout, net_type)
        update = n.updateNet

        def python_loop(k, update=update):
            for _ in range(k):
                update()

        py = rate(python_loop, seconds)
        cpp = rate(n.updateNetRepeated, seconds)
        ratio = py / original
        ok = "ok" if ratio >= TARGET[name] * 0.97 else "MISS"
        print(f"{name:<14}{py:>16,.0f}{cpp:>18,.0f}{original:>12,.0f}{ratio:>8.2f}"
              f"{TARGET[name]:>7.1f}x {ok}")


if __name__ == "__main__":
    main()
