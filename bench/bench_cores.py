"""How much two processes gain on this machine: the ceiling of any ``--jobs 2`` ratio.

    python bench/bench_cores.py [--seconds 3] [--repeat 3]

Runs one CPU-bound pure-Python loop (integer additions, no I/O, no memory traffic to
speak of) alone, then two copies of it at once as separate processes, and prints how
much more work the two did per second of wall time: 2 × (time alone) / (time of the
pair).  A perfect pair of cores gives 2.0; a virtual machine whose two cores share one
physical core, or a busy host, gives less, and no ``--jobs 2`` run of gapoc (CPU-bound
Python in each worker) can beat it.  Nothing here asserts a figure.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

_LOOP = "x = 0\nfor i in range({n}):\n    x += i\n"


def _spin_seconds(n: int) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", _LOOP.format(n=n)], check=True)
    return time.perf_counter() - start


def _pair_seconds(n: int) -> float:
    start = time.perf_counter()
    children = [subprocess.Popen([sys.executable, "-c", _LOOP.format(n=n)]) for _ in range(2)]
    for child in children:
        if child.wait() != 0:
            raise SystemExit("a spinning process failed")
    return time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="length of one loop, about")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    n = 1_000_000
    while _spin_seconds(n) < args.seconds / 4:          # calibrate to about --seconds
        n *= 2
    n *= 4
    ratios = []
    for _ in range(args.repeat):
        alone, pair = _spin_seconds(n), _pair_seconds(n)
        ratios.append(2 * alone / pair)
        print(f"alone {alone:.2f} s, two at once {pair:.2f} s: {ratios[-1]:.2f}×")
    print(f"median {statistics.median(ratios):.2f}× with 2 processes "
          f"(load average before: {os.getloadavg()[0]:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
