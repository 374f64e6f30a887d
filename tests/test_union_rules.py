"""Yang's symbolic union rules (gapoc.rules.union) against the GA engine.

The rules predict a branch's POC numbers from its pattern alone; the engine
(:func:`gapoc.synth.branches.branch_record`) computes exact ranks at generic
integer instances.  Two independent ways to the same numbers, compared on
every default pattern with up to four joints (right angles between any two
classes, up to four; the library's records, shared with the synthesis tests
through the session cache); in the ``slow`` run also the whole default
five-joint enumeration (84 723 patterns) and a sample of it, every helical
pattern with up to four joints (``--with-helical``) and a sample with six
joints; then the SOC units of YANG.md, the laws the rules must obey, and the
input checks.

``python bench/check_union_rules.py`` runs the same comparison on any
enumeration (helical five-joint, six joints) outside the test suite.
"""

from __future__ import annotations

import random
import sys
from collections import Counter
from functools import lru_cache
from itertools import combinations
from pathlib import Path

import pytest

from gapoc.errors import GapocError, NotationError
from gapoc.exact import cross, dot
from gapoc.mechanism import branch_pairs
from gapoc.rules.union import (PredictedPOC, atom_rank, predict_key, predict_poc, span_dim,
                               translation_span_rule)
from gapoc.synth.branches import branch_numbers, branch_record, instance_seed, weaker_keys
from gapoc.synth.instances import build_branch
from gapoc.synth.library import build_library
from gapoc.synth.patterns import AxisPattern, enumerate_patterns, parse_key, pattern_key

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401


@lru_cache(maxsize=None)
def four_joint_keys():
    return tuple(pattern_key(p) for p in enumerate_patterns(4))


@lru_cache(maxsize=None)
def six_joint_sample():
    """Every 400th six-joint pattern of the default enumeration (about 750)."""
    return tuple(pattern_key(p) for p in enumerate_patterns(6, min_joints=6,
                                                            max_perpendicular=1))[::400]


def _disagreements(keys, records=None):
    """``[(key, engine numbers, predicted numbers)]`` where the two differ."""
    out = []
    for key in keys:
        engine = (records[key] if records is not None else branch_record(key)).numbers
        predicted = predict_key(key).numbers
        if engine != predicted:
            out.append((key, engine, predicted))
    return out


def _report(bad):
    kinds = Counter((engine, predicted) for _, engine, predicted in bad)
    lines = [f"{len(bad)} patterns disagree (engine numbers → predicted numbers):"]
    for (engine, predicted), count in kinds.most_common():
        examples = [k for k, e, p in bad if (e, p) == (engine, predicted)][:3]
        lines.append(f"  {engine} → {predicted}: {count}, e.g. {examples}")
    return "\n".join(lines)


# --------------------------------------------------------------------------
# rules against the engine


def test_every_pattern_up_to_four_joints_agrees_with_the_engine(synth_cache):
    """Every default pattern up to four joints: right angles between any two classes
    (up to four), concurrent groups that need not be consecutive."""
    keys = four_joint_keys()
    assert len(keys) == 13549
    assert sum(1 for k in keys if len(parse_key(k).perpendicular) >= 3) > 4000
    library = build_library(4, jobs=2)
    bad = _disagreements(keys, library.records)
    assert not bad, _report(bad)


@pytest.mark.slow   # half a minute: the default run stays near six minutes
def test_default_five_joint_sample_agrees_with_the_engine():
    """Every 97th five-joint pattern with up to four right angles (4 142 of 401 758, what
    ``--max-perpendicular 4`` enumerates; the default has one at five joints and is
    compared whole in the ``slow`` run; all of it: ``bench/check_union_rules.py
    --max-perpendicular 4``)."""
    keys = [pattern_key(p) for p in enumerate_patterns(5, min_joints=5,
                                                        max_perpendicular=4)][::97]
    assert len(keys) > 4100
    assert sum(1 for k in keys if len(parse_key(k).perpendicular) >= 2) > 3000
    bad = _disagreements(keys)
    assert not bad, _report(bad)


@pytest.mark.slow
def test_every_enumerated_branch_agrees_with_the_engine(synth_cache):
    """The synthesiser's default enumeration, every pattern (84 723 up to five joints:
    four right angles up to four joints, one at five)."""
    library = build_library(5, jobs=2)
    keys = [pattern_key(p) for p in enumerate_patterns(5)]
    assert len(keys) == 84723 and set(keys) <= set(library.records)
    bad = _disagreements(keys, library.records)
    assert not bad, _report(bad)


