"""The kinematic normal form (:mod:`gapoc.synth.normal_form`): one row per chain.

Unit tests on writings (C against R∥P, commuting P/Pa, an R and a P along its
axis, pairs that do not commute, assemblies), isomorphism of topology graphs
across legs, special cases, and the columns of a real synthesis.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import pytest

from gapoc.synth.assembly import AssemblyChoice
from gapoc.synth.mixed import MixedAssembly
from gapoc.synth.normal_form import (SAME, SEPARATOR, collapse_rows, is_special_case, leg_writing,
                                     mechanism_key, mechanism_legs, orbit, same_mechanism,
                                     topology_graph)
from gapoc.synth.patterns import parse_key

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401


def _legs(key, n=3, directions=(), centres=()):
    pattern = parse_key(key)
    return mechanism_legs([pattern] * n, AssemblyChoice(tuple(directions), tuple(centres)))


def _same(a, b, **options):
    return mechanism_key(_legs(a, **options)) == mechanism_key(_legs(b, **options))


# --- one chain, several writings -------------------------------------------

def test_a_c_is_an_r_and_a_p_along_its_axis_in_either_order():
    c = "R.P.P.P|0.0.1.2|||0-1"                          # C-P-P
    assert _same(c, "R.P.P.P|0.0.1.2|||")                # R∥P-P-P
    assert _same(c, "P.R.P.P|0.0.1.2|||")                # P∥R-P-P
    assert _same(c, "R.P.P.P|0.1.2.0|||")                # R-P-P-P; 4∥1: P4 slides past P2, P3


def test_two_translations_side_by_side_commute():
    assert _same("P.P.R|0.1.1|||", "P.P.R|0.1.0|||")      # R∥P2 or R∥P1: the P's swap
    assert _same("P.Pa.R|0.1.2|||", "Pa.P.R|0.1.2|||")    # a P and a Pa
    assert _same("Pa.Pa.P|0.1.2|||", "Pa.P.Pa|0.1.2|||")


def test_an_r_and_a_p_along_its_axis_commute():
    assert _same("R.P.R|0.0.1|||", "P.R.R|0.0.1|||")
    assert _same("R.R.P|0.1.1|||", "R.P.R|0.1.1|||")      # P∥R2 moves before R2


def test_pairs_that_do_not_commute_stay_apart():
    assert not _same("R.P|0.1|||", "P.R|0.1|||")          # P not along the R axis
    assert not _same("R.R.P|0.1.0|||", "R.P.R|0.0.1|||")  # P∥R1 but next to R2
    assert not _same("R.Pa|0.0|||", "Pa.R|0.0|||")        # a Pa's translation turns with R
    assert not _same("R.R|0.0|||", "R.R|0.1|||")          # relations count


def test_the_assembly_is_part_of_the_chain():
    key = "P.R.R.R|0.1.1.1|||"
    assert mechanism_key(_legs(key, directions=((1, "parallel"),))) != \
        mechanism_key(_legs(key, directions=((1, "normal"),)))
    # a commuting swap carries the condition with the axis it is on
    assert mechanism_key(_legs("R.P.R|0.0.1|||", directions=((0, "parallel"),))) == \
        mechanism_key(_legs("P.R.R|0.0.1|||", directions=((0, "parallel"),)))
    assert mechanism_key(_legs("R.P.R|0.0.1|||", directions=((0, "parallel"),))) != \
        mechanism_key(_legs("P.R.R|0.0.1|||", directions=((1, "parallel"),)))


def test_the_orbit_renumbers_every_relation():
    word, leg, assembly = leg_writing(parse_key("R.R.P.R|0.1.1.2||0-1|"), {1: "normal"},
                                      {0: "common"})
    writings = orbit(word, leg, assembly)
    assert {w for w, _, _ in writings} == {("R", "R", "P", "R"), ("R", "P", "R", "R")}
    moved = next((l, a) for w, l, a in writings if w == ("R", "P", "R", "R"))
    assert ("conc", (0, 2)) in moved[0] and ("par", 1, 2) in moved[0]
    assert ("common", (0, 2)) in moved[1] and ("normal", 1) in moved[1]


# --- isomorphism across legs and rows --------------------------------------

def test_identical_mechanisms_are_found_across_legs():
    a, b = parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.R.R.R|0.1.1.1|||")
    c_leg = parse_key("R.P.R.R|0.0.0.0|||0-1")           # C∥R∥R
    c_other = parse_key("R.R.R.P|0.0.0.0|||")            # R∥R∥R∥P: the same chain

    def uniform(legs):
        return mechanism_legs(legs, MixedAssembly.uniform(legs, "parallel"))

    first = topology_graph(uniform([a, a, c_leg]))
    second = topology_graph(uniform([c_other, a, a]))
    assert same_mechanism(first, second)                 # legs in another order, rewritten
    third = topology_graph(uniform([b, a, c_leg]))
    assert not same_mechanism(first, third)
    general = topology_graph(mechanism_legs([a, a, c_leg], MixedAssembly()))
    assert not same_mechanism(first, general)            # the assembly differs


def test_a_symmetric_row_and_a_mixed_row_of_one_leg_are_one_mechanism():
    leg = parse_key("P.R.R.R|0.1.1.1|||")
    symmetric = mechanism_legs([leg] * 3, AssemblyChoice(((1, "parallel"),), ()))
    mixed = mechanism_legs([leg] * 3, MixedAssembly.uniform([leg] * 3, "parallel"))
    assert same_mechanism(topology_graph(symmetric), topology_graph(mixed))


def test_a_symmetric_key_is_its_graph():
    """collapse_rows groups symmetric rows by key alone: on every kept pattern up to three
    joints (general and every-class-∥ assemblies), one key means isomorphic graphs and
    two keys graphs that are not."""
    from gapoc.synth.library import build_library

    library = build_library(3, cache=False)
    rows = []
    for key in library.kept:
        pattern = parse_key(key)
        for condition in ("general", "parallel"):
            choice = AssemblyChoice(tuple((c, condition) for c in sorted(set(pattern.classes))),
                                    ())
            legs = mechanism_legs([pattern] * 3, choice)
            rows.append((mechanism_key(legs), topology_graph(legs), sorted(pattern.kinds)))
    assert len({key for key, _, _ in rows}) < len(rows)       # some writings are twins
    for (key1, graph1, joints1), (key2, graph2, joints2) in itertools.combinations(rows, 2):
        if joints1 == joints2:                  # other joints: other edge kinds, no match
            assert (key1 == key2) == same_mechanism(graph1, graph2), (key1, key2)


# --- special cases -----------------------------------------------------------

def test_extra_relations_on_one_chain_are_a_special_case():
    family = _legs("P.P.P.R|0.1.2.3|||")                  # 3-PPPR
    special = _legs("P.P.R.P|0.1.2.2|||2-3")               # 3-PPC: the R along the last P
    assert is_special_case(family, special) and not is_special_case(special, family)
    assert not is_special_case(family, family)            # equal is a twin, not special
    assert not is_special_case(_legs("P.P.R.P|0.1.2.3|||"), _legs("P.P.P.R|0.1.2.3|||"))


def test_a_special_case_needs_an_assembly_at_least_as_strong():
    family = _legs("P.R.R.R|0.1.1.1|||", directions=((1, "parallel"),))
    stronger = _legs("P.R.R.R|0.0.0.0|||", directions=((0, "parallel"),))
    weaker = _legs("P.R.R.R|0.0.0.0|||")
    assert is_special_case(family, stronger)
    assert not is_special_case(family, weaker)


def _row(key, assembly, n=3, **values):
    row = {"structure": key, "type": "3T0R", "branch_structures": key.split("|")[0].replace(".", "-"),
           "over_constraints": 0, "coupling_degree": 1, "actuation": "",
           "verified": True, "_patterns": [parse_key(key)] * n, "_assembly": assembly}
    row.update(values)
    return row


def test_collapse_keeps_the_best_writing_and_lists_the_others():
    general = AssemblyChoice((), ())
    rows = [_row("R.P.P.P|0.0.1.2|||0-1", general, over_constraints=3),
            _row("P.R.P.P|0.0.1.2|||", general, over_constraints=0),
            _row("R.P.P.P|0.0.1.2|||", general, over_constraints=1),
            _row("P.R.P.P|0.1.2.3|||", general, over_constraints=4),
            _row("P.P.R.P|0.1.2.3|||", general, verified=False)]
    pairs, counts = collapse_rows([(r, object()) for r in rows])
    kept = [r for r, _ in pairs]
    assert kept == [rows[3], rows[4]]                     # the C chain is a special case
    assert rows[1]["variants"] == SEPARATOR.join(["R.P.P.P|0.0.1.2|||", "R.P.P.P|0.0.1.2|||0-1"])
    assert rows[3]["special_cases"] == SAME.join(["P.R.P.P|0.0.1.2|||", "R.P.P.P|0.0.1.2|||",
                                                  "R.P.P.P|0.0.1.2|||0-1"])
    assert counts == {"rows_before_normal_form": 4, "twin_groups": 1, "twin_rows": 2,
                      "special_cases": 1}
    assert rows[4]["variants"] == rows[4]["special_cases"] == ""


# --- on a synthesis ------------------------------------------------------------

def test_a_synthesis_has_one_row_per_chain(synthesis):
    result = synthesis("1T0R", max_joints=3)
    counts = result.counts
    assert counts["accepted"] == len(result.rows)
    assert counts["rows_before_normal_form"] == \
        counts["accepted"] + counts["twin_rows"] + counts["special_cases"]
    assert counts["twin_rows"] > 0 and counts["special_cases"] > 0     # the test can fail
    keys = [row["structure"] for row in result.rows]
    assert len(set(keys)) == len(keys)
    variants = [t for row in result.rows for t in row["variants"].split(SEPARATOR) if t]
    special = [t for row in result.rows for t in row["special_cases"].split(SEPARATOR) if t]
    assert not set(variants + special) & set(keys)        # a listed writing is no row
    chains = {t.split(SAME)[0]: t.split(SAME)[1:] for t in special}
    assert len(chains) == counts["special_cases"]         # one may sit under two families
    assert len(variants) + sum(len(v) for v in chains.values()) == counts["twin_rows"]
    assert "2-{-C-}[1∥d]" in chains                      # the C under P-R with P ∥ d


def test_a_listed_writing_is_the_same_mechanism(synthesis):
    """Every variant, rebuilt from its text, gives the kept row's motion."""
    import gapoc

    result = synthesis("3T0R", max_joints=3)
    checked = 0
    for row in result.rows:
        for text in row["variants"].split(SEPARATOR):
            if text:
                report = gapoc.analyze(text)
                assert (report.platform.type, report.dof) == (row["type"], row["dof"])
                checked += 1
    assert checked >= 2


