"""Time one branch POC: gapoc's exact engine against a plain sympy outer product.

For a few typical branches (each a generic integer instance built by the
synthesiser, :func:`gapoc.synth.instances.build_branch`) the same four
numbers (dim, rotations, translations, translation_span) are computed by

* ``branch_numbers``: :func:`gapoc.synth.branches.branch_numbers`
  (integer twists, fraction-free rank), what the synthesiser runs;
* ``span+read_poc``: :meth:`gapoc.subspace.Subspace.span` of the twists and
  :func:`gapoc.poc.read_poc` (exact RREF, plus the Yang notation), what
  ``analyze`` runs;
* ``sympy rational``: the baseline.  Joint vectors as sympy matrices with
  rational entries at the same o′; the serial union as the outer product
  taken joint by joint, the blade of k vectors being its Plücker
  coordinates (all k×k minors of the k×6 matrix, sympy determinants); a
  factor whose blade is zero is dropped.  Rotations and the translation span
  are the same union on the e1..e3 and e4..e6 parts;
* ``sympy symbolic``: the same with a symbolic reference point o′ = (x, y, z)
  (minors are polynomials; zero test by ``expand``).  Ranks over Q(x, y, z)
  are the generic ranks, so the numbers agree with the others.

Every method must give the same numbers (column ``agree``).  Times are the
best of ``--repeat`` timeit runs, per call; sympy's cache is cleared before
every baseline call so repeated calls do not measure a cache.

Two more tables, for the exact kernels themselves:

* ``--kernels N``: the integer joint-vector matrices of every pattern of up
  to N joints (the synthesiser's first instance, at its generic o′), reduced
  by the Gauss–Jordan elimination on Fractions that :func:`gapoc.exact.rref`
  used to run (``gapoc.exact._rref_fraction``), by today's ``rref``
  (integer elimination, Fractions at the end), by the integer echelon form
  and rank of :mod:`gapoc.integer_linalg`, by the Bareiss rank
  ``integer_rank``, and all at once by the certified modular ranks of
  :func:`gapoc.modular_rank.batch_rank`; every rank must agree;
* ``--library N``: one cold build of the branch library up to N joints
  (``build_library(N, cache=False)``, one process), CPU and wall seconds and
  the number of Fractions constructed.  Run it with ``PYTHONPATH`` pointing
  at a copy of older ``exact.py``/``subspace.py`` to compare (see
  ``bench/results.md``).

Run ``python bench/bench_branch_poc.py --help``.
"""

from __future__ import annotations

import argparse
import fractions
import random
import time
import timeit
from itertools import combinations

import sympy
from sympy.core.cache import clear_cache

from gapoc.mechanism import Mechanism, branch_pairs, direction_names, twist
from gapoc.poc import read_poc
from gapoc.subspace import Subspace
from gapoc.synth.branches import branch_numbers, generic_reference_point, instance_seed
from gapoc.synth.instances import build_branch
from gapoc.synth.patterns import parse_key, structure_text

#: typical branches: pattern keys of gapoc.synth.patterns
BRANCHES = (
    "R.R.R|0.0.0|||",                  # R∥R∥R
    "R.R.R.R.R|0.0.0.1.1|||",          # R∥R∥R-R∥R
    "R.R.P.R.R|0.1.2.1.0||0-1,3-4|",   # U-P-U; 5∥1, 4∥2 (Tsai leg)
    "R.P.R.R.R|0.1.2.3.4||2-3-4|",     # R-P-S
    "R.R.R.R.R.R|0.1.2.3.4.5|||",      # 6R
)


def instance(key):
    """The synthesiser's generic instance of a pattern (the same one every run)."""
    return build_branch(parse_key(key), random.Random(instance_seed(key)))


# -- gapoc ---------------------------------------------------------------------------------

def gapoc_branch_numbers(branch):
    return branch_numbers(branch)


