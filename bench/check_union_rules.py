"""Yang's union rules against the GA engine on a whole enumeration.

The test suite compares the two on every branch of the default enumeration
(``--max-joints 5``) and every helical pattern with up to four joints; this
script does the same for any enumeration, e.g. the helical five-joint one
(~195,000 patterns) or six joints, which are too long for the suite::

    python bench/check_union_rules.py --max-joints 5 --with-helical --jobs 2
    python bench/check_union_rules.py --max-joints 6 --jobs 2

The engine's records come from the branch library (:mod:`gapoc.synth.library`,
cached in ``$GAPOC_CACHE``); the prediction is
:func:`gapoc.rules.union.predict_key`.  Prints the counts and every kind of
disagreement; the exit status is 1 when any pattern disagrees.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter

from gapoc.rules.union import predict_key
from gapoc.synth.library import build_library
from gapoc.synth.patterns import enumerate_patterns, pattern_key


def compare(max_joints, helical=False, max_perpendicular=4, joint_types=("R", "P", "Pa"),
            jobs=1):
    """``(number of patterns, [(key, engine numbers, predicted numbers)], seconds)``."""
    start = time.perf_counter()
    library = build_library(max_joints, helical=helical, max_perpendicular=max_perpendicular,
                            joint_types=joint_types, jobs=jobs)
    keys = [pattern_key(p) for p in enumerate_patterns(max_joints, helical,
                                                       max_perpendicular=max_perpendicular,
                                                       joint_types=joint_types)]
    bad = []
    for key in keys:
        engine, predicted = library.records[key].numbers, predict_key(key).numbers
        if engine != predicted:
            bad.append((key, engine, predicted))
    return len(keys), bad, time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-joints", type=int, default=5, choices=range(1, 7))
    parser.add_argument("--with-helical", action="store_true")
    parser.add_argument("--max-perpendicular", type=int, default=4)
    parser.add_argument("--joints", default="R,P,Pa", help="comma-separated joint types")
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args(argv)
    types = tuple(t for t in args.joints.split(",") if t)
    if args.with_helical and "H" not in types:
        types += ("H",)
    count, bad, seconds = compare(args.max_joints, args.with_helical, args.max_perpendicular,
                                  types, args.jobs)
    print(f"max_joints {args.max_joints}, joints {','.join(types)}, "
          f"max_perpendicular {args.max_perpendicular}: {count} patterns, "
          f"{len(bad)} disagree ({seconds:.0f} s with jobs {args.jobs})")
    kinds = Counter((engine, predicted) for _, engine, predicted in bad)
    for (engine, predicted), number in kinds.most_common():
        examples = [k for k, e, p in bad if (e, p) == (engine, predicted)][:3]
        print(f"  engine {engine} vs rules {predicted}: {number}, e.g. {examples}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