@pytest.mark.slow   # half a minute: the default run stays near six minutes
def test_every_helical_branch_up_to_four_joints_agrees_with_the_engine(synth_cache):
    # one right angle between any two classes (14 930 patterns; two: 25 877, minutes more)
    library = build_library(4, helical=True, max_perpendicular=1, jobs=2)
    keys = [pattern_key(p) for p in enumerate_patterns(4, helical=True, max_perpendicular=1)]
    assert sum(1 for k in keys if "H" in parse_key(k).kinds) > 7000
    bad = _disagreements(keys, library.records)
    assert not bad, _report(bad)


@pytest.mark.slow   # half a minute: the default run stays near six minutes
def test_six_joint_sample_agrees_with_the_engine():
    keys = six_joint_sample()
    assert len(keys) > 500 and all(len(parse_key(k).kinds) == 6 for k in keys)
    bad = _disagreements(keys)
    assert not bad, _report(bad)


# Keys where branch_record once disagreed with the rules: both of the record's instances
# carried a relation the pattern does not state (three axis directions in one plane, or two
# non-adjacent axes at right angles).  build_branch now refuses such instances; the records
# and fresh instances must give the rules' numbers.
NON_GENERIC_RECORDS = (
    "R.R.R.Pa.R|0.1.2.3.0|0-3,2-3||",
    "R.R.P.R.Pa|0.1.2.3.0|0-1,1-2|0-1|",
    "R.P.R.R.R|0.0.1.0.2|0-2||",
    "P.P.R.P.R|0.1.2.2.0|||2-3",
    "Pa.R.P.P.H|0.1.2.1.2|0-1,1-2||",
    "H.R.R.Pa.Pa|0.1.2.3.2|1-2,2-3|1-2|",
)


def _unstated_relation(pattern, branch) -> bool:
    """Whether an instance has perpendicular or coplanar class directions the pattern lacks."""
    directions = {}
    for pair, c in zip(branch_pairs(branch), pattern.classes):
        directions.setdefault(c, pair.direction)
    for a, b in combinations(sorted(directions), 2):
        if dot(directions[a], directions[b]) == 0 and (a, b) not in pattern.perpendicular:
            return True
    for a, b, c in combinations(sorted(directions), 3):
        if dot(cross(directions[a], directions[b]), directions[c]) == 0:
            return True
    return False


@pytest.mark.parametrize("key", NON_GENERIC_RECORDS)
def test_once_non_generic_records_now_agree(key):
    pattern = parse_key(key)
    predicted = predict_key(key).numbers
    assert branch_record(key).numbers == predicted
    for salt in (0, 1):
        branch = build_branch(pattern, random.Random(instance_seed(key, salt)))
        assert not _unstated_relation(pattern, branch), (key, salt)
    fresh = Counter()
    for seed in range(15):
        branch = build_branch(pattern, random.Random(1000 + seed))
        if branch is not None:
            assert not _unstated_relation(pattern, branch), (key, seed)
            fresh[branch_numbers(branch)] += 1
    assert set(fresh) == {predicted}, (key, fresh)


# --------------------------------------------------------------------------
# the SOC units of YANG.md