def gapoc_span_read_poc(branch):
    o = generic_reference_point([branch])
    pairs = branch_pairs(branch)
    space = Subspace.span([twist(p, o) for p in pairs], 6)
    poc = read_poc(space, direction_names(Mechanism("bench", (branch,)), [pairs]))
    return poc.dim, poc.rotations, poc.translations, poc.translation_span


# -- sympy baseline ------------------------------------------------------------------------

def _sympy_twists(branch, o):
    """Joint vectors (sympy column data) at the sympy point ``o``."""
    out = []
    for p in branch_pairs(branch):
        s = sympy.Matrix([sympy.Rational(x) for x in p.direction])
        if p.kind == "P":
            out.append([0, 0, 0] + list(s))
        elif p.kind == "Pa":
            c = sympy.Matrix([sympy.Rational(x) for x in p.crank])
            out.append([0, 0, 0] + list(s.cross(c)))
        else:
            point = sympy.Matrix([sympy.Rational(x) for x in p.point])
            moment = (point - o).cross(s) + sympy.Rational(p.pitch) * s
            out.append(list(s) + list(moment))
    return out


def _blade(rows):
    """Plücker coordinates of the outer product of ``rows``: every k×k minor."""
    matrix = sympy.Matrix(rows)
    k = matrix.rows
    return [matrix.extract(list(range(k)), list(cols)).det()
            for cols in combinations(range(matrix.cols), k)]


def _union_dim(vectors):
    """Outer product joint by joint; a factor whose blade vanishes is dropped."""
    kept = []
    for v in vectors:
        if any(sympy.expand(c) != 0 for c in _blade(kept + [v])):
            kept.append(v)
    return len(kept)


def _sympy_numbers(twists):
    dim = _union_dim(twists)
    rotations = _union_dim([t[:3] for t in twists])
    span = _union_dim([t[3:] for t in twists])
    return dim, rotations, dim - rotations, span


def sympy_rational(branch):
    clear_cache()
    o = sympy.Matrix([sympy.Rational(x) for x in generic_reference_point([branch])])
    return _sympy_numbers(_sympy_twists(branch, o))


def sympy_symbolic(branch):
    clear_cache()
    return _sympy_numbers(_sympy_twists(branch, sympy.Matrix(sympy.symbols("x y z"))))


METHODS = (("branch_numbers", gapoc_branch_numbers), ("span+read_poc", gapoc_span_read_poc),
           ("sympy rational", sympy_rational), ("sympy symbolic", sympy_symbolic))


def seconds_per_call(function, argument, repeat):
    timer = timeit.Timer(lambda: function(argument))
    number, _ = timer.autorange()
    return min(timer.repeat(repeat=repeat, number=number)) / number


def _format(seconds):
    return f"{seconds * 1e6:.0f} µs" if seconds < 1e-3 else f"{seconds * 1e3:.1f} ms"


# -- exact kernels and the library build --------------------------------------------------

def pattern_matrices(max_joints):
    """Integer joint-vector matrices of the first instance of every pattern, by row count."""
    from gapoc.exact import primitive
    from gapoc.synth.patterns import enumerate_patterns, pattern_key

    by_rows = {}
    for pattern in enumerate_patterns(max_joints):
        branch = build_branch(pattern, random.Random(instance_seed(pattern_key(pattern))))
        if branch is None:
            continue
        o = generic_reference_point([branch])
        rows = [list(primitive(twist(p, o))) for p in branch_pairs(branch)]
        by_rows.setdefault(len(rows), []).append(rows)
    return by_rows


