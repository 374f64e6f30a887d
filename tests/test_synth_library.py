"""Generic branch instances, persistence of their relations, and the branch library.

The instances of :func:`gapoc.synth.instances.build_branch` are checked here
by a brute-force look at their geometry, independent of the builder's own
check; the float persistence test is cross-checked against the exact one;
the float screen of assemblies against the exact numbers.
"""

from __future__ import annotations

import random
import sys
from itertools import combinations
from pathlib import Path

import pytest

from gapoc.exact import cross, dot, is_zero, sub
from gapoc.mechanism import branch_pairs
from gapoc.synth.assembly import AssemblyChoice, assembly_options, build_parallel_mechanism
from gapoc.synth.branches import branch_record, instance_seed, weaker_relations
from gapoc.synth.instances import (build_branch, relations_after_float_motion,
                                   relations_after_motion)
from gapoc.synth.library import build_library, judged_in_the_pm
from gapoc.synth.patterns import enumerate_patterns, parse_key, pattern_key
from gapoc.synth.search import float_screen_numbers, mechanism_numbers

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401  (GAPOC_CACHE for the session)

PATTERNS_3 = list(enumerate_patterns(3))
PATTERNS_4_ONLY = list(enumerate_patterns(4, min_joints=4))

RRR_PARALLEL = "R.R.R|0.0.0|||"
RRR_1_3 = "R.R.R|0.1.0|||"                    # R-R-R; 3∥1
TSAI = "R.R.P.R.R|0.1.2.1.0||0-1,3-4|"        # U-P-U; 5∥1, 4∥2
DEGENERATE = "R.R.R.P|0.0.0.1|0-1||"          # R∥R∥R⊥P: P in the plane of motion


# --------------------------------------------------------------------------
# an independent look at a built branch


def _meet(p, q) -> bool:
    """Whether two located lines (direction, point) meet or coincide."""
    (s1, p1), (s2, p2) = p, q
    if is_zero(cross(s1, s2)):
        return is_zero(cross(sub(p2, p1), s1))
    return dot(sub(p2, p1), cross(s1, s2)) == 0


def _through_one_point(lines) -> bool:
    (s1, p1), (s2, p2) = lines[0], lines[1]
    n = cross(s1, s2)
    if is_zero(n):
        return False
    if dot(sub(p2, p1), n) != 0:
        return False
    t = dot(cross(sub(p2, p1), s2), n) / dot(n, n)
    centre = tuple(a + t * b for a, b in zip(p1, s1))
    return all(is_zero(cross(sub(centre, p), s)) for s, p in lines)