def test_a_special_case_keeps_its_catalogue_name():
    general = AssemblyChoice(((0, "general"), (1, "general")), ())
    family = _row("P.R.R.R|0.1.1.1|||", general)                      # 3-PRRR
    crr = _row("R.P.R.R|0.0.0.0|||0-1", AssemblyChoice(((0, "general"),), ()))   # 3-CRR
    pairs, counts = collapse_rows([(family, None), (crr, None)])
    assert [r for r, _ in pairs] == [family] and counts["special_cases"] == 1
    assert family["special_cases"] == "R.P.R.R|0.0.0.0|||0-1 (known: 3-CRR)"


def test_a_mixed_row_is_compared_with_mixed_rows_only():
    """A mixed row stands for its leg classes: it stays beside the symmetric row of its
    chain, and two mixed writings of one chain are one row."""
    leg, other = "P.P.P.R|0.1.2.0|||", "P.P.P.R|0.1.2.1|||"      # R ∥ P1, R ∥ P2: one chain
    symmetric = _row(leg, AssemblyChoice(((0, "parallel"),), ()), n=4)
    legs = [parse_key(leg)] * 2 + [parse_key(other)] * 2
    mixed = _row(leg, MixedAssembly.uniform(legs, "parallel"), n=4, structure="A")
    mixed["_patterns"] = legs
    turned = legs[2:] + legs[:2]
    swapped = _row(leg, MixedAssembly.uniform(turned, "parallel"), n=4, structure="B")
    swapped["_patterns"] = turned
    pairs, counts = collapse_rows([(symmetric, None), (mixed, None), (swapped, None)])
    assert [r for r, _ in pairs] == [symmetric, mixed]
    assert mixed["variants"] == "B" and counts["twin_rows"] == 1