SOC_UNITS = [
    # key, (dim, rotations, translations, translation_span), text, engine can build it
    ("R.R|0.0|||", (2, 1, 1, 2), "[t^1 ∪ t^1(derived); r^1(∥R1)]", True),
    ("R.R.R|0.0.0|||", (3, 1, 2, 2), "[t^2(⊥R1); r^1(∥R1)]", True),
    ("R.R.R.R|0.0.0.0|||", (3, 1, 2, 2), "[t^2(⊥R1); r^1(∥R1)]", True),
    ("P.P|0.1|||", (2, 0, 2, 2), "[t^2(∥◇(P1,P2)); r^0]", True),
    ("P.P.P|0.1.2|||", (3, 0, 3, 3), "[t^3; r^0]", True),
    ("R.R.R.P|0.0.0.0|||", (4, 1, 3, 3), "[t^3; r^1(∥R1)]", True),
    ("R.R.R.P|0.0.0.1|0-1||", (3, 1, 2, 2), "[t^2(⊥R1); r^1(∥R1)]", True),
    ("R.R.R.P|0.0.0.0|||2-3", (4, 1, 3, 3), "[t^3; r^1(∥R1)]", True),
    ("R.P.R.R|0.0.0.0|||0-1", (4, 1, 3, 3), "[t^3; r^1(∥R1)]", True),
    ("P.R.R.R|0.0.0.0|||", (4, 1, 3, 3), "[t^3; r^1(∥R2)]", True),
    ("R.R.Pa.R|0.0.1.0|0-1||", (4, 1, 3, 3), "[t^3; r^1(∥R1)]", True),
    ("R.R.R.R|0.0.1.1|||", (4, 2, 2, 3), "[t^2 ∪ t^1(derived); r^2(∥◇(R1,R3))]", True),
    ("R.R.R.R.R|0.0.0.1.1|||", (5, 2, 3, 3), "[t^3; r^2(∥◇(R1,R4))]", True),
    ("R.R.R.R.R.R|0.0.0.1.1.1|||", (5, 2, 3, 3), "[t^3; r^2(∥◇(R1,R4))]", True),
    ("R.R.R|0.1.2||0-1-2|", (3, 3, 0, 2), "[t^2(derived); r^3]", True),
    ("R.P.R.R.R|0.1.2.3.4|0-1|2-3-4|", (5, 3, 2, 3), "[t^2(⊥R1) ∪ t^1(derived); r^3]", True),
    ("P.R.R.R.R|0.1.2.3.4|0-1|2-3-4|", (5, 3, 2, 3), "[t^2(⊥R2) ∪ t^1(derived); r^3]", True),
    ("R.R.P.R.R|0.1.2.1.0||0-1,3-4|", (5, 2, 3, 3), "[t^3; r^2(∥◇(R1,R2))]", True),
    ("R.R.P.R.R.R|0.1.2.3.4.5||0-1,3-4-5|", (6, 3, 3, 3), "[t^3; r^3]", True),
    ("R.R.R.R.R.R|0.1.2.3.4.5|||", (6, 3, 3, 3), "[t^3; r^3]", True),
    # S-P-S: the engine's instances fix an S's axes, so two S cannot be built here
    ("R.R.R.P.R.R.R|0.1.2.3.4.5.6||0-1-2,4-5-6|", (6, 3, 3, 3), "[t^3; r^3]", False),
    ("R.P|0.0|||0-1", (2, 1, 1, 2), "[t^1(∥P2) ∪ t^1(derived); r^1(∥R1)]", True),
    ("R.R|0.1||0-1|", (2, 2, 0, 2), "[t^2(derived); r^2(∥◇(R1,R2))]", True),
    ("H|0|||", (1, 1, 0, 1), "[t^1(derived); r^1(∥H1)]", True),
    ("Pa|0|||", (1, 0, 1, 1), "[t^1; r^0]", True),
]


@pytest.mark.parametrize("key, numbers, text, buildable", SOC_UNITS)
def test_soc_units_of_the_table(key, numbers, text, buildable):
    poc = predict_key(key)
    assert poc.numbers == numbers
    assert poc.text == text
    assert poc.derived == numbers[3] - numbers[2]
    if buildable:
        assert branch_record(key).numbers == numbers


def test_idle_spin_of_s_p_s():
    poc = predict_key("R.R.R.P.R.R.R|0.1.2.3.4.5.6||0-1-2,4-5-6|")
    assert poc.dim == 6 < len(parse_key("R.R.R.P.R.R.R|0.1.2.3.4.5.6||0-1-2,4-5-6|").kinds)
    assert "saturation: dim 6 < Σf 7" in poc.rule_trace


# --------------------------------------------------------------------------
# the trace names the rules


def test_trace_names_the_rules_used():
    perpendicular = predict_key("R.R.R.P|0.0.0.1|0-1||").rule_trace
    assert "rule 4: R1∥R2∥R3 → t²(⊥R1), t → 2" in perpendicular
    assert "rule 7: P4 t¹(∥P4) lies in the translations: adds nothing" in perpendicular
    assert any(line.startswith("rule 3: planar") for line in perpendicular)
    parallel = predict_key("R.R.R.P|0.0.0.0|||").rule_trace
    assert "rule 7: P4 adds t¹(∥P4), t → 3" in parallel
    tsai = predict_key("R.R.P.R.R|0.1.2.1.0||0-1,3-4|").rule_trace
    assert any(line.startswith("rule 9:") for line in tsai)
    rps = predict_key("R.P.R.R.R|0.1.2.3.4|0-1|2-3-4|").rule_trace
    assert "rule 10: R1 against the S → t¹(⊥R1), t → 1" in rps
    sphere = predict_key("R.R.R|0.1.2||0-1-2|").rule_trace
    assert any(line.startswith("rule 6:") for line in sphere)
    coax = predict_key("R.R.R.P|0.0.0.0|||2-3").rule_trace
    assert any("rule 5" in line for line in coax)
    for key in four_joint_keys()[::97]:
        trace = predict_key(key).rule_trace
        assert trace[0].startswith("rule 1:") and trace[-1].startswith("saturation:")


# --------------------------------------------------------------------------
# laws the rules must obey


def _relabelled(pattern):
    """The same pattern with its class numbers reversed (not canonical)."""
    top = max(pattern.classes)
    flip = {c: top - c for c in pattern.classes}
    return AxisPattern(pattern.kinds, tuple(flip[c] for c in pattern.classes),
                         frozenset(tuple(sorted((flip[a], flip[b])))
                                   for a, b in pattern.perpendicular),
                         pattern.concurrent, pattern.coaxial)


