"""The assembly vocabulary of issue 8: one R axis through a common point, and several
classes ⊥ one and the same direction (the brute force's one ``d`` and one ``o``).
"""

from __future__ import annotations

import pytest

from gapoc.analysis import analyze
from gapoc.exact import cross, dot, is_zero
from gapoc.mechanism import branch_pairs
from gapoc.notation import build_mechanism
from gapoc.synth.assembly import (AssemblyChoice, assembly_options, assembly_text,
                                  build_parallel_mechanism, centre_groups, is_weaker)
from gapoc.synth.branches import branch_record
from gapoc.synth.naming import is_instance_of
from gapoc.synth.normal_form import mechanism_legs
from gapoc.synth.patterns import parse_key
from gapoc.synth.search import AssemblyTask, evaluate_assemblies

RPRP = "R.P.R.P|0.1.2.3|1-2,2-3||"          # R-P⊥R⊥P
PURR = "P.R.R.R|0.1.2.3|0-1,0-2,0-3,1-2|1-2|"   # P⊥U-R; 3⊥1, 4⊥1, 3⊥2


def _type(structure, seed=1):
    report = analyze(build_mechanism(structure, seed=seed), at_configuration=False)
    return report["platform"]["type"], report["dof"]


def test_one_shared_direction_is_not_two_directions():
    # R-P⊥R⊥P with R1 and R3 ⊥ one d and R1 through o is 1T2R to first order at every
    # pose (DOF 3), but shaky: each leg's orientations {Rot(r1)Rot(r3)} are tangent at
    # the identity to the rotations ⊥ d with different second-order terms, so the
    # platform does not turn (200 projected steps of 0.02 turn it by < 2e-5°): 1T0R,
    # DOF 1, constraint singular (bench/bruteforce/results.md).  With d and d2 it is
    # 1T0R, DOF 1 at first order too.
    for seed in (1, 2):
        shared = analyze(build_mechanism("3-{-R-P⊥R⊥P-}[1⊥d, 3⊥d, 1@o]", seed=seed),
                         at_configuration=False)
        assert (shared["platform"]["type"], shared["dof"]) == ("1T0R", 1)
        assert shared["full_cycle"]["first_order_dof"] == 3
        assert shared["full_cycle"]["constraint_singular"] is True
        assert shared["full_cycle"]["clear"] is True
        assert _type("3-{-R-P⊥R⊥P-}[1⊥d, 3⊥d2, 1@o]", seed) == ("1T0R", 1)


def test_centres_address_groups_then_single_r_axes():
    pattern = parse_key(PURR)
    assert centre_groups(pattern) == [(1, 2), (3,)]
    with_lines = assembly_options(pattern, prismatic=True)
    without = assembly_options(pattern, prismatic=True, lines=False, shared=False)
    assert len(without) == 3 ** 4 * 2
    texts = {assembly_text(pattern, o) for o in with_lines}
    assert "[4∥d, 4@o]" in texts and "[4@o]" in texts
    assert not any("4@o" in assembly_text(pattern, o) for o in without)
    # at most one single R axis through a point, and every option once
    assert len(texts) == len(with_lines)


def test_shared_options_and_their_order():
    pattern = parse_key(RPRP)
    shared = [o for o in assembly_options(pattern) if o.shared]
    # every set of two or more of the four classes ⊥ one d (11), times R1 / R3 at o or not
    assert len(shared) == 11 * 3
    both = next(o for o in shared if assembly_text(pattern, o) == "[1⊥d, 3⊥d]")
    apart = AssemblyChoice(both.directions, both.centres)
    assert assembly_text(pattern, apart) == "[1⊥d, 3⊥d2]"
    assert is_weaker(apart, both) and not is_weaker(both, apart)
    # the normal form tells them apart
    assert mechanism_legs([pattern] * 3, apart) != mechanism_legs([pattern] * 3, both)


def test_the_search_finds_the_shared_direction_and_the_line_through_a_point():
    record = branch_record(RPRP)
    _, accepted, _ = evaluate_assemblies(AssemblyTask(RPRP, 1, 2, 3, False, record.numbers))
    pattern = parse_key(RPRP)
    assert [assembly_text(pattern, o) for o in accepted] == ["[1⊥d, 3⊥d, 1@o]"]
    mechanism = build_parallel_mechanism(pattern, 3, accepted[0], seed=3)
    assert is_instance_of([pattern] * 3, accepted[0], mechanism)
    # the instance: the R1 axes meet in one point, R1 and R3 of all legs ⊥ one direction
    lines = [branch_pairs(b)[0] for b in mechanism.branches]
    normal = cross(lines[0].direction, lines[1].direction)
    assert all(dot(normal, b_pairs.direction) == 0 for b in mechanism.branches
               for b_pairs in (branch_pairs(b)[0], branch_pairs(b)[2]))
    gap = [tuple(x - y for x, y in zip(line.point, lines[0].point)) for line in lines]
    assert all(dot(g, cross(lines[0].direction, line.direction)) == 0
               for g, line in zip(gap, lines))


def test_three_translation_targets_keep_their_options(monkeypatch):
    # every leg of a 3T target holds all translations: where an axis lies changes nothing,
    # and the search there offers neither single-axis centres nor shared directions
    import gapoc.synth.search as search

    asked = []

    def recording(pattern, **options):
        asked.append(options)
        return assembly_options(pattern, **options)

    monkeypatch.setattr(search, "assembly_options", recording)
    key = "P.R.R.R|0.1.1.1|||"
    numbers = branch_record(key).numbers
    search.evaluate_assemblies(AssemblyTask(key, 3, 1, 4, False, numbers))
    search.evaluate_assemblies(AssemblyTask(RPRP, 2, 1, 3, False, branch_record(RPRP).numbers))
    assert asked == [dict(prismatic=False, lines=False, shared=False),
                     dict(prismatic=True, lines=True, shared=True)]


def test_naming_checks_a_single_axis_centre():
    pattern = parse_key(RPRP)
    through = next(o for o in assembly_options(pattern)
                   if assembly_text(pattern, o) == "[1@o]")
    general = next(o for o in assembly_options(pattern) if o.is_general)
    built = build_parallel_mechanism(pattern, 3, general, seed=5)
    assert built is not None and is_instance_of([pattern] * 3, general, built)
    assert not is_instance_of([pattern] * 3, through, built)
    on_point = build_parallel_mechanism(pattern, 3, through, seed=5)
    assert on_point is not None and is_instance_of([pattern] * 3, through, on_point)
    assert not is_zero(cross(branch_pairs(on_point.branches[0])[0].direction,
                             branch_pairs(on_point.branches[1])[0].direction))