def geometry_problems(pattern, branch):
    """Every way the branch's geometry differs from its pattern (empty when it honours it)."""
    pairs = branch_pairs(branch)
    joints = branch.joints
    problems = []
    if tuple(p.kind for p in pairs) != pattern.kinds:
        return [f"pair kinds {[p.kind for p in pairs]} != {list(pattern.kinds)}"]
    n = pattern.size
    inside_s = {(i, j) for i in range(n) for j in range(n)
                if pairs[i].joint == pairs[j].joint and joints[pairs[i].joint].type == "S"}
    for i, j in combinations(range(n), 2):
        same = pattern.classes[i] == pattern.classes[j]
        if same != is_zero(cross(pairs[i].direction, pairs[j].direction)):
            problems.append(f"axes {i},{j}: parallel is {not same}, pattern says {same}")
    # an S's three axes are a convention of branch_pairs (x, y, z), not axes of the
    # pattern: a right angle between one of them and the next joint's axis is no relation
    s_axes = {i for i, _ in inside_s}
    for i, j in zip(range(n), range(1, n)):
        ci, cj = pattern.classes[i], pattern.classes[j]
        if ci == cj or (i, j) in inside_s or i in s_axes or j in s_axes:
            continue
        wanted = tuple(sorted((ci, cj))) in pattern.perpendicular
        if wanted != (dot(pairs[i].direction, pairs[j].direction) == 0):
            problems.append(f"adjacent axes {i},{j}: perpendicular should be {wanted}")
    for a, b in pattern.perpendicular:
        for i in range(n):
            for j in range(n):
                if pattern.classes[i] == a and pattern.classes[j] == b and \
                        dot(pairs[i].direction, pairs[j].direction) != 0:
                    problems.append(f"classes {a},{b} not perpendicular at axes {i},{j}")
    grouped = set()
    for group in pattern.concurrent:
        lines = [(pairs[i].direction, pairs[i].point) for i in group]
        if any(p is None for _, p in lines) or not _through_one_point(lines):
            problems.append(f"axes {group} do not pass through one point")
        grouped.update(zip(group, group[1:]))
        consecutive = group[-1] - group[0] == len(group) - 1
        if consecutive and len(group) < n and len({pairs[i].joint for i in group}) != 1:
            problems.append(f"concurrent group {group} is not one U or S joint")
        if not consecutive and len({pairs[i].joint for i in group}) != len(group):
            problems.append(f"concurrent group {group} (not consecutive) shares a joint")
    in_groups = {i for group in pattern.concurrent for i in group}
    for a, b in pattern.coaxial:
        # a P has no position: R then P coaxial is R ∥ P (checked above), printed as a C;
        # when the R is also in a U the builder keeps the U (see test_synth_patterns)
        if a in in_groups:
            continue
        if pairs[a].joint != pairs[b].joint or joints[pairs[a].joint].type != "C":
            problems.append(f"axes {a},{b} should form one C joint")
    joint_of = [p.joint for p in pairs]
    for i in range(n - 1):
        if (i, i + 1) in grouped or joint_of[i] == joint_of[i + 1]:
            continue
        if pairs[i].kind in ("R", "H") and pairs[i + 1].kind in ("R", "H") and \
                _meet((pairs[i].direction, pairs[i].point),
                      (pairs[i + 1].direction, pairs[i + 1].point)):
            problems.append(f"adjacent axes {i},{i + 1} meet without a relation")
    for pair in pairs:
        if pair.kind == "Pa" and (dot(pair.crank, pair.direction) != 0 or is_zero(pair.crank)):
            problems.append(f"Pa {pair.label}: crank not ⊥ pivots")
    for joint in joints:
        if joint.type == "U" and is_zero(cross(*joint.axes)):
            problems.append(f"U {joint.name}: parallel axes")
    return problems


def test_build_branch_honours_every_pattern_of_size_3():
    missing, wrong = [], []
    for p in PATTERNS_3:
        branch = build_branch(p, random.Random(instance_seed(pattern_key(p))))
        if branch is None:
            missing.append(pattern_key(p))
            continue
        problems = geometry_problems(p, branch)
        if problems:
            wrong.append((pattern_key(p), problems))
    assert not wrong, wrong[:5]
    assert not missing, missing


def test_build_branch_honours_a_sample_of_size_4():
    sample = PATTERNS_4_ONLY[::4]
    built, wrong = 0, []
    for p in sample:
        branch = build_branch(p, random.Random(instance_seed(pattern_key(p), 1)))
        if branch is None:
            continue
        built += 1
        problems = geometry_problems(p, branch)
        if problems:
            wrong.append((pattern_key(p), problems))
    assert built >= 0.95 * len(sample)
    assert not wrong, wrong[:5]


def test_build_branch_keeps_assembly_conditions():
    """Assembly conditions are the notation's (the one builder): [1∥d] and [1⊥d] of a Delta."""
    from gapoc.synth.assembly import AssemblyChoice

    pattern = parse_key("R.R.Pa.R|0.0.1.0|0-1||")      # Delta leg
    branch = build_branch(pattern, random.Random(3), branch_number=2)
    assert branch is not None and not geometry_problems(pattern, branch)
    assert [j.name for j in branch.joints] == ["R21", "R22", "Pa23", "R24"]
    for condition in ("parallel", "normal"):
        option = AssemblyChoice(((0, condition), (1, "general")), ())
        legs = build_parallel_mechanism(pattern, 3, option, 3).branches
        axes = [p.direction for leg in legs for p in branch_pairs(leg) if p.kind == "R"]
        if condition == "parallel":
            assert all(is_zero(cross(a, axes[0])) for a in axes)
        else:      # one common normal: the R axes of the three legs span a plane
            normal = cross(axes[0], axes[-1])
            assert all(dot(a, normal) == 0 for a in axes)


