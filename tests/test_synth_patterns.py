"""Branch patterns of the synthesiser: keys, canonical form, graphs and Yang-style text.

The text of every pattern is read back by :mod:`gapoc.notation` (another
parser) and built by :func:`gapoc.notation.build_mechanism` (another
builder); the analyser's numbers of that instance must equal the library
record of the pattern — two independent ways to the same numbers.
"""

from __future__ import annotations

import random
import sys
from itertools import combinations
from pathlib import Path

import networkx as nx
import pytest
from networkx.algorithms.isomorphism import categorical_multiedge_match, categorical_node_match

from gapoc.analysis import analyze, choose_reference_point
from gapoc.exact import rank
from gapoc.mechanism import branch_pairs, twist
from gapoc.notation import build_mechanism, parse_structure
from gapoc.synth.branches import branch_record, instance_seed
from gapoc.synth.patterns import (AxisPattern, axis_numbers, canonical, enumerate_patterns,
                                  parse_key, pattern_graph, pattern_key, structure_text)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401  (GAPOC_CACHE for the session)

PATTERNS_4 = list(enumerate_patterns(4))


def _relabelled(pattern: AxisPattern, rng: random.Random) -> AxisPattern:
    """The same pattern with its class numbers permuted (not canonical any more)."""
    classes = sorted(set(pattern.classes))
    image = dict(zip(classes, rng.sample(range(10, 10 + len(classes)), len(classes))))
    return AxisPattern(pattern.kinds, tuple(image[c] for c in pattern.classes),
                         frozenset(tuple(sorted((image[a], image[b])))
                                   for a, b in pattern.perpendicular),
                         tuple(reversed(pattern.concurrent)), tuple(reversed(pattern.coaxial)))


def _isomorphic(p: AxisPattern, q: AxisPattern) -> bool:
    return nx.is_isomorphic(pattern_graph(p), pattern_graph(q),
                            node_match=categorical_node_match("kind", None),
                            edge_match=categorical_multiedge_match("relation", None))


# --------------------------------------------------------------------------
# keys and canonical form


def test_enumeration_size_and_unique_keys():
    keys = [pattern_key(p) for p in PATTERNS_4]
    assert len(keys) == len(set(keys))
    # every pattern of size 1..4 appears, and sizes grow
    assert {p.size for p in PATTERNS_4} == {1, 2, 3, 4}
    assert [p.size for p in PATTERNS_4] == sorted(p.size for p in PATTERNS_4)
    assert pattern_key(AxisPattern(("R",), (0,), frozenset(), (), ())) in keys


def test_parse_key_inverts_pattern_key():
    for p in PATTERNS_4:
        assert parse_key(pattern_key(p)) == p


def test_enumerated_patterns_are_canonical():
    for p in PATTERNS_4:
        assert canonical(p.kinds, p.classes, p.perpendicular, p.concurrent, p.coaxial) == p


def test_relabelled_classes_give_the_same_key():
    rng = random.Random(20240611)
    for p in PATTERNS_4:
        q = _relabelled(p, rng)
        again = canonical(q.kinds, q.classes, q.perpendicular, q.concurrent, q.coaxial)
        assert pattern_key(again) == pattern_key(p)


def test_same_key_iff_isomorphic_graphs():
    by_kinds = {}
    for p in PATTERNS_4:
        by_kinds.setdefault(p.kinds, []).append(p)
    rng = random.Random(7)
    pairs = []
    for kinds in sorted(by_kinds):
        group = by_kinds[kinds]
        every = list(combinations(range(len(group)), 2))
        for i, j in rng.sample(every, min(6, len(every))):
            pairs.append((group[i], group[j]))
    assert len(pairs) > 300
    for p, q in pairs:
        assert (pattern_key(p) == pattern_key(q)) == _isomorphic(p, q), (p, q)
        assert pattern_key(p) != pattern_key(q)  # distinct enumerated patterns
    # the other direction: a relabelled pattern is isomorphic and has the same key
    for p in PATTERNS_4[::25]:
        q = _relabelled(p, rng)
        assert _isomorphic(p, q)
        assert pattern_key(canonical(q.kinds, q.classes, q.perpendicular, q.concurrent,
                                     q.coaxial)) == pattern_key(p)


def test_graph_edges_follow_the_relations():
    tsai = parse_key("R.R.P.R.R|0.1.2.1.0||0-1,3-4|")
    g = pattern_graph(tsai)
    relations = sorted((a, b, d["relation"]) for a, b, d in g.edges(data=True)
                       if d["relation"] != "chain")
    assert relations == [(0, 1, "concurrent"), (0, 4, "parallel"), (1, 3, "parallel"),
                         (3, 4, "concurrent")]
    assert [g.nodes[i]["kind"] for i in g] == ["R", "R", "P", "R", "R"]


# --------------------------------------------------------------------------
# Yang-style text


TEXT_EXAMPLES = [
    ("R.R.Pa.R|0.0.1.0|0-1||", "R∥R⊥Pa⊥R; 4∥1"),                 # Delta leg
    ("R.R.Pa.R|0.0.1.0|||", "R∥R-Pa-R; 4∥1"),                     # the same, pivots general
    ("R.R.P.R.R|0.1.2.1.0||0-1,3-4|", "U-P-U; 5∥1, 4∥2"),         # Tsai leg
    ("R.R.R.P|0.0.0.0|||2-3", "R∥R∥C"),
    ("R.P.R.R|0.0.0.0|||0-1", "C∥R∥R"),
    ("P.R.R.R|0.0.0.0|||", "P∥R∥R∥R"),
    ("R.R.R.R.R|0.0.0.1.1|||", "R∥R∥R-R∥R"),
    ("P.P.P|0.1.2|||", "P-P-P"),
    ("R.R.R|0.1.2||0-1-2|", "R-R-R; concurrent(1,2,3)"),
    ("R.P.R.R.R|0.1.2.3.4|0-1|2-3-4|", "R⊥P-S"),                   # 3-RPS leg
]


