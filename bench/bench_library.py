"""Time the rules-first branch library: the rules' comparisons with weaker patterns on
numbers and texts (now) against numbers alone (before), in one run.

Before, every pattern that could take part went to the GA engine with the weaker
patterns that the rules gave the same numbers; now the rules' texts decide
where they are the engine's (:func:`gapoc.synth.library.texts_decide`), so only
what they cannot decide reaches the engine.  "Before" is the same code with
``texts_decide`` answering no (run in this process, ``--jobs 1``, so the
replacement reaches the rule screen).  Each case is built cold (no cache), the
two ways alternating, and printed as a markdown row: seconds, engine records,
kept patterns, and whether both keep the same patterns in the same order.
Nothing here asserts a time.

    python bench/bench_library.py --max-joints 5 --target 3T0R
    python bench/bench_library.py --max-joints 4 --nine
"""

from __future__ import annotations

import argparse
import os
import time

import gapoc.synth.library as library
from gapoc.synth.targets import parse_target

NINE = ["3T0R", "3T1R", "3T2R", "0T3R", "1T2R", "2T1R", "2T0R", "1T0R", "0T2R"]


def build(max_joints, targets, texts: bool):
    """``(seconds, library)`` of one cold rules-first build."""
    original = library.texts_decide
    if not texts:
        library.texts_decide = lambda numbers: False
    try:
        start = time.perf_counter()
        built = library.build_library(max_joints, jobs=1, cache=False, targets=targets)
        return time.perf_counter() - start, built
    finally:
        library.texts_decide = original


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-joints", type=int, default=5)
    parser.add_argument("--target", action="append", default=[])
    parser.add_argument("--nine", action="store_true")
    args = parser.parse_args()
    names = (NINE if args.nine else []) + args.target or ["3T0R"]
    targets = [parse_target(name) for name in names]
    load = os.getloadavg()[0]
    before_s, before = build(args.max_joints, targets, texts=False)
    now_s, now = build(args.max_joints, targets, texts=True)
    print(f"| targets | max joints | before s | now s | before / now | engine records before "
          f"| now | kept | same kept | load |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    print(f"| {' '.join(names)} | {args.max_joints} | {before_s:.1f} | {now_s:.1f} | "
          f"{before_s / now_s:.2f}× | {before.counts['engine_records']} | "
          f"{now.counts['engine_records']} | {now.counts['kept']} | "
          f"{'yes' if before.kept == now.kept else 'NO'} | "
          f"{load:.1f}–{os.getloadavg()[0]:.1f} |")


if __name__ == "__main__":
    main()
