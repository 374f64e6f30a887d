"""Time the type synthesis and count what survives each stage.

Three markdown tables, each measured in this run (nothing is compared with
figures from another machine or another run):

* ``targets``: every standard target at ``--max-joints``;
* ``growth``: 3T0R at ``--growth-joints`` (3 4 5 by default; 6 only with
  ``--allow-six``: it enumerates ~335,000 patterns and takes long) with
  ``--growth-jobs`` workers (1 by default), times as ratios to the first size;
* ``jobs``: 3T0R at ``--jobs-joints`` with ``--jobs-compare`` workers
  (1 2 by default), times as ratios to the first; ``same rows`` checks the
  accepted structures do not depend on the number of workers.

Every measurement is a cold run: ``$GAPOC_CACHE`` points to a fresh
temporary folder, so the branch library is computed (and written) again;
``--no-cache`` passes ``cache=False`` instead (computed, not written).
Stage times come from ``SynthesisResult.seconds`` (the mixed stage is off);
``total`` is the wall time of the whole ``synthesize`` call.

Run ``python bench/bench_synthesis.py --help``.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone

from gapoc.synth.search import synthesize

STANDARD_TARGETS = ("3T0R", "3T1R", "2T1R", "0T3R", "1T2R", "2T0R", "1T0R", "0T2R", "3T2R")
STAGES = ("library", "assemblies", "verification")
COUNTS = ("enumerated", "rank_degenerate", "not_persistent", "conditional",
          "inessential_relations", "kept", "branch_candidates", "assemblies_evaluated",
          "candidate_mechanisms", "accepted", "rejected_by_verification")
#: short column headers for the counts (the legend is printed under each table)
SHORT = {"enumerated": "enum", "rank_degenerate": "degen", "not_persistent": "not pers",
         "conditional": "cond", "inessential_relations": "iness", "kept": "kept",
         "branch_candidates": "cand", "assemblies_evaluated": "asm eval",
         "candidate_mechanisms": "mech", "accepted": "acc",
         "rejected_by_verification": "rej"}


def measure(target, max_joints, jobs=1, use_cache=True):
    """One cold synthesis run: total wall time, stage times, counts, accepted structures."""
    folder = tempfile.mkdtemp(prefix="gapoc-bench-")
    previous = os.environ.get("GAPOC_CACHE")
    os.environ["GAPOC_CACHE"] = folder
    try:
        start = time.perf_counter()
        result = synthesize(target, max_joints=max_joints, jobs=jobs, cache=use_cache)
        total = time.perf_counter() - start
    finally:
        if previous is None:
            os.environ.pop("GAPOC_CACHE", None)
        else:
            os.environ["GAPOC_CACHE"] = previous
        shutil.rmtree(folder, ignore_errors=True)
    print(f"[{datetime.now(timezone.utc):%H:%M} UTC] {target} max_joints {max_joints} jobs {jobs}: "
          f"{total:.1f} s, {result.seconds}, {result.counts}", file=sys.stderr, flush=True)
    return {"total": total, "seconds": result.seconds, "counts": result.counts,
            "structures": tuple(row["structure"] for row in result.rows)}


def print_table(title, label, rows, extra=None):
    """rows: [(label value, measurement)]; ``extra``: {header: f(measurement)} after total."""
    extra = extra or {}
    print(f"\n### {title}\n")
    head = [label, "total s"] + list(extra) + [f"{s} s" for s in STAGES] \
        + [SHORT[c] for c in COUNTS]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for value, m in rows:
        cells = [str(value), f"{m['total']:.1f}"] + [column(m) for column in extra.values()]
        cells += [f"{m['seconds'][s]:.1f}" for s in STAGES]
        cells += [str(m["counts"][c]) for c in COUNTS]
        print("| " + " | ".join(cells) + " |", flush=True)
    print("\n" + ", ".join(f"{SHORT[c]} = {c}" for c in COUNTS) + ".")


def ratio(base, value):
    """A column: ``value(m) / value(base)``."""
    return lambda m: f"{value(m) / value(base):.2f}"


def _commit():
    """The checked-out commit, marked when the work tree has changes (or 'unknown')."""
    here = os.path.dirname(os.path.abspath(__file__))
    env = dict(os.environ, GIT_OPTIONAL_LOCKS="0")  # read only: never take the index lock

    def git(*words):
        return subprocess.run(["git", "-C", here, *words], capture_output=True, text=True,
                              check=True, env=env).stdout.strip()

    try:
        head, dirty = git("rev-parse", "--short", "HEAD"), git("status", "--porcelain", "-uno")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + (" with uncommitted changes" if dirty else "")


def header():
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"- date: {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC")
    print(f"- machine: {os.cpu_count()} cores ({platform.machine()}), "
          f"Python {platform.python_version()}, load average at start {load}")
    print(f"- code: {_commit()}")
    print(f"- command: python bench/bench_synthesis.py {' '.join(sys.argv[1:])}".rstrip())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tables", nargs="+", choices=("targets", "growth", "jobs"),
                        default=["targets", "growth", "jobs"])
    parser.add_argument("--targets", nargs="+", default=list(STANDARD_TARGETS))
    parser.add_argument("--max-joints", type=int, default=4, help="for the targets table")
    parser.add_argument("--jobs", type=int, default=1, help="workers for the targets table")
    parser.add_argument("--growth-joints", type=int, nargs="+", default=[3, 4, 5])
    parser.add_argument("--growth-jobs", type=int, default=1, help="workers for the growth table")
    parser.add_argument("--allow-six", action="store_true",
                        help="allow 6 in --growth-joints (~335,000 patterns: long)")
    parser.add_argument("--jobs-compare", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--jobs-joints", type=int, default=4)
    parser.add_argument("--no-cache", action="store_true",
                        help="cache=False instead of a fresh $GAPOC_CACHE per run")
    args = parser.parse_args(argv)
    sizes = ([args.max_joints] if "targets" in args.tables else []) \
        + (args.growth_joints if "growth" in args.tables else []) \
        + ([args.jobs_joints] if "jobs" in args.tables else [])
    if 6 in sizes and not args.allow_six:
        parser.error("max joints 6 enumerates ~335,000 patterns and takes long: "
                     "add --allow-six to run it")
    use_cache = not args.no_cache
    header()
    if "targets" in args.tables:
        rows = [(t, measure(t, args.max_joints, args.jobs, use_cache)) for t in args.targets]
        print_table(f"Standard targets, max_joints {args.max_joints}, jobs {args.jobs}",
                    "target", rows)
    if "growth" in args.tables:
        sizes = sorted(set(args.growth_joints))
        rows = [(n, measure("3T0R", n, args.growth_jobs, use_cache)) for n in sizes]
        base, first = rows[0][1], f"mj {sizes[0]}"
        print_table(f"Growth: 3T0R, jobs {args.growth_jobs}, by max_joints", "max_joints", rows,
                    {f"× {first}": ratio(base, lambda m: m["total"]),
                     f"library × {first}": ratio(base, lambda m: m["seconds"]["library"]),
                     f"enum × {first}": ratio(base, lambda m: m["counts"]["enumerated"])})
    if "jobs" in args.tables:
        rows = [(j, measure("3T0R", args.jobs_joints, j, use_cache)) for j in args.jobs_compare]
        base = rows[0][1]
        print_table(f"Workers: 3T0R, max_joints {args.jobs_joints}", "jobs", rows,
                    {f"speed-up vs jobs {args.jobs_compare[0]}":
                     ratio(base, lambda m: 1 / m["total"]),
                     "same rows": lambda m: "yes" if m["structures"] == base["structures"]
                     else "NO"})
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\nLoad average at end: {load}.")


if __name__ == "__main__":
    main()
