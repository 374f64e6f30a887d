"""The generic-instance builder against an earlier commit's: the same instances, how fast.

One workload, run by the current code and by ``--baseline``'s (installed as
by :mod:`bench_against_commit`) one after the other, each cold (a fresh
``GAPOC_CACHE``): the branch library of ``--target`` at ``--max-joints``, then
the mixed assembly search of ``--sample`` of its class multisets (a fixed
random sample, seed 0).  Every call of ``build_mechanism`` (structure, seed, the
mechanism's repr) and every verdict of the bare-draw screen ``mobility_short_of``
(structure, seed, verdict) is recorded, and each side prints the seconds of both
stages and a hash of the record: equal hashes mean the two builders drew the same
instances and the screen refused the same options.

    python bench/bench_builds.py --baseline c35656c --target 2T1R --sample 40
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_against_commit import baseline_python  # noqa: E402


def workload(target: str, max_joints: int, sample: int) -> dict:
    """Run the workload in this process: stage seconds, builds recorded and their hash."""
    import gapoc.generic_builder as builder
    import gapoc.synth.draw_screen as draw_screen
    from gapoc.notation_printer import format_structure

    record = []
    build, screen = builder.build_mechanism, draw_screen.mobility_short_of

    def recorded_build(structure, *, seed=0, name=None):
        text = structure if isinstance(structure, str) else format_structure(structure)
        try:
            mechanism = build(structure, seed=seed, name=name)
        except Exception as error:                       # a refusal is part of the record
            record.append(f"{text}|{seed}|{type(error).__name__}: {error}")
            raise
        record.append(f"{text}|{seed}|{mechanism!r}")
        return mechanism

    def recorded_screen(structure, seed, leg_dims, dimension):
        short = screen(structure, seed, leg_dims, dimension)
        record.append(f"screen {format_structure(structure)}|{seed}|{short}")
        return short

    builder.build_mechanism = recorded_build
    draw_screen.mobility_short_of = recorded_screen
    from gapoc.synth.library import build_library
    from gapoc.synth.mixed import mixed_leg_sets
    from gapoc.synth.mixed_search import MixedTask, evaluate_mixed
    from gapoc.synth.search import branch_candidates
    from gapoc.synth.targets import default_branch_count, parse_target

    a, b = parse_target(target)
    started = time.perf_counter()
    library = build_library(max_joints, jobs=1, targets=[(a, b)])
    built = time.perf_counter()
    leg_sets, _ = mixed_leg_sets(library.records, branch_candidates(library, a, b),
                                 default_branch_count(a, b), a, b)
    tasks = [MixedTask(keys, a, b, False, tuple(library.records[k].numbers for k in keys), True,
                       tuple(library.records[k].text for k in keys)) for keys, _ in leg_sets]
    random.Random(0).shuffle(tasks)
    for task in tasks[:sample]:
        evaluate_mixed(task)
    done = time.perf_counter()
    digest = hashlib.sha256("\n".join(record).encode()).hexdigest()[:16]
    return {"library_s": round(built - started, 1), "mixed_s": round(done - built, 1),
            "builds": len(record), "hash": digest}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="c35656c")
    parser.add_argument("--target", default="2T1R")
    parser.add_argument("--max-joints", type=int, default=4)
    parser.add_argument("--sample", type=int, default=40)
    parser.add_argument("--work", type=Path, default=Path(tempfile.gettempdir()) / "gapoc-bench")
    parser.add_argument("--one", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(workload(args.target, args.max_joints, args.sample)))
        return
    args.work.mkdir(parents=True, exist_ok=True)
    sides = {"baseline": baseline_python(args.baseline, args.work), "current": Path(sys.executable)}
    results = {}
    for name, python in sides.items():
        with tempfile.TemporaryDirectory(prefix="gapoc-bench-builds-") as cache:
            load = os.getloadavg()[0]
            out = subprocess.run([str(python), __file__, "--one", "--target", args.target,
                                  "--max-joints", str(args.max_joints), "--sample",
                                  str(args.sample)], env=dict(os.environ, GAPOC_CACHE=cache),
                                 capture_output=True, text=True, check=True)
            results[name] = dict(json.loads(out.stdout.splitlines()[-1]), load=round(load, 1))
    base, current = results["baseline"], results["current"]
    print(f"{args.target}, max-joints {args.max_joints}, {args.sample} multisets; "
          f"baseline {args.baseline}")
    print("| side | library s | mixed sample s | builds and draws | hash | load |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, r in results.items():
        print(f"| {name} | {r['library_s']} | {r['mixed_s']} | {r['builds']} | {r['hash']} "
              f"| {r['load']} |")
    def ratio(stage):
        return f"{base[stage] / current[stage]:.2f}×" if current[stage] else "too short to time"

    print(f"library {ratio('library_s')}, mixed sample {ratio('mixed_s')}; the same instances: "
          f"{'yes' if base['hash'] == current['hash'] else 'NO'}")


if __name__ == "__main__":
    main()