@pytest.mark.parametrize("key", ["Pa.R.Pa.Pa|0.1.0.2|0-1||",       # Pa⊥R⊥Pa-Pa; 3∥1
                                 "P.Pa.R.Pa|0.1.0.2|0-1,0-2||"])   # P⊥Pa⊥R⊥Pa; 3∥1
def test_pa_translations_are_generic(key):
    """A Pa's translation (pivot × crank) must not fall on another translation by accident.

    Generic instances of these patterns (gapoc.notation builds them) span
    three translations: (4, 1, 3, 3).  A record of dim 3 comes from instances
    whose Pa translation is parallel to another P or Pa translation; the
    record then calls the branch rank-degenerate and the library drops it.
    """
    record = branch_record(key)
    assert record.numbers == (4, 1, 3, 3)
    assert not record.degenerate


# --------------------------------------------------------------------------
# persistence


def test_float_persistence_agrees_with_exact_motion():
    patterns = list(enumerate_patterns(4, min_joints=2))
    rng = random.Random(11)
    sample = rng.sample(patterns, 300)
    compared, differ = 0, []
    for p in sample:
        branch = build_branch(p, random.Random(instance_seed(pattern_key(p))))
        if branch is None:
            continue
        compared += 1
        exact = relations_after_motion(p, branch)
        floating = relations_after_float_motion(p, branch)
        if exact != floating:
            differ.append((pattern_key(p), exact, floating))
    assert compared >= 290
    assert not differ, differ[:5]
    # both kinds of answer occur in the sample: the comparison is not vacuous
    answers = {all(relations_after_motion(p, b).values())
               for p in sample[:80]
               for b in [build_branch(p, random.Random(instance_seed(pattern_key(p))))]
               if b is not None}
    assert answers == {True, False}


def test_persistence_examples():
    assert branch_record(RRR_PARALLEL).persistent
    r13 = branch_record(RRR_1_3)
    # R1 keeps its direction to the base, R3 to the platform: the platform's motion
    # can keep R3 ∥ R1 (the rotations decide, not where the P's are)
    assert not r13.persistent and r13.conditional
    assert not branch_record("R.R.R.R.R.R|0.1.2.3.1.4|||").conditional   # R2 ∥ R5, both turn
    tsai = branch_record(TSAI)
    assert not tsai.persistent and tsai.conditional
    assert tsai.numbers == (5, 2, 3, 3)
    exact = relations_after_motion(parse_key(RRR_1_3),
                                   build_branch(parse_key(RRR_1_3), random.Random(5)))
    assert exact["parallel"] is False


# --------------------------------------------------------------------------
# the library


@pytest.fixture(scope="module")
def library4(synth_cache):
    return build_library(4, jobs=2)


def test_rank_degenerate_branches_are_left_out(library4, synth_cache):
    record = library4.records[DEGENERATE]
    assert record.degenerate and record.dim == 3 and record.freedom == 4
    assert DEGENERATE not in library4.kept
    assert all(not library4.records[k].degenerate for k in library4.kept)
    redundant = build_library(4, jobs=2, allow_redundant=True)
    assert DEGENERATE in redundant.kept
    assert set(library4.kept) < set(redundant.kept)


