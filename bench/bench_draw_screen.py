"""The bare-draw screen of mixed assemblies against the same search without it.

A fixed random sample of a target's mixed leg sets (every class multiset the
dimension bounds allow, :func:`gapoc.synth.mixed.mixed_leg_sets`) is searched
twice in this process, with the screen of :mod:`gapoc.synth.draw_screen` and
without it (``MixedTask.draws``), each leg set both ways in turn so that the
machine's load falls on both alike.  Prints the options left by the
intersection rules, those the draw refuses, those built each way, the seconds
each way and their ratio, and whether both accept the same options (they
must).

    python bench/bench_draw_screen.py --target 2T1R --max-joints 4 --sample 200
"""

from __future__ import annotations

import argparse
import os
import random
import time


def main(argv=None):
    from gapoc.synth.library import build_library
    from gapoc.synth.mixed import mixed_leg_sets
    from gapoc.synth.mixed_search import MixedTask, evaluate_mixed
    from gapoc.synth.search import branch_candidates
    from gapoc.synth.targets import default_branch_count, parse_target

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", required=True)
    parser.add_argument("--max-joints", type=int, default=4)
    parser.add_argument("--sample", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    a, b = parse_target(args.target)
    library = build_library(args.max_joints, jobs=1, targets=[(a, b)])
    leg_sets, _ = mixed_leg_sets(library.records, branch_candidates(library, a, b),
                                 default_branch_count(a, b), a, b)
    tasks = [MixedTask(keys, a, b, False, tuple(library.records[k].numbers for k in keys), True,
                       tuple(library.records[k].text for k in keys)) for keys, _ in leg_sets]
    random.Random(args.seed).shuffle(tasks)
    tasks = tasks[:args.sample]
    seconds = {True: 0.0, False: 0.0}
    counts = {True: {}, False: {}}
    same = True
    load = os.getloadavg()[0]
    for task in tasks:
        accepted = {}
        for draws in (True, False):
            started = time.perf_counter()
            _, options, c = evaluate_mixed(task._replace(draws=draws))
            seconds[draws] += time.perf_counter() - started
            accepted[draws] = [o.text for o in options]
            for name, value in c.items():
                counts[draws][name] = counts[draws].get(name, 0) + value
        same = same and accepted[True] == accepted[False]
    on, off = counts[True], counts[False]
    print(f"{args.target}, max-joints {args.max_joints}: {len(tasks)} of {len(leg_sets)} leg sets "
          f"(seed {args.seed}), load {load:.1f} → {os.getloadavg()[0]:.1f}")
    print(f"options left by the rules {on['options']}; "
          f"refused by the draw {on['options_drawn_out']}; "
          f"built {on['options_evaluated']} with the draw, {off['options_evaluated']} without")
    print(f"seconds: {seconds[True]:.1f} with the draw, {seconds[False]:.1f} without: "
          f"{seconds[False] / seconds[True]:.2f}x; same accepted options: {same}")


if __name__ == "__main__":
    main()
