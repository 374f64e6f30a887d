"""Coverage of the literature (issue item 9): real synthesis runs must find the known types.

Each target is synthesised once per session (``jobs=2``) with the options
the issue names.  Besides the structures, the ``known_mechanism`` labels are
checked against the named mechanisms themselves: a row may carry a name
only when that mechanism (:func:`gapoc.catalogue.load_named`) honours every
relation of the row's branch pattern and assembly.
"""

from __future__ import annotations

import sys
from itertools import combinations
from pathlib import Path

import pytest

from gapoc import catalogue
from gapoc.analysis import analyze
from gapoc.notation import build_mechanism, parse_structure
from gapoc.exact import cross, dot, is_zero, rank, sub
from gapoc.mechanism import branch_pairs
from gapoc.synth.assembly import assembly_options, assembly_text, centre_groups
from gapoc.synth.normal_form import SAME, SEPARATOR
from gapoc.synth.patterns import parse_key
from gapoc.synth.targets import parse_target

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

# whole syntheses at max-joints 4-5 (minutes each): a long coverage run, left out of the
# default test run; `pytest -m slow` (and .ci/run) runs it
pytestmark = pytest.mark.slow

# The main job's settings for 3T0R.  The other long runs leave right angles out (or keep
# the old max-joints): the wider vocabulary multiplies their candidates (1T2R at max-joints 5
# with R and P: 17 985 legs that can take part with one right angle, 4 111 with none; 2T0R at
# max-joints 4: 4 122 against 1 387), and the literature structures and names below need none
# (3-RPS is R-P-S with its assembly condition).  The vocabulary itself is tested by
# tests/test_vocabulary.py and the brute-force comparison.
RUNS = {
    "3T0R": {"max_joints": 5},
    "3T1R": {"branches": 4, "max_joints": 4},
    "0T3R": {"max_joints": 3},
    "1T2R": {"max_joints": 5, "joint_types": ("R", "P"), "max_perpendicular": 0},
    "2T1R": {"max_joints": 3},
    "2T0R": {"max_joints": 3},
    "1T0R": {"max_joints": 3},
    "0T2R": {"max_joints": 3},
    "3T2R": {"branches": 5, "max_joints": 5, "joint_types": ("R", "P"),
             "max_perpendicular": 0},
}

EXPECTED_STRUCTURES = {
    "3T0R": ["3-{-P∥R∥R∥R-}", "3-{-R∥R∥R-R∥R-}", "3-{-U-P-U-; 5∥1, 4∥2}", "3-{-R∥R∥C-}",
             "3-{-C∥R∥R-}", "3-{-P-P-P-}", "3-{-R∥R-Pa-R-; 4∥1}"],
    "3T1R": ["4-{-R∥R∥R-P-}[1∥d]"],
    "0T3R": ["3-{-R-R-R-; concurrent(1,2,3)}[1,2,3@o]"],
}

EXPECTED_NAMES = {
    "3T0R": ["delta", "3-UPU", "3-PRRR", "3-PPP"],
    "1T2R": ["3-RPS", "3-PRS"],
}


#: (target, name) the runs above cannot name: the 3-RPS family needs the right angle R ⊥ P
#: in its legs, and the 1T2R run leaves right angles out (CI's budget).  Not a naming fault:
#: without R ⊥ P the P of R-P-S turns about R1, its constraint force (through the S centre,
#: ⊥ the P, meeting R1) leaves every plane ⊥ d, and no R-P-S row is 1T2R (3-PRS needs no
#: right angle: its P keeps its direction, so [1∥d] puts every force ⊥ d).  Strict, so that
#: a run with right angles shows.
KNOWN_GAPS = {("1T2R", "3-RPS"): "1T2R run without right angles: 3-RPS needs R ⊥ P in its legs"}


def _named_cases():
    return [pytest.param(t, n, marks=pytest.mark.xfail(strict=True, reason=KNOWN_GAPS[t, n]))
            if (t, n) in KNOWN_GAPS else (t, n)
            for t, names in EXPECTED_NAMES.items() for n in names]


def run(synthesis, target):
    return synthesis(target, **RUNS[target])


def _special_entries(result):
    """``(writings, name)`` of every special case listed under a row (the normal form)."""
    out = []
    for row in result.rows:
        for entry in row["special_cases"].split(SEPARATOR):
            if entry:
                text, _, name = entry.partition(" (known: ")
                out.append((text.split(SAME), name.rstrip(")")))
    return out


def _writings(result) -> set:
    """Every structure text of the catalogue: rows, their variants, their special cases."""
    texts = {row["structure"] for row in result.rows}
    texts |= {t for row in result.rows for t in row["variants"].split(SEPARATOR) if t}
    texts |= {t for writings, _ in _special_entries(result) for t in writings}
    return texts


@pytest.mark.parametrize("target", sorted(RUNS))
def test_verified_non_empty_catalogue(target, synthesis):
    result = run(synthesis, target)
    a, b = parse_target(target)
    assert result.rows, f"{target}: no mechanism ({result.counts})"
    for row in result.rows:
        assert row["type"] == target and row["dof"] == a + b and row["verified"] is True
        assert row["n_branches"] == RUNS[target].get("branches", max(2, a + b))


@pytest.mark.parametrize("target, structure",
                         [(t, s) for t, items in EXPECTED_STRUCTURES.items() for s in items])