def test_counts_add_up(library4):
    lib = library4
    keys = [pattern_key(p) for p in enumerate_patterns(4)]
    assert lib.counts["enumerated"] == len(keys) == len(set(keys))
    assert set(keys) <= set(lib.records)
    assert lib.counts["kept"] == len(lib.kept)
    assert list(lib.kept) == [k for k in keys if k in set(lib.kept)]   # enumeration order
    records = lib.records
    usable = [k for k in keys if records[k].dim and not records[k].degenerate
              and (records[k].persistent or records[k].conditional)]
    assert lib.counts["kept"] + lib.counts["inessential_relations"] == len(usable)
    assert lib.counts["rank_degenerate"] == sum(records[k].degenerate for k in keys)
    assert lib.counts["conditional"] == sum(records[k].conditional for k in keys)
    assert lib.counts["not_persistent"] == sum(not records[k].persistent
                                               and not records[k].conditional for k in keys)
    # a key is left out exactly when a pattern with one relation fewer has its numbers
    # and its qualified POC text (in a conditional pattern, not counting the right angles
    # of a group frame: library.judged_in_the_pm)
    kept = set(lib.kept)
    rng = random.Random(2)
    left_out = [k for k in usable if k not in kept]
    for key in rng.sample(left_out, 40) + rng.sample(list(kept), 40):
        pattern = parse_key(key)
        weaker = [w for w, dropped in weaker_relations(key).items()
                  if not (records[key].conditional and judged_in_the_pm(pattern, dropped))]
        numbers = [(records.get(w) or branch_record(w)) for w in weaker]
        same = any(r.dim and r.numbers == records[key].numbers and r.text == records[key].text
                   for r in numbers)
        assert same == (key not in kept), key


def test_cached_and_uncached_libraries_agree(synth_cache):
    first = build_library(3, jobs=1)                     # computed or read from the session cache
    again = build_library(3, jobs=1)                     # read from the cache
    fresh = build_library(3, jobs=2, cache=False)
    assert again.records == first.records == fresh.records
    assert again.kept == first.kept == fresh.kept
    assert again.counts == fresh.counts
    assert any(synth_cache.glob("branches-v*-j3-*.json"))


@pytest.mark.slow
def test_cached_and_uncached_libraries_agree_at_four_joints(library4, synth_cache):
    again = build_library(4, jobs=1)                     # read from the session cache
    fresh = build_library(4, jobs=2, cache=False)
    assert again.records == library4.records == fresh.records
    assert again.kept == library4.kept == fresh.kept
    assert again.counts == fresh.counts
    assert any(synth_cache.glob("branches-v*-j4-*.json"))


def test_float_screen_agrees_with_exact_numbers(library4):
    rng = random.Random(5)
    keys = rng.sample(list(library4.kept), 60)
    compared, differ = 0, []
    for key in keys:
        pattern = parse_key(key)
        options = assembly_options(pattern)
        for option in rng.sample(options, min(3, len(options))):
            mechanism = build_parallel_mechanism(pattern, 3, option,
                                                 instance_seed(key, compared),
                                                 expected=library4.records[key].numbers)
            if mechanism is None:
                continue
            compared += 1
            screen = float_screen_numbers(mechanism)
            exact = mechanism_numbers(mechanism)
            picked = [(n["dim"], n["rotations"], n["dof"]) for n in (screen, exact)]
            if picked[0] != picked[1]:
                differ.append((key, option, picked))
    assert compared >= 100
    assert not differ, differ[:5]


def test_float_screen_reads_short_twists_beside_long_ones():
    # three classes ⊥ their own d gave directions of 14 digits beside ones of 2 (2T1R's
    # vocabulary): the screen read 4 dimensions and 8 freedoms where there are none
    key = "P.R.R.P|0.1.2.3|0-3,1-2,1-3,2-3|1-2|"
    option = AssemblyChoice(((0, "normal"), (1, "normal"), (2, "normal"), (3, "general")),
                            ((0, "general"),))
    pattern = parse_key(key)
    compared = 0
    for salt in range(8):
        mechanism = build_parallel_mechanism(pattern, 3, option, instance_seed(key, salt),
                                             expected=branch_record(key).numbers)
        if mechanism is None:
            continue
        compared += 1
        screen, exact = float_screen_numbers(mechanism), mechanism_numbers(mechanism)
        assert [screen[k] for k in ("dim", "rotations", "dof")] == \
            [exact[k] for k in ("dim", "rotations", "dof")]
    assert compared >= 4