def test_class_numbers_do_not_matter():
    for key in four_joint_keys():
        pattern = parse_key(key)
        assert predict_poc(_relabelled(pattern)).numbers == predict_poc(pattern).numbers, key


def test_dropping_a_relation_never_lowers_a_rank():
    """Ranks are lower semicontinuous: a pattern with one relation fewer is more generic."""
    checked = 0
    for key in four_joint_keys():
        poc = predict_key(key)
        for weaker in weaker_keys(key):
            other = predict_key(weaker)
            assert other.dim >= poc.dim, (key, weaker)
            assert other.rotations >= poc.rotations, (key, weaker)
            assert other.translation_span >= poc.translation_span, (key, weaker)
            checked += 1
    assert checked > 1000


def test_numbers_are_consistent_and_saturate():
    for key in four_joint_keys():
        poc = predict_key(key)
        size = len(parse_key(key).kinds)
        assert poc.dim == poc.rotations + poc.translations <= min(6, size)
        assert poc.translations <= poc.translation_span <= min(3, poc.dim)
        assert poc.rotations <= 3


# --------------------------------------------------------------------------
# generic position on named subspaces


def test_span_dim_counting_rules():
    pattern = parse_key("R.R.P.R|0.0.1.2|0-1||")
    assert span_dim(pattern, []) == 0
    assert span_dim(pattern, [("plane", 0), ("plane", 2)]) == 3
    assert span_dim(pattern, [("plane", 0), ("line", 1)]) == 2  # P3 ⊥ R2: in the plane
    assert span_dim(pattern, [("plane", 0), ("line", 2)]) == 3
    assert span_dim(pattern, [("line", 0), ("line", 1), ("line", 2)]) == 3
    assert span_dim(pattern, [("line", 0), ("space",)]) == 3


def test_atom_rank_is_a_matroid_rank():
    pattern = parse_key("R.R.P.R|0.0.1.2|0-1||")
    atoms = [("plane", 0), ("plane", 0), ("line", 1), ("line", 2), ("space",), ("plane", 2)]
    for size in range(len(atoms) + 1):
        for subset in combinations(range(len(atoms)), size):
            chosen = [atoms[i] for i in subset]
            rank = atom_rank(pattern, chosen)
            assert 0 <= rank <= min(3, len(chosen))
            for extra in set(range(len(atoms))) - set(subset):
                grown = atom_rank(pattern, chosen + [atoms[extra]])
                assert rank <= grown <= rank + 1
    assert atom_rank(pattern, [("plane", 0)] * 3) == 2
    assert atom_rank(pattern, [("plane", 0), ("plane", 0), ("line", 1)]) == 2


def test_translation_span_rule():
    assert translation_span_rule(0, 2) == 2
    assert translation_span_rule(1, 2, planar=True) == 2
    assert translation_span_rule(1, 2) == 3
    assert translation_span_rule(3, 0, spherical=True) == 2
    assert translation_span_rule(3, 0) == 3
    assert translation_span_rule(2, 0) == 2
    assert translation_span_rule(3, 1) == 3


# --------------------------------------------------------------------------
# input checks


@pytest.mark.parametrize("pattern, words", [
    (AxisPattern(("R", "Q"), (0, 1), frozenset(), (), ()), "unknown joint kind 'Q'"),
    (AxisPattern(("R", "R"), (0,), frozenset(), (), ()), "2 joints but 1 classes"),
    (AxisPattern((), (), frozenset(), (), ()), "at least one joint"),
    (AxisPattern(("R", "P"), (0, 1), frozenset({(0, 3)}), (), ()), "perpendicular pair"),
    (AxisPattern(("R", "P"), (0, 1), frozenset(), ((0, 1),), ()), "concurrent group"),
    (AxisPattern(("R", "R"), (0, 0), frozenset(), ((0, 1),), ()), "non-parallel"),
    (AxisPattern(("R", "P"), (0, 1), frozenset(), (), ((0, 1),)), "coaxial pair"),
])
def test_malformed_patterns_are_refused(pattern, words):
    with pytest.raises(NotationError, match=words):
        predict_poc(pattern)


def test_malformed_key_is_refused():
    with pytest.raises(GapocError, match="pattern key"):
        predict_key("R.R|0")
    with pytest.raises(NotationError, match="needs the field"):
        predict_poc(("R", "R"))


def test_result_is_a_value():
    poc = predict_key("R.R.R|0.0.0|||")
    assert isinstance(poc, PredictedPOC)
    assert poc == predict_key("R.R.R|0.0.0|||")
    assert hash(poc) == hash(predict_key("R.R.R|0.0.0|||"))
