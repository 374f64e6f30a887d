"""The POC read-out (gapoc.poc): numbers are ranks, qualifiers are exact relations.

Joint vectors are built with :func:`gapoc.mechanism.twist` from joints with
exact geometry; the read-out must not depend on the frame (rotating every
twist and every joint direction), and its type must not depend on o′.
"""

from __future__ import annotations

import random
from pathlib import Path
from fractions import Fraction

import pytest

from gapoc.exact import cross, rational
from gapoc.floating import FloatSubspace
from gapoc.mechanism import Branch, Joint, branch_pairs, direction_names, twist, Mechanism
from gapoc.motion import cayley_rotation
from gapoc.poc import (POC, InconsistentRecordError, check_record, motion_type, read_poc,
                       record_problems)
from gapoc.subspace import Subspace


def R(name, axis, point):
    return Joint("R", name, axis=tuple(map(rational, axis)), point=tuple(map(rational, point)))


def P(name, axis):
    return Joint("P", name, axis=tuple(map(rational, axis)))


def U(name, a, b, point):
    return Joint("U", name, axes=(tuple(map(rational, a)), tuple(map(rational, b))),
                 point=tuple(map(rational, point)))


def S(name, point):
    return Joint("S", name, point=tuple(map(rational, point)))


def chain_twists(joints, reference_point):
    """Twists and qualifier names of a serial chain at ``reference_point``."""
    branch = Branch("chain", tuple(joints))
    pairs = branch_pairs(branch)
    o = tuple(map(rational, reference_point))
    names = direction_names(Mechanism("m", (branch,)))
    return [twist(p, o) for p in pairs], names


def read_chain(joints, reference_point=(7, -3, 5), span=Subspace.span):
    twists, names = chain_twists(joints, reference_point)
    return read_poc(span(twists, 6), names)


Z = (0, 0, 1)

# (chain, reference point, dim, rotations, translations, translation_span, derived, text)
KNOWN = [
    ("R∥R∥R", [R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0)), R("R3", Z, (1, 3, 0))],
     (7, -3, 5), 3, 1, 2, 2, 0, "[t^2(⊥R1); r^1(∥R1)]"),
    ("R∥R", [R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0))],
     (7, -3, 5), 2, 1, 1, 2, 1, "[t^1 ∪ t^1(derived); r^1(∥R1)]"),
    ("R, o′ on the axis", [R("R1", (1, 2, 2), (1, 1, 1))],
     (2, 3, 3), 1, 1, 0, 0, 0, "[t^0; r^1(∥R1)]"),
    ("R, o′ off the axis", [R("R1", (1, 2, 2), (1, 1, 1))],
     (7, -3, 5), 1, 1, 0, 1, 1, "[t^1(derived); r^1(∥R1)]"),
    ("P", [P("P1", (1, -2, 3))], (7, -3, 5), 1, 0, 1, 1, 0, "[t^1(∥P1); r^0]"),
    ("P-P", [P("P1", (1, 0, 0)), P("P2", (1, 1, 0))],
     (7, -3, 5), 2, 0, 2, 2, 0, "[t^2(∥◇(P1,P2)); r^0]"),
    ("P-P-P", [P("P1", (1, 0, 0)), P("P2", (1, 1, 0)), P("P3", (0, 1, 1))],
     (7, -3, 5), 3, 0, 3, 3, 0, "[t^3; r^0]"),
    ("3 coplanar P", [P("P1", (1, 0, 0)), P("P2", (0, 1, 0)), P("P3", (1, 1, 0))],
     (7, -3, 5), 2, 0, 2, 2, 0, "[t^2(∥◇(P1,P2)); r^0]"),
    ("S, o′ at the centre", [S("S1", (1, 2, 3))], (1, 2, 3), 3, 3, 0, 0, 0, "[t^0; r^3]"),
    ("S, o′ off the centre", [S("S1", (1, 2, 3))], (7, -3, 5), 3, 3, 0, 2, 2,
     "[t^2(derived); r^3]"),
    ("U, o′ at the centre", [U("U1", (1, 0, 0), (0, 1, 1), (4, 4, 4))], (4, 4, 4),
     2, 2, 0, 0, 0, "[t^0; r^2(∥◇(U1a,U1b))]"),
    ("R∥R∥R-P, P ∥ R", [R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0)), R("R3", Z, (1, 3, 0)),
                        P("P4", Z)],
     (7, -3, 5), 4, 1, 3, 3, 0, "[t^3; r^1(∥R1)]"),
    ("R∥R∥R-P, P ⊥ R degenerates", [R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0)),
                                    R("R3", Z, (1, 3, 0)), P("P4", (1, 0, 0))],
     (7, -3, 5), 3, 1, 2, 2, 0, "[t^2(⊥R1); r^1(∥R1)]"),
    ("4 parallel R", [R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0)), R("R3", Z, (1, 3, 0)),
                      R("R4", Z, (5, 1, 0))],
     (7, -3, 5), 3, 1, 2, 2, 0, "[t^2(⊥R1); r^1(∥R1)]"),
]


