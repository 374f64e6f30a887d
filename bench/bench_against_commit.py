"""Time whole ``synthesize`` commands against the code of an earlier commit, in one run.

The baseline is installed from ``git worktree`` of ``--baseline`` (default
8c85af1, the commit the speed issue measured) into its own virtual
environment under ``--work`` (kept between runs, so the install is paid once);
the current code runs from this checkout's interpreter.  Each case is run
cold (a fresh ``GAPOC_CACHE``) for the baseline and the current code in
alternation, ``--repeat`` times, and the median wall times and their ratio
are printed as markdown, with the load average before and after (and after
each case), and whether the two catalogues are identical (with ``--warm``, the
current code's warm catalogue too).  Nothing here asserts a time.

    python bench/bench_against_commit.py --case "3T0R" --case "3T0R --max-joints 4"
    python bench/bench_against_commit.py --nine          # the nine standard targets in one run
    python bench/bench_against_commit.py --warm --case "3T0R" --case "3T0R --jobs 1"

Each case is the argument list of ``synthesize`` after ``--target``; ``--jobs 2``
and ``--quiet`` are added unless the case names them.
"""

from __future__ import annotations

import argparse
import filecmp
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NINE = "3T0R --target 3T1R --target 2T1R --target 0T3R --target 1T2R --target 2T0R " \
       "--target 1T0R --target 0T2R --target 3T2R"


def baseline_python(commit: str, work: Path) -> Path:
    """The interpreter of a virtual environment with ``commit`` installed (made once)."""
    tree = work / f"tree-{commit}"
    venv = work / f"venv-{commit}"
    python = venv / "bin" / "python"
    if python.is_file():
        return python
    if not tree.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), commit],
                       check=True, capture_output=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(python), "-m", "pip", "install", "-q", str(tree)], check=True)
    return python


def _cases_args(case: str) -> list:
    args = ["--target", *shlex.split(case)]
    if "--jobs" not in args:
        args += ["--jobs", "2"]
    if "--quiet" not in args:
        args.append("--quiet")
    return args


def run_once(python: Path, args: list, out: Path, cache: str | None = None) -> float:
    """Wall seconds of one ``synthesize`` run writing into ``out``: cold (a fresh cache
    folder) unless ``cache`` names the folder of an earlier run (warm)."""
    env = dict(os.environ, GAPOC_CACHE=cache or tempfile.mkdtemp(prefix="gapoc-bench-cache-"))
    start = time.perf_counter()
    subprocess.run([str(python), "-m", "gapoc.cli", "synthesize", *args, "--out", str(out)],
                   check=True, env=env, capture_output=True)
    return time.perf_counter() - start


def same_catalogue(a: Path, b: Path) -> bool:
    """Whether the two runs wrote the same ``catalogue.csv`` bytes."""
    return filecmp.cmp(a / "catalogue.csv", b / "catalogue.csv", shallow=False)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", action="append", default=[],
                        help='synthesize arguments after --target, e.g. "3T0R --max-joints 4"')
    parser.add_argument("--nine", action="store_true", help="the nine standard targets at once")
    parser.add_argument("--baseline", default="8c85af1", help="the commit to compare with")
    parser.add_argument("--work", type=Path, default=Path(tempfile.gettempdir()) / "gapoc-bench",
                        help="folder for the baseline's worktree and venv (kept)")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--warm", action="store_true",
                        help="after each cold run, the same command again on its cache")
    options = parser.parse_args(argv)
    cases = options.case + ([NINE] if options.nine else [])
    if not cases:
        parser.error("give at least one --case or --nine")
    options.work.mkdir(parents=True, exist_ok=True)
    old = baseline_python(options.baseline, options.work)
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True).stdout.strip()
    print(f"load before: {os.getloadavg()[0]:.2f}; baseline {options.baseline}, current {head}")
    print()
    warm = " | baseline warm s | current warm s | warm speed-up" if options.warm else ""
    print(f"| case | baseline s | current s | speed-up | same CSV{warm} | load |")
    print("| --- " * (6 + 3 * options.warm) + "|")
    for case in cases:
        args = _cases_args(case)
        times = {"old": [], "new": [], "old warm": [], "new warm": []}
        outs = {}
        for k in range(options.repeat):
            for name, python in (("old", old), ("new", Path(sys.executable))):
                outs[name] = options.work / f"out-{name}-{k}"
                cache = tempfile.mkdtemp(prefix="gapoc-bench-cache-")
                times[name].append(run_once(python, args, outs[name], cache))
                print(f"  {name} {case}: {times[name][-1]:.1f} s", file=sys.stderr)
                if options.warm:
                    outs[f"{name} warm"] = options.work / f"out-{name}-warm-{k}"
                    times[f"{name} warm"].append(run_once(python, args, outs[f"{name} warm"],
                                                          cache))
                    print(f"  {name} warm {case}: {times[f'{name} warm'][-1]:.1f} s",
                          file=sys.stderr)
        before, after = statistics.median(times["old"]), statistics.median(times["new"])
        label = "nine standard targets" if case == NINE else case
        same = same_catalogue(outs["old"], outs["new"])
        columns = ""
        if options.warm:
            same = same and same_catalogue(outs["new"], outs["new warm"])
            warm_old, warm_new = (statistics.median(times[n]) for n in ("old warm", "new warm"))
            columns = f" | {warm_old:.1f} | {warm_new:.1f} | {warm_old / warm_new:.2f}×"
        print(f"| {label} | {before:.1f} | {after:.1f} | {before / after:.2f}× | "
              f"{'yes' if same else 'no'}{columns} | {os.getloadavg()[0]:.2f} |", flush=True)
    print()
    print(f"load after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