def kernel_table(max_joints, repeat):
    import gapoc.exact as exact
    from gapoc import integer_linalg
    from gapoc.modular_rank import batch_rank

    by_rows = pattern_matrices(max_joints)
    matrices = [m for rows in sorted(by_rows) for m in by_rows[rows]]
    kernels = (
        ("rref on Fractions (old)", lambda: [exact._rref_fraction(m) for m in matrices]),
        ("rref (integer, Fractions at the end)", lambda: [exact.rref(m) for m in matrices]),
        ("integer_linalg.echelon", lambda: [integer_linalg.echelon(m, 6) for m in matrices]),
        ("integer_linalg.rank", lambda: [integer_linalg.rank(m) for m in matrices]),
        ("integer_rank (Bareiss)", lambda: [exact.integer_rank(m) for m in matrices]),
        ("batch_rank (per row count)", lambda: [r for rows in sorted(by_rows)
                                                 for r in batch_rank(by_rows[rows])]),
    )
    reference = [len(exact._rref_fraction(m)[0]) for m in matrices]
    agree = reference == [exact.integer_rank(m) for m in matrices] \
        == [integer_linalg.rank(m) for m in matrices] \
        == [r for rows in sorted(by_rows) for r in batch_rank(by_rows[rows])] \
        == [len(exact.rref(m)[0]) for m in matrices]
    print(f"{len(matrices)} joint-vector matrices of the patterns up to {max_joints} joints; "
          f"ranks agree: {'yes' if agree else 'NO'}\n")
    print("| kernel | per matrix | old / kernel |\n| --- | --- | --- |")
    times = {}
    for name, run in kernels:
        timer = timeit.Timer(run)
        times[name] = min(timer.repeat(repeat=repeat, number=1)) / len(matrices)
        base = times[kernels[0][0]]
        print(f"| {name} | {_format(times[name])} | {base / times[name]:.1f}× |", flush=True)


def library_build(max_joints):
    from gapoc.synth.library import build_library

    count = 0
    original = fractions.Fraction.__new__

    def counting(cls, *args, **kwargs):
        nonlocal count
        count += 1
        return original(cls, *args, **kwargs)

    fractions.Fraction.__new__ = counting
    try:
        start, cpu = time.perf_counter(), time.process_time()
        library = build_library(max_joints, cache=False)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    finally:
        fractions.Fraction.__new__ = original
    print(f"library up to {max_joints} joints: {len(library.records)} records, "
          f"{len(library.kept)} kept; cpu {cpu:.2f} s, wall {wall:.2f} s, "
          f"{count:,} Fractions constructed")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="timeit repeats (best is kept)")
    parser.add_argument("--no-symbolic", action="store_true",
                        help="skip the (slow) symbolic-o′ sympy baseline")
    parser.add_argument("--kernels", type=int, metavar="N",
                        help="time the exact kernels on the patterns of up to N joints")
    parser.add_argument("--library", type=int, metavar="N",
                        help="time one cold library build up to N joints")
    args = parser.parse_args(argv)
    if args.kernels or args.library:
        if args.kernels:
            kernel_table(args.kernels, args.repeat)
        if args.library:
            library_build(args.library)
        return
    methods = [m for m in METHODS if not (args.no_symbolic and m[0] == "sympy symbolic")]
    baseline = "sympy rational"
    print("| branch | f | (dim, r, t, span) | agree | "
          + " | ".join(name for name, _ in methods) + " | "
          + " | ".join(f"{baseline} / {name}" for name, _ in methods[:2])
          + (" | sympy symbolic / branch_numbers |" if len(methods) == 4 else " |"))
    print("|" + " --- |" * (4 + len(methods) + 2 + (len(methods) == 4)))
    for key in BRANCHES:
        branch = instance(key)
        answers = {name: function(branch) for name, function in methods}
        times = {name: seconds_per_call(function, branch, args.repeat)
                 for name, function in methods}
        numbers = answers["branch_numbers"]
        agree = "yes" if len(set(answers.values())) == 1 else f"NO {answers}"
        ratios = [times[baseline] / times[name] for name, _ in methods[:2]]
        if len(methods) == 4:
            ratios.append(times["sympy symbolic"] / times["branch_numbers"])
        print(f"| {structure_text(parse_key(key))} | {len(branch_pairs(branch))} | {numbers} | "
              f"{agree} | " + " | ".join(_format(times[name]) for name, _ in methods) + " | "
              + " | ".join(f"{r:,.0f}×" for r in ratios) + " |", flush=True)


if __name__ == "__main__":
    main()