@pytest.mark.parametrize("case", KNOWN, ids=[c[0] for c in KNOWN])
def test_known_poc_sets(case):
    _, joints, o, dim, rotations, translations, span, derived, text = case
    poc = read_chain(joints, o)
    assert (poc.dim, poc.rotations, poc.translations, poc.translation_span, poc.derived) == \
        (dim, rotations, translations, span, derived)
    assert poc.type == f"{translations}T{rotations}R"
    assert poc.text == text


@pytest.mark.parametrize("case", KNOWN, ids=[c[0] for c in KNOWN])
def test_float_read_out_agrees_with_exact(case):
    _, joints, o = case[:3]
    assert read_chain(joints, o, FloatSubspace.span) == read_chain(joints, o)


def test_qualifiers_only_when_exact():
    """A qualifier is printed only when it describes the subspace exactly."""
    names = [("P1", "P", (1, 0, 0)), ("R2", "R", (0, 1, 0))]
    # a translation along (1000, 0, 1): ⊥R2 holds, but one normal does not fix a line,
    # and it is not ∥P1 (close is not equal)
    line = Subspace.span([(0, 0, 0, 1000, 0, 1)], 6)
    assert read_poc(line, names).text == "[t^1; r^0]"
    # a plane of translations that is not normal to R2 by 1/1000
    plane = Subspace.span([(0, 0, 0, 1, 0, 0), (0, 0, 0, 0, 1, Fraction(1, 1000))], 6)
    assert read_poc(plane, names).text == "[t^2; r^0]"
    # exactly normal: now the qualifier holds and is printed
    plane = Subspace.span([(0, 0, 0, 1, 0, 0), (0, 0, 0, 0, 0, 1)], 6)
    assert read_poc(plane, names).text == "[t^2(⊥R2); r^0]"
    # a translation line normal to two named directions: ⊥◇ fixes it
    line = Subspace.span([(0, 0, 0, 0, 0, 5)], 6)
    assert read_poc(line, names).text == "[t^1(⊥◇(P1,R2)); r^0]"
    # a rotation line not along any named axis
    spin = Subspace.span([(1, 1, 0, 0, 0, 0)], 6)
    assert read_poc(spin, names).text == "[t^0; r^1]"


def test_numbers_without_names_have_no_qualifiers():
    twists, _ = chain_twists([R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 0, 0)),
                              R("R3", Z, (1, 3, 0))], (7, -3, 5))
    assert read_poc(Subspace.span(twists, 6)).text == "[t^2; r^1]"


def _random_space(rng, k):
    vectors = [tuple(Fraction(rng.randint(-5, 5), rng.randint(1, 3)) for _ in range(6))
               for _ in range(k)]
    # make some of them pure rotations/translations so every count occurs
    for i in range(0, k, 3):
        half = rng.choice((0, 3))
        vectors[i] = tuple(0 if half <= j < half + 3 else x for j, x in enumerate(vectors[i]))
    return Subspace.span(vectors, 6)


SPACES = [_random_space(random.Random(seed), 1 + seed % 6) for seed in range(30)]


@pytest.mark.parametrize("space", SPACES)
def test_read_out_laws(space):
    poc = read_poc(space)
    assert poc.dim == space.dim == poc.translations + poc.rotations
    assert poc.translation_span >= poc.translations
    assert 0 <= poc.derived <= poc.rotations          # derived translations come from rotations
    assert poc.derived == poc.translation_span - poc.translations
    assert poc.type == motion_type(poc.translations, poc.rotations)
    assert set(poc.as_dict()) == {"dim", "rotations", "translations", "translation_span",
                                  "derived", "type", "poc"}


def _shift_reference(space, old, new):
    """The same motions measured at o′ = ``new`` instead of ``old``: v += (old − new) × ω."""
    d = tuple(a - b for a, b in zip(old, new))
    rows = [tuple(row[:3]) + tuple(v + m for v, m in zip(row[3:], cross(d, row[:3])))
            for row in space.basis]
    return Subspace.span(rows, 6) if rows else Subspace.zero(6)


@pytest.mark.parametrize("space", SPACES)
def test_type_does_not_depend_on_the_reference_point(space):
    poc = read_poc(space)
    for new in ((1, 0, 0), (Fraction(-2, 3), 5, 7), (100, -100, 3)):
        moved = read_poc(_shift_reference(space, (0, 0, 0), new))
        assert (moved.dim, moved.type) == (poc.dim, poc.type)