def _built(key, directions, text, seed=1):
    from gapoc.notation import build_mechanism

    return _row(key, AssemblyChoice(tuple(directions), ()), structure=text), \
        build_mechanism(text, seed=seed)


def test_a_relation_the_assembly_forces_makes_a_special_case_by_geometry():
    # the labels of the second state no R4 ∥ R2, yet its instance has it (4∥d2 and R2 ∥ d
    # with P ⊥ both leave d2 ∥ d): the geometry is the first's and P ⊥ R1 more
    family = _built("R.R.P.R|0.1.2.1|1-2||", [(1, "parallel")], "3-{-R-R⊥P⊥R-; 4∥2}[2∥d]")
    special = _built("R.R.P.R|0.1.2.3|0-2,1-2,2-3||", [(1, "parallel"), (3, "parallel")],
                     "3-{-R-R⊥P⊥R-; 3⊥1}[2∥d, 4∥d2]")
    assert not is_special_case(mechanism_legs(family[0]["_patterns"], family[0]["_assembly"]),
                               mechanism_legs(special[0]["_patterns"], special[0]["_assembly"]))
    pairs, counts = collapse_rows([family, special])
    assert [r for r, _ in pairs] == [family[0]] and counts["special_cases"] == 1
    assert family[0]["special_cases"] == "3-{-R-R⊥P⊥R-; 3⊥1}[2∥d, 4∥d2]"