@pytest.mark.parametrize("key, text", TEXT_EXAMPLES)
def test_structure_text_examples(key, text):
    assert structure_text(parse_key(key)) == text


def test_distinct_patterns_have_distinct_texts():
    """A text naming two patterns would list one printed type twice in a catalogue."""
    texts = {}
    for p in PATTERNS_4:
        texts.setdefault(structure_text(p), []).append(pattern_key(p))
    shared = {t: keys for t, keys in texts.items() if len(keys) > 1}
    assert not shared, f"{len(shared)} texts name several patterns, e.g. " + \
        "; ".join(f"{t!r}: {keys}" for t, keys in list(shared.items())[:4])


def _groups_by_number(pattern):
    """Parallel groups as sets of printed axis numbers (a C counts once)."""
    numbers = axis_numbers(pattern)
    groups = {}
    for i, c in enumerate(pattern.classes):
        groups.setdefault(c, set()).add(numbers[i])
    return groups


def test_every_structure_text_parses_with_the_same_relations():
    failures = []
    for p in PATTERNS_4:
        text = structure_text(p)
        try:
            parsed = parse_structure(text).branches[0]
        except Exception as error:  # noqa: BLE001 - collected and reported below
            failures.append(f"{pattern_key(p)} -> {text!r}: {error}")
            continue
        groups = _groups_by_number(p)
        wanted = {frozenset(g) for g in groups.values() if len(g) > 1}
        got = {frozenset(r.axes) for r in parsed.relations if r.kind == "parallel"}
        if parsed.axis_count != len(set(axis_numbers(p))) or wanted != got:
            failures.append(f"{pattern_key(p)} -> {text!r}: axes {parsed.axis_count}, "
                            f"parallel groups {sorted(map(sorted, got))}, "
                            f"expected {sorted(map(sorted, wanted))}")
            continue
        group_of = {n: frozenset(g) for g in groups.values() for n in g}
        wanted_perp = {frozenset((frozenset(groups[a]), frozenset(groups[b])))
                       for a, b in p.perpendicular}
        got_perp = {frozenset((group_of[a], group_of[b]))
                    for r in parsed.relations if r.kind == "perpendicular"
                    for a, b in [r.axes]}
        if wanted_perp != got_perp:
            failures.append(f"{pattern_key(p)} -> {text!r}: perpendicular relations differ")
    assert not failures, f"{len(failures)} texts do not read back:\n" + "\n".join(failures[:12])


def test_as_branch_equals_reading_the_text_back():
    """Two ways to the notation's value of a pattern: converted directly, or printed by
    structure_text and read back by parse_structure (what mixed rows once did)."""
    sample = PATTERNS_4 + [p for p in enumerate_patterns(5, helical=True, min_joints=5)
                           if instance_seed(pattern_key(p)) % 37 == 0]
    different = [pattern_key(p) for p in sample
                 if p.as_branch() != parse_structure(structure_text(p)).branches[0]]
    assert not different, different[:12]


def _exact_numbers(mechanism):
    """(dim, rotations, translations, translation_span) by exact ranks at the analyser's o′."""
    o = choose_reference_point(mechanism)
    twists = [twist(p, o) for p in branch_pairs(mechanism.branches[0])]
    dim, rotations = rank(twists), rank([t[:3] for t in twists])
    return dim, rotations, dim - rotations, rank([t[3:] for t in twists])


def _analysed_numbers(mechanism):
    platform = analyze(mechanism)["at_configuration"]["platform"]
    return (platform["dim"], platform["rotations"], platform["translations"],
            platform["translation_span"])


def _generic_numbers(instances):
    """Ranks only drop at special instances: the componentwise maximum is the generic value."""
    dim = max(n[0] for n in instances)
    rotations = max(n[1] for n in instances)
    span = max(n[3] for n in instances)
    return dim, rotations, dim - rotations, span


def test_notation_instances_have_the_library_numbers(synth_cache):
    """Another parser and builder (gapoc.notation) and exact ranks give the record's numbers.

    Two seeds per pattern: an instance may be special by accident (then its
    ranks are lower, never higher); the larger ranks must be the record's.
    """
    sample = [p for p in PATTERNS_4[::6] if p.size >= 2]
    checked, mismatches = 0, []
    for p in sample:
        text = structure_text(p)
        try:
            mechanisms = [build_mechanism(text, seed=seed) for seed in (3, 4)]
        except Exception:  # noqa: BLE001 - texts that do not parse fail the test above
            continue
        record = branch_record(pattern_key(p))
        if not record.dim:
            continue
        checked += 1
        numbers = [_exact_numbers(m) for m in mechanisms]
        above = [n for n in numbers if n[0] > record.dim or n[1] > record.rotations
                 or n[3] > record.translation_span]
        if above or _generic_numbers(numbers) != record.numbers:
            mismatches.append((pattern_key(p), text, numbers, record.numbers))
    assert checked > 500
    assert not mismatches, mismatches[:10]


@pytest.mark.parametrize("key, text", TEXT_EXAMPLES)
def test_analyser_agrees_with_the_record_on_examples(key, text, synth_cache):
    """The full analyser (at the given pose) on notation instances of the literature's legs."""
    assert _analysed_numbers(build_mechanism(text, seed=1)) == branch_record(key).numbers