def test_known_structures_are_found(target, structure, synthesis):
    found = _writings(run(synthesis, target))
    assert structure in found, f"{structure} not among the {len(found)} writings of {target}"


@pytest.mark.parametrize("target, name", _named_cases())
def test_known_mechanisms_are_named(target, name, synthesis):
    result = run(synthesis, target)
    names = {row["known_mechanism"] for row in result.rows}
    names |= {known for _, known in _special_entries(result)}
    assert name in names, f"{name} not named among the rows of {target}: {sorted(names - {''})}"


@pytest.mark.parametrize("target", sorted(RUNS))
def test_structure_texts_are_notation_of_the_row(target, synthesis):
    """Every row's structure reads back with gapoc.notation; a sample, built from the
    text alone, has the row's type and DOF (the text states every relation it needs)."""
    rows = run(synthesis, target).rows
    for row in rows:
        assert len(parse_structure(row["structure"]).branches) == row["n_branches"], row
    step = max(1, len(rows) // 12)
    for row in rows[::step]:
        report = analyze(build_mechanism(row["structure"], seed=5), at_configuration=False)
        assert (report["platform"]["type"], report["dof"]) == (row["type"], row["dof"]), \
            row["structure"]


# --------------------------------------------------------------------------
# are the names deserved?


def _parallel(u, v):
    return is_zero(cross(u, v))


def _honours(mechanism, pattern, assembly) -> list:
    """The relations of ``pattern`` under ``assembly`` that ``mechanism`` breaks."""
    legs = [branch_pairs(b) for b in mechanism.branches]
    broken = []
    for number, pairs in enumerate(legs, start=1):
        if tuple(p.kind for p in pairs) != pattern.kinds:
            return [f"leg {number}: pairs {[p.kind for p in pairs]}, pattern {pattern.kinds}"]
        for i, j in combinations(range(pattern.size), 2):
            if pattern.classes[i] == pattern.classes[j] and \
                    not _parallel(pairs[i].direction, pairs[j].direction):
                broken.append(f"leg {number}: axes {i + 1},{j + 1} not parallel")
        for i, j in combinations(range(pattern.size), 2):
            pair = tuple(sorted((pattern.classes[i], pattern.classes[j])))
            if pair in pattern.perpendicular and dot(pairs[i].direction, pairs[j].direction):
                broken.append(f"leg {number}: axes {i + 1},{j + 1} not perpendicular")
        for group in pattern.concurrent:
            points = {pairs[i].point for i in group}
            if None in points or len(points) != 1:
                lines = [(pairs[i].direction, pairs[i].point) for i in group]
                if not _concurrent(lines):
                    broken.append(f"leg {number}: axes {group} not through one point")
    for c, condition in assembly.directions:
        axes = [pairs[pattern.classes.index(c)].direction for pairs in legs]
        if condition == "parallel" and not all(_parallel(axes[0], v) for v in axes):
            broken.append(f"class {c}: not parallel across legs")
        if condition == "normal" and rank(axes) > 2:
            broken.append(f"class {c}: no common normal across legs")
    if assembly.shared:
        normal = [pairs[pattern.classes.index(c)].direction for pairs in legs
                  for c, condition in assembly.directions if condition == "normal"]
        if rank(normal) > 2:
            broken.append("the normal classes: no one common normal across legs")
    groups = centre_groups(pattern)
    for g, condition in assembly.centres:
        if condition == "common":
            lines = [(pairs[i].direction, pairs[i].point) for pairs in legs
                     for i in groups[g]]
            if not _concurrent(lines):
                broken.append(f"group {g}: no common point across legs")
    return broken


def _concurrent(lines) -> bool:
    """Whether located lines (not all parallel) pass through one point."""
    lines = [(s, p) for s, p in lines]
    if any(p is None for _, p in lines):
        return False
    for (s1, p1), (s2, p2) in combinations(lines, 2):
        n = cross(s1, s2)
        if is_zero(n):
            continue
        if dot(sub(p2, p1), n) != 0:
            return False
        t = dot(cross(sub(p2, p1), s2), n) / dot(n, n)
        centre = tuple(a + t * b for a, b in zip(p1, s1))
        return all(is_zero(cross(sub(centre, p), s)) for s, p in lines)
    return False


@pytest.mark.parametrize("target, name", _named_cases())
def test_named_rows_are_instances_of_the_named_mechanism(target, name, synthesis):
    """Some row named ``name`` has a structure the named mechanism actually honours."""
    result = run(synthesis, target)
    rows = [row for row in result.rows
            if row["known_mechanism"] == name and not isinstance(row["_key"], tuple)]
    mechanism = catalogue.load_named(name)
    if not rows:              # a special case under its family: its writings have its motion
        special = [w for w, known in _special_entries(result) if known == name]
        assert special, f"no row or special case of {target} is named {name}"
        named = analyze(mechanism, at_configuration=False)
        for writings in special:
            built = analyze(build_mechanism(writings[0], seed=5), at_configuration=False)
            assert (built["platform"]["type"], built["dof"]) == \
                (named["platform"]["type"], named["dof"]), writings[0]
        return
    reasons = {}
    for row in rows:
        pattern = parse_key(row["_key"])
        options = {assembly_text(pattern, o): o for o in assembly_options(pattern)}
        broken = _honours(mechanism, pattern, options[row["assembly_symbols"]])
        if not broken:
            return
        reasons[row["structure"]] = broken[:2]
    pytest.fail(f"{name} honours none of the {len(rows)} rows named after it: {reasons}")