def test_reference_point_changes_derived_only_when_it_should():
    """An S read at its centre has no derived translation; elsewhere it has two."""
    twists, _ = chain_twists([S("S1", (1, 2, 3))], (1, 2, 3))
    at_centre = Subspace.span(twists, 6)
    elsewhere = _shift_reference(at_centre, (1, 2, 3), (4, 4, 4))
    assert read_poc(at_centre).derived == 0 and read_poc(elsewhere).derived == 2
    assert read_poc(elsewhere) == read_chain([S("S1", (1, 2, 3))], (4, 4, 4))


def _turn(matrix, v):
    return tuple(sum(matrix[i][j] * v[j] for j in range(3)) for i in range(3))


def _rotate_space(space, matrix):
    rows = [_turn(matrix, row[:3]) + _turn(matrix, row[3:]) for row in space.basis]
    return Subspace.span(rows, 6) if rows else Subspace.zero(6)


FRAMES = [(1, 0, 0), (Fraction(1, 2), Fraction(-1, 3), 2), (3, 5, -7), (0, 0, 1)]


@pytest.mark.parametrize("case", KNOWN, ids=[c[0] for c in KNOWN])
@pytest.mark.parametrize("w", FRAMES)
def test_labels_never_depend_on_the_frame(case, w):
    _, joints, o = case[:3]
    twists, names = chain_twists(joints, o)
    space = Subspace.span(twists, 6)
    matrix = cayley_rotation(w)
    turned_names = [(label, kind, _turn(matrix, d)) for label, kind, d in names]
    assert read_poc(_rotate_space(space, matrix), turned_names) == read_poc(space, names)


@pytest.mark.parametrize("space", SPACES[:10])
def test_float_and_exact_agree_on_random_spaces(space):
    floating = FloatSubspace.span([[float(x) for x in row] for row in space.basis], 6) \
        if space.dim else FloatSubspace.zero(6)
    assert read_poc(floating) == read_poc(space)


def test_poc_value():
    poc = POC(1, 1, 0, 1, 1, "0T1R", "[t^1(derived); r^1]")
    assert poc.as_dict()["poc"] == "[t^1(derived); r^1]"
    assert motion_type(3, 0) == "3T0R"


# -- one reading, one record ------------------------------------------------------------


@pytest.mark.parametrize("record", [
    # the self-contradictory records of issue 11, as gapoc once emitted them
    {"dim": 3, "rotations": 1, "translations": 3, "translation_span": 3, "derived": 0,
     "type": "3T1R", "poc": "[t^3; r^1]"},
    {"dim": 3, "rotations": 2, "translations": 2, "translation_span": 2, "derived": 0,
     "type": "2T2R", "poc": "[t^2; r^2]"},
    {"dim": 2, "rotations": 1, "translations": 1, "translation_span": 2, "derived": 1,
     "type": "1T1R", "poc": "[t^1; r^1]"},
    {"dim": 1, "rotations": 0, "translations": 1, "translation_span": 1, "derived": 0,
     "type": "0T1R", "poc": "[t^1; r^0]"},
    {"dim": 2, "rotations": 0, "translations": 2, "translation_span": 3, "derived": 1,
     "type": "2T0R", "poc": "[t^2 ∪ t^1(derived); r^0]"},
])
def test_inconsistent_records_are_named(record):
    assert record_problems(record)
    with pytest.raises(InconsistentRecordError):
        check_record(record)


@pytest.mark.parametrize("seed", range(60))
def test_float_read_out_is_one_record_near_the_tolerance(seed):
    """Rotation parts at sizes around RANK_TOLERANCE: the record still agrees with itself."""
    import numpy as np
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 7))
    basis = rng.standard_normal((k, 6))
    small = int(rng.integers(0, 4))
    basis[:, :small] *= 10.0 ** rng.uniform(-10, -6)
    poc = read_poc(FloatSubspace.span(basis))
    assert record_problems(poc) == []


def test_every_example_record_is_consistent(example_name, load_example):
    from gapoc.analysis import analyze, report_problems
    from gapoc.mechanism_file import parse_mechanism
    report = analyze(parse_mechanism(load_example(example_name)))
    assert report_problems(report) == []


_CATALOGUE = sorted((Path(__file__).resolve().parents[1] / "catalogue" / "mechanisms").glob("*.json"))


@pytest.mark.parametrize("path", _CATALOGUE, ids=lambda p: p.stem)
def test_every_catalogue_record_is_consistent(path):
    from gapoc.analysis import analyze, report_problems
    from gapoc.mechanism_file import load_mechanism
    report = analyze(load_mechanism(path))
    assert report_problems(report) == []
