"""Mixed synthesis (``--mixed``) at one max-joints: counts and times per target.

Each target runs in a fresh private cache (cold), ``jobs`` workers, and the
table row gives the class multisets, leg sets, the options of the per-leg
vocabulary, those left by Yang's intersection rules, those of them one bare
draw shows too little mobile (:mod:`gapoc.synth.draw_screen`), those built, the mixed
candidates accepted, the mixed rows verified / rejected by finite motion,
the wall time of the mixed stage and of the whole run, and the load average.

    python bench/bench_mixed.py --max-joints 4 --target 3T0R --target "3T1R:4" ...

``3T1R:4`` is 3T1R with 4 legs.  ``--check`` builds every option (no
pruning) and reports the accepted options the rules would drop;
``--stage-only`` times the library and the mixed assembly search alone (no
verification, no normal form).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time


def run_one(target, branches, max_joints, jobs, check):
    from gapoc.synth.search import synthesize

    started = time.perf_counter()
    result = synthesize(target, branches=branches, max_joints=max_joints, mixed=True, jobs=jobs,
                        check_rules=check)
    total = time.perf_counter() - started
    c = result.counts
    mixed_rows = [r for r in result.rows if isinstance(r["_key"], tuple)]
    mixed_rejected = [r for r in result.rejected if isinstance(r["_key"], tuple)]
    return {"target": target + (f" ({branches} legs)" if branches else ""),
            "classes": c["mixed_classes"], "multisets": c["mixed_leg_sets"],
            "leg_sets_with_options": c["mixed_leg_sets"] - c["mixed_leg_sets_without_options"],
            "vocabulary": c["mixed_options_vocabulary"], "pruned": c["mixed_options_pruned"],
            "options": c["mixed_options"], "drawn_out": c["mixed_options_drawn_out"],
            "built": c["mixed_options_evaluated"],
            "accepted": c["mixed_accepted"], "mixed_rows": len(mixed_rows),
            "mixed_rejected": len(mixed_rejected),
            "disagreements": c.get("mixed_rule_disagreements", ""),
            "rows": len(result.rows), "mixed_s": round(result.seconds["mixed"], 1),
            "verification_s": round(result.seconds["verification"], 1),
            "total_s": round(total, 1)}


def run_stage(target, branches, max_joints, jobs, check):
    """The mixed stage alone (library, assembly search of the mixed leg sets), no
    verification: for targets whose mixed rows are too many to verify in the time."""
    from gapoc.synth.library import build_library
    from gapoc.synth.mixed_search import evaluate_mixed_chunk, mixed_candidates
    from gapoc.synth.search import branch_candidates
    from gapoc.synth.targets import default_branch_count, parse_target

    a, b = parse_target(target)
    n = branches or default_branch_count(a, b)
    started = time.perf_counter()
    library = build_library(max_joints, jobs=jobs, targets=[(a, b)])
    built = time.perf_counter()
    accepted, _, c = mixed_candidates(library, branch_candidates(library, a, b), n, a, b,
                                       False, lambda f, chunks: [f(x) for x in chunks], check)
    done = time.perf_counter()
    return {"target": target + (f" ({branches} legs)" if branches else ""),
            "classes": c["mixed_classes"], "multisets": c["mixed_leg_sets"],
            "leg_sets_with_options": c["mixed_leg_sets"] - c["mixed_leg_sets_without_options"],
            "vocabulary": c["mixed_options_vocabulary"], "pruned": c["mixed_options_pruned"],
            "options": c["mixed_options"], "drawn_out": c["mixed_options_drawn_out"],
            "built": c["mixed_options_evaluated"],
            "accepted": c["mixed_accepted"], "mixed_rows": "not verified",
            "mixed_rejected": "", "disagreements": c.get("mixed_rule_disagreements", ""),
            "rows": "", "mixed_s": round(done - built, 1), "verification_s": "",
            "total_s": round(done - started, 1)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", action="append", required=True)
    parser.add_argument("--max-joints", type=int, default=4)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--stage-only", action="store_true",
                        help="the mixed stage alone, no verification of its rows")
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        target, _, legs = args.one.partition(":")
        run = run_stage if args.stage_only else run_one
        print(json.dumps(run(target, int(legs) if legs else None, args.max_joints,
                             args.jobs, args.check)))
        return
    print("| target | classes | multisets | with options | vocabulary | pruned | left "
          "| drawn out | built | accepted | mixed rows | rejected | mixed s | verification s "
          "| total s | load |")
    print("| --- " * 16 + "|")
    for target in args.target:
        with tempfile.TemporaryDirectory(prefix="gapoc-bench-mixed-") as cache:
            env = dict(os.environ, GAPOC_CACHE=cache)
            before = os.getloadavg()[0]
            out = subprocess.run([sys.executable, __file__, "--one", target, "--max-joints",
                                  str(args.max_joints), "--jobs", str(args.jobs)]
                                 + (["--check"] if args.check else [])
                                 + (["--stage-only"] if args.stage_only else [])
                                 + ["--target", target],
                                 env=env, capture_output=True, text=True, check=True)
            after = os.getloadavg()[0]
            r = json.loads(out.stdout.strip().splitlines()[-1])
            print(f"| {r['target']} | {r['classes']} | {r['multisets']} | "
                  f"{r['leg_sets_with_options']} | {r['vocabulary']} | {r['pruned']} | "
                  f"{r['options']} | {r['drawn_out']} | {r['built']} | {r['accepted']} | "
                  f"{r['mixed_rows']} | "
                  f"{r['mixed_rejected']} | {r['mixed_s']} | {r['verification_s']} | "
                  f"{r['total_s']} | {before:.1f} → {after:.1f} |"
                  + (f" disagreements {r['disagreements']}" if args.check else ""), flush=True)


if __name__ == "__main__":
    main()