def test_two_label_sets_of_one_geometry_are_one_row():
    first = _built("Pa.P.R.R|0.1.2.1|0-1|2-3|", [(0, "parallel"), (1, "normal")],
                   "3-{-Pa⊥P∥U-}[1∥d, 2⊥d2]", seed=1)
    second = _built("Pa.P.R.R|0.1.2.1|0-1|2-3|", [(0, "normal"), (1, "parallel")],
                    "3-{-Pa⊥P∥U-}[1⊥d, 2∥d2]", seed=2)
    assert mechanism_key(mechanism_legs(first[0]["_patterns"], first[0]["_assembly"])) != \
        mechanism_key(mechanism_legs(second[0]["_patterns"], second[0]["_assembly"]))
    pairs, counts = collapse_rows([second, first])
    assert len(pairs) == 1 and counts["twin_groups"] == counts["twin_rows"] == 1
    kept = pairs[0][0]
    assert {kept["structure"], kept["variants"]} == {"3-{-Pa⊥P∥U-}[1∥d, 2⊥d2]",
                                                     "3-{-Pa⊥P∥U-}[1⊥d, 2∥d2]"}


def test_a_twin_by_geometry_keeps_the_catalogue_name_of_its_writings():
    from gapoc.notation import build_mechanism
    from gapoc.synth.naming import known_name

    mechanism = build_mechanism("3-{-P-R∥R∥R-}", seed=1)       # one instance for both rows
    general = AssemblyChoice(((0, "general"), (1, "general")), ())
    named = _row("P.R.R.R|0.1.1.1|||", general, structure="named", over_constraints=2)
    other = _row("P.R.R.R|0.1.1.1|0-1||", general, structure="other", over_constraints=0)
    assert known_name(named["_patterns"], general, "3T0R") == "3-PRRR"
    assert known_name(other["_patterns"], general, "3T0R") == ""
    pairs, counts = collapse_rows([(named, mechanism), (other, mechanism)])
    assert [r for r, _ in pairs] == [other] and other["variants"] == "named"
    assert other["known_mechanism"] == "3-PRRR"


@pytest.mark.parametrize("target", ["2T1R", "1T0R"])
def test_no_two_rows_of_a_synthesis_are_comparable_on_their_geometry(target, synthesis):
    """The rows left are pairwise incomparable on their instances' relations: no twin and
    no special case by geometry stands as a row of its own."""
    from itertools import combinations

    from gapoc.synth.geometry_families import geometry, joint_word, relate

    result = synthesis(target, max_joints=3)
    by_word = {}
    for row in result.rows:
        mechanism = result.mechanisms[row["id"]]
        by_word.setdefault(joint_word(mechanism), []).append((row["structure"],
                                                              geometry(mechanism)))
    compared = 0
    for group in by_word.values():
        for (a, ga), (b, gb) in combinations(group, 2):
            assert relate(ga, gb) is None, (a, b, relate(ga, gb))
            compared += 1
    assert compared > 0, by_word.keys()


def test_a_special_case_of_a_twin_by_geometry_goes_under_the_row_that_stays():
    """A row that is a special case, by its labels, of a row that then becomes a twin by
    geometry of a third (written in another joint order, so the geometry cannot compare it
    with the first) is listed under the row that stays, not left as a row of its own."""
    first = _built("Pa.P.R.R|0.1.2.1|0-1|2-3|", [(0, "parallel"), (1, "normal")],
                   "3-{-Pa⊥P∥U-}[1∥d, 2⊥d2]", seed=1)
    second = _built("Pa.P.R.R|0.1.2.1|0-1|2-3|", [(0, "normal"), (1, "parallel")],
                    "3-{-Pa⊥P∥U-}[1⊥d, 2∥d2]", seed=2)
    # the second's chain, Pa and P swapped, with R3 ⊥ Pa more; of the two above the first
    # stays (the second is its twin by geometry), and the geometry does not compare the
    # third with either (another joint word)
    special = _built("P.Pa.R.R|0.1.2.0|0-1,1-2|2-3|", [(1, "normal"), (0, "parallel")],
                     "3-{-P⊥Pa⊥U-; 4∥1}[2⊥d, 1∥d2]", seed=3)

    def legs(entry):
        return mechanism_legs(entry[0]["_patterns"], entry[0]["_assembly"])

    assert is_special_case(legs(second), legs(special))
    assert not is_special_case(legs(first), legs(special))
    for order in itertools.permutations([first, second, special]):
        for entry in order:
            entry[0]["variants"] = entry[0]["special_cases"] = ""
        pairs, counts = collapse_rows(list(order))
        assert len(pairs) == 1, [r["structure"] for r, _ in pairs]
        kept = pairs[0][0]
        assert kept is first[0] and kept["variants"] == second[0]["structure"]
        assert kept["special_cases"] == special[0]["structure"]
        assert counts["twin_rows"] == 1 and counts["special_cases"] == 1
