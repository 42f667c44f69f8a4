"""Whole es.py runs with one worker and with two: the measure of the 2-core goal.

For the shipped xdpole and xdiscrim settings with a 20 M-step budget (or the budget
given), es.py runs with `-w 1` and `-w 2` in turn, `rounds` times each, interleaved so
that this machine's drift hits both alike. Prints each pair's times, the median
ratio (target >= 1.8) and checks that both wrote the same bytes. Everything counts:
start-up, worker start, the serial step between generations, the files.

    python3 tests/bench/bench_parallel_run.py [rounds [msteps]]

Needs idle cores: run nothing else meanwhile (pause background runs with kill -STOP).
"""
import filecmp
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
SETTINGS = [("xdpole", "ErDpole.ini"), ("xdiscrim", "ErDiscrim.ini")]


def timed_run(folder, ini, workers):
    for name in os.listdir(folder):
        if "S1" in name:
            os.remove(os.path.join(folder, name))
    start = time.perf_counter()
    subprocess.run([sys.executable, os.path.join(ROOT, "bin", "es.py"), "-f", ini, "-s", "1", "-w", str(workers)],
                   cwd=folder, check=True, stdout=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    kept = os.path.join(folder, f"w{workers}")
    os.makedirs(kept, exist_ok=True)
    for name in ("bestgS1.npy", "statS1.npy"):
        os.replace(os.path.join(folder, name), os.path.join(kept, name))
    return seconds


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    msteps = sys.argv[2] if len(sys.argv) > 2 else "20"
    for setting, ini in SETTINGS:
        with tempfile.TemporaryDirectory() as folder:
            with open(os.path.join(ROOT, setting, ini)) as f:
                text = re.sub(r"(?m)^maxmsteps\s*=.*$", f"maxmsteps = {msteps}", f.read())
            with open(os.path.join(folder, ini), "w") as f:
                f.write(text)
            ratios = []
            for _ in range(rounds):
                one, two = timed_run(folder, ini, 1), timed_run(folder, ini, 2)
                ratios.append(one / two)
                print(f"{setting:8s} {msteps} M steps: {one:6.2f} s with 1 worker, {two:6.2f} s with 2: "
                      f"{one / two:4.2f}x", flush=True)
            same = all(filecmp.cmp(os.path.join(folder, "w1", n), os.path.join(folder, "w2", n), shallow=False)
                       for n in ("bestgS1.npy", "statS1.npy"))
            print(f"{setting:8s} median {statistics.median(ratios):4.2f}x (target >= 1.8); "
                  f"same bytes: {'yes' if same else 'NO'}", flush=True)


if __name__ == "__main__":
    main()
