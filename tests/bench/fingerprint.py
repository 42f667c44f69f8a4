#!/usr/bin/env python3
"""Exact fingerprint of the compiled episodes, to check that a speed change keeps every bit.

    python tests/bench/fingerprint.py OUT.npz          # record
    python tests/bench/fingerprint.py OUT.npz REF.npz  # record and compare with REF

Records, with fixed seeds: 200 ErDiscrim episodes of the shipped xdiscrim robot and 200 of
a Xavier-initialised one (returns, steps, final robot pose and cylinder), 100 ErDpole
episodes of LSTM 3-10-1 networks (and their last drawing records), 40 ErPredprey episodes
of random predator-prey network pairs (with the final display list), and 300 steps of networks of every architecture and
output function fed random inputs (all outputs and neuron activations). Compares every
value bit for bit (NaN equal to NaN); a part missing from REF is reported, not compared.
"""
import os
import sys

import numpy as np

import ErDiscrim
import ErDpole
import ErPredprey
import net

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def discrim_episodes(genotype=None, seed=1, episodes=200):
    env = ErDiscrim.PyErProblem()
    obs, act = np.zeros(8, np.float32), np.zeros(2, np.float32)
    done = np.zeros(1, np.int32)
    env.copyObs(obs), env.copyAct(act), env.copyDone(done)
    n = net.PyEvonet(1, 0, 8, 10, 2, 1, 0, 1, 3, 2, 2, 0, 0, 0, 1, 0.01, 0.0, 1, -1.0, 1.0)
    params = np.zeros(n.computeParameters())
    n.copyGenotype(params), n.copyInput(obs), n.copyOutput(act)
    n.seed(seed)
    if genotype is None:
        n.initWeights()
    else:
        params[:] = genotype
    env.seed(seed)
    rows = []
    for _ in range(episodes):
        total, steps = env.run_episode(n, 500)
        rows.append([total, steps, *env.pose(), *env.cylinder(), *obs, *act])
    return np.array(rows)


def dpole_episodes(episodes=100):
    task = ErDpole.PyErProblem()
    obs, act, done = np.zeros(3, np.float32), np.zeros(1, np.float32), np.zeros(1, np.int32)
    dobj = np.zeros(90)
    task.copyObs(obs), task.copyAct(act), task.copyDone(done), task.copyDobj(dobj)
    task.seed(3)
    rows = []
    for k in range(episodes):
        n = net.PyEvonet(1, 0, 3, 10, 1, 1, 0, 1, 3, 2, 2, 0, 0, 0, 0, 0.01, 1.0, 1, -1.0, 1.0)
        params = np.random.default_rng(k).normal(0, 1.0, n.computeParameters())
        n.copyGenotype(params), n.copyInput(obs), n.copyOutput(act)
        total, steps = task.run_episode(n, 1000)
        task.render()
        rows.append([total, steps, *obs, *act, *dobj])
    return np.array(rows)


def predprey_episodes(episodes=40):
    task = ErPredprey.PyErProblem(400)
    obs, act, done = np.zeros(48, np.float32), np.zeros(4, np.float32), np.zeros(1, np.int32)
    dobj = np.zeros(200)
    task.copyObs(obs), task.copyAct(act), task.copyDone(done), task.copyDobj(dobj)
    rows = []
    for k in range(episodes):
        n = net.PyEvonet(2, 1, 24, 10, 2, 1, 0, 1, 2, 2, 2, 0, 0, 0, 0, 0.0, 1.0, 1, -1.0, 1.0)
        params = np.random.default_rng(100 + k).normal(0, 0.8, n.computeParameters())
        n.copyGenotype(params), n.copyInput(obs), n.copyOutput(act)
        total, steps = task.run_episode(n, 400)
        task.render()
        rows.append([total, steps, *task.pose(0), *task.pose(1), *obs, *act, *dobj])
    return np.array(rows)


def network_steps():
    out = []
    rng = np.random.default_rng(5)
    for arch in range(4):
        for act_h, act_o in ((1, 1), (2, 2), (2, 3), (3, 4), (1, 2)):
            for nh in (0, 3, 10):
                if arch == 3 and nh == 0:
                    continue
                for noise in (0, 1, 2):
                    n = net.PyEvonet(2, 1, 5, nh, 3, 1, 0, 1, arch, act_h, act_o, 0, 1, 0,
                                     noise, 0.05, 1.0, 1, -1.0, 1.0)
                    x, y = np.zeros(10, np.float32), np.zeros(6, np.float32)
                    acts = np.zeros(2 * (5 + nh + 3))
                    params = rng.normal(0, 1.5, n.computeParameters())
                    n.copyGenotype(params), n.copyInput(x), n.copyOutput(y)
                    n.copyNeuronact(acts)
                    n.seed(arch * 100 + nh)
                    n.resetNet()
                    for _ in range(300):
                        x[:] = rng.normal(0, 3.0, x.size)
                        n.updateNet()
                        out.append(np.concatenate([y, acts]))
    return np.concatenate(out)


def main():
    shipped = np.load(os.path.join(ROOT, "xdiscrim", "bestgS1.npy"))
    data = {"discrim_shipped": discrim_episodes(shipped, 11), "discrim_xavier": discrim_episodes(),
            "dpole": dpole_episodes(), "predprey": predprey_episodes(), "nets": network_steps()}
    np.savez(sys.argv[1], **data)
    d = data["discrim_shipped"]
    print(f"shipped xdiscrim: mean return {d[:, 0].mean():.3f}, mean steps {d[:, 1].mean():.1f}")
    if len(sys.argv) > 2:
        ref = np.load(sys.argv[2])
        same = True
        for k, v in data.items():
            if k not in ref:
                print(f"  {k}: not in {sys.argv[2]}")
                continue
            r = ref[k]
            equal = r.shape == v.shape and np.array_equal(r.view(np.uint64), v.view(np.uint64))
            print(f"  {k}: {'bit-identical' if equal else 'DIFFERENT'} ({v.size} values)")
            if not equal and r.shape == v.shape:
                print(f"    max abs diff {np.nanmax(np.abs(r - v)):.3g}, "
                      f"{np.sum(r.view(np.uint64) != v.view(np.uint64))} values differ")
            same &= equal
        sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
