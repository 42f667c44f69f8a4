#!/usr/bin/env python3
"""Where an Er episode step goes, and the floor it cannot go below with these numbers.

For the shipped xdpole (LSTM 3-10-1) and xdiscrim (LSTM 8-10-2 with action noise)
robots: the time of a whole compiled episode step, of the network's step alone, and the
rest (physics or sensors); the operations a step needs (multiply-adds and exp calls of
the network, sin/cos and divisions of the task); and the floor: those operations at the
rate this machine's network kernels reach on wide layers (multiply-adds from a large
linear layer, exps from a wide tanh layer). ErDpole's episodes also run in lock-step
(run_episodes: four episodes' physics at once), which the last column shows.

The network's arithmetic (its dot products' order, its exp) is fixed by the requirement
that every trajectory stays bit-identical, and it is already written on four lanes: the
network step is the part of the floor that lock-step episodes do not move.

    python3 tests/bench/bench_floor.py

CPU time of this process (time.process_time); ratios are what to compare.
"""
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402

import ErDiscrim  # noqa: E402
import ErDpole  # noqa: E402
import net  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def cpu(fn, repeats=3):
    """The best CPU time of `repeats` calls of fn."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def network_ns(n, steps=200000):
    """ns per updateNet of a network with its buffers registered and fixed inputs."""
    obs = np.full(n.ninputs() * n.nnetworks(), 0.3, np.float32)
    act = np.zeros(n.noutputs() * n.nnetworks(), np.float32)
    g = np.zeros(n.computeParameters())
    n.copyGenotype(g), n.copyInput(obs), n.copyOutput(act)
    n.seed(1), n.initWeights()
    return cpu(lambda: n.updateNetRepeated(steps)) / steps * 1e9


def kernel_rates():
    """ns per multiply-add (a 200-200 linear layer) and per exp (a 1-400 tanh layer, its
    multiply-adds removed)."""
    wide = net.PyEvonet(ninputs=200, nhiddens=0, noutputs=200, outType=3, bias=1)
    mac = network_ns(wide, 20000) / (200 * 200)
    tanh = net.PyEvonet(ninputs=1, nhiddens=0, noutputs=400, outType=2, bias=1)
    exp = (network_ns(tanh, 50000) - 400 * mac) / 400
    return mac, exp


def lstm_ops(nin, nhid, nout):
    """(multiply-adds, exp calls) of an LSTM step: gates, tanh of the cells, outputs."""
    return 4 * nhid * (nin + nhid) + nout * nhid, 4 * nhid + nhid + nout


def episode_ns(task, n, maxsteps, episodes, batched=False):
    steps = 0

    def run():
        nonlocal steps
        steps = 0
        task.seed(1)
        if batched:
            steps = sum(s for _, s in task.run_episodes(n, episodes, maxsteps))
        else:
            for _ in range(episodes):
                steps += task.run_episode(n, maxsteps)[1]
    return cpu(run) / steps * 1e9


def registered(task, n, genotype, nin, nout):
    obs, act, done = np.zeros(nin, np.float32), np.zeros(nout, np.float32), np.zeros(1, np.int32)
    task.copyObs(obs), task.copyAct(act), task.copyDone(done)
    params = np.array(genotype, dtype=np.float64)
    n.copyGenotype(params), n.copyInput(obs), n.copyOutput(act)
    n.seed(1)
    return params


def main():
    mac, exp = kernel_rates()
    print(f"network kernels on this machine: {mac:.3f} ns per multiply-add, {exp:.2f} ns per exp")
    rows = []
    # xdpole
    definition = dict(ninputs=3, nhiddens=10, noutputs=1, bias=1, netType=3)
    task, n = ErDpole.PyErProblem(), net.PyEvonet(**definition)
    registered(task, n, np.load(os.path.join(ROOT, "xdpole", "bestgS1.npy")), 3, 1)
    one = episode_ns(task, n, 1000, 10)
    lock = episode_ns(task, n, 1000, 10, batched=True)
    alone = network_ns(net.PyEvonet(**definition))
    macs, exps = lstm_ops(3, 10, 1)
    rows.append(("xdpole", one, alone, macs, exps, "16 sin/cos + 8 divisions (RK4, 2 x 4 stages)",
                 lock))
    # xdiscrim
    definition = dict(ninputs=8, nhiddens=10, noutputs=2, bias=1, netType=3, randAct=1)
    task, n = ErDiscrim.PyErProblem(), net.PyEvonet(**definition)
    registered(task, n, np.load(os.path.join(ROOT, "xdiscrim", "bestgS1.npy")), 8, 2)
    one = episode_ns(task, n, 500, 20)
    alone = network_ns(net.PyEvonet(**definition))
    macs, exps = lstm_ops(8, 10, 2)
    rows.append(("xdiscrim", one, alone, macs, exps,
                 "1 sin/cos (move) + 5 objects' infrared + 8 Gaussians", None))
    print(f"{'':9} {'step ns':>8} {'network':>8} {'task':>6} {'network floor':>14}  task needs")
    for name, one, alone, macs, exps, task_ops, lock in rows:
        floor = macs * mac + exps * exp
        print(f"{name:9} {one:8.0f} {alone:8.0f} {one - alone:6.0f} "
              f"{floor:7.0f} ({macs} MAC, {exps} exp)  {task_ops}")
        print(f"{'':9} the network step is {alone / floor:.2f}x its floor; the episode step "
              f"{one / alone:.2f}x the network step"
              + (f"; in lock-step {lock:.0f} ns ({one / lock:.2f}x faster, "
                 f"{lock / alone:.2f}x the network step)" if lock else
                 "; one episode at a time (its noise draws chain the episodes)"))


if __name__ == "__main__":
    main()
