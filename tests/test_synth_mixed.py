"""Mixed mechanisms (``--mixed``): legs of different branch types.

Checked from the outside: every mixed row's structure text is read back
with :mod:`gapoc.notation` and the mechanism it describes, built afresh,
has the row's type; other members of the same POC classes, put in a leg's
place with the same conditions, give the same answer; no accepted assembly
is weaker than another accepted one of the same legs, and the weaker ones
really fail.  The pruning by Yang's intersection rules is checked against
the engine two ways: its bounds hold on built instances (the platform's
rotations lie in ∩ R_i, its translations are ∩ T_i), and a run that builds
every option accepts nothing the rules would have dropped and gives the
same rows.
"""

from __future__ import annotations

import random
import sys
from itertools import combinations_with_replacement
from pathlib import Path

import pytest

from gapoc.analysis import analyze
from gapoc.errors import GapocError
from gapoc.notation import build_mechanism, parse_structure
from gapoc.synth.assembly import AssemblyChoice, build_mixed_mechanism, rotation_classes
from gapoc.synth.branches import instance_seed
from gapoc.synth.library import build_library
from gapoc.synth.mixed import (MixedAssembly, class_members, is_weaker_mixed, leg_options,
                               mixed_assembly_options, mixed_leg_sets, mixed_structure,
                               mixed_structure_value, poc_class, states_only_relations)
from gapoc.synth.mixed_rules import IntersectionScreen
from gapoc.synth.normal_form import SAME, SEPARATOR
from gapoc.synth.output import summary_table
from gapoc.synth.patterns import parse_key
from gapoc.synth.mixed_search import MixedTask, evaluate_mixed, mixed_pruning_disagreements
from gapoc.synth.search import branch_candidates, mechanism_numbers

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

RUNS = {"2T1R": {"max_joints": 3}, "3T1R": {"max_joints": 4, "branches": 4},
        "3T0R": {"max_joints": 3}, "1T2R": {"max_joints": 3}}


@pytest.fixture(scope="module", params=[pytest.param(t, marks=pytest.mark.slow) if t == "1T2R"
                                        else t for t in sorted(RUNS)])
def mixed_run(request, synthesis):
    target = request.param
    return target, synthesis(target, mixed=True, jobs=1, **RUNS[target])


def _mixed_rows(result):
    return [row for row in result.rows if isinstance(row["_key"], tuple)]


def _library(options):
    return build_library(options["max_joints"], jobs=1)


def _numbers(target):
    return int(target[0]), int(target[2])


def _row_options(row, records, a, b):
    """The accepted options of the row's legs, and the one the row was built with."""
    keys = row["_key"]
    patterns = [parse_key(k) for k in keys]
    _, options, _ = evaluate_mixed(MixedTask(keys, a, b, False,
                                             tuple(records[k].numbers for k in keys), True,
                                             tuple(records[k].text for k in keys)))
    mine = [o for o in options if mixed_structure(patterns, o) == row["structure"]]
    assert len(mine) == 1, (row["structure"], [mixed_structure(patterns, o) for o in options])
    return options, mine[0]


def test_mixed_rows_exist_and_are_verified(mixed_run):
    target, result = mixed_run
    rows = _mixed_rows(result)
    if target == "1T2R":
        # at max-joints 3 no leg class pair gives 1T2R: the rules drop every option
        assert result.counts["mixed_options"] < result.counts["mixed_options_vocabulary"]
        return
    assert rows, f"no mixed row for {target}"
    listed = {w for r in result.rows for column in ("variants", "special_cases")
              for t in r[column].split(SEPARATOR) if t
              for w in t.split(" (known: ")[0].split(SAME)}
    merged = [t for t in listed if "+" in t]     # mixed writings of another row's chain
    assert result.counts["mixed_accepted"] == len(rows) + len(merged) + sum(
        1 for r in result.rejected if isinstance(r["_key"], tuple))
    for row in rows:
        assert row["verified"] and row["type"] == target and row["dof"] == sum(
            int(c) for c in target if c.isdigit())
        assert len(set(row["_key"])) > 1 and "+" in row["structure"]
        assert row["leg_classes"] and row["known_mechanism"] == ""


def test_counts_add_up(mixed_run):
    _, result = mixed_run
    c = result.counts
    assert c["mixed_options_evaluated"] + c["mixed_options_drawn_out"] <= c["mixed_options"] \
        <= c["mixed_options_vocabulary"]
    assert c["mixed_accepted"] <= c["mixed_options_evaluated"]
    summary = summary_table(result)             # the command's summary says each count
    assert (f"{c['mixed_options']} left by the intersection rules, "
            f"{c['mixed_options_drawn_out']} of them refused by the bare draw, "
            f"{c['mixed_options_evaluated']} built, {c['mixed_accepted']} give the target"
            ) in summary


def test_symmetric_rows_are_unchanged_by_mixed(mixed_run, synthesis):
    target, result = mixed_run
    plain = synthesis(target, jobs=1, **RUNS[target])
    symmetric = [r["structure"] for r in result.rows if not isinstance(r["_key"], tuple)]
    assert symmetric == [r["structure"] for r in plain.rows]


def test_structure_text_describes_the_row(mixed_run):
    target, result = mixed_run
    for row in _mixed_rows(result):
        structure = parse_structure(row["structure"])
        assert len(structure.branches) == row["n_branches"]
        report = analyze(build_mechanism(structure, seed=7), at_configuration=False)
        assert report["platform"]["type"] == target, row["structure"]
        assert report["dof"] == row["dof"], row["structure"]


def test_mixed_schoenflies_family_is_found(synthesis):
    result = synthesis("3T1R", mixed=True, jobs=1, **RUNS["3T1R"])
    rows = _mixed_rows(result)
    assert any(row["assembly_symbols"].count("∥d") == 4 for row in rows)


def _transfer(choice, old, new):
    """The choice of leg pattern ``old`` for ``new``: conditions only on the one rotation
    class of each (None when the choice names anything else)."""
    if any(c != "general" for _, c in choice.centres):
        return None
    stated = [(c, x) for c, x in choice.directions if x != "general"]
    if not stated:
        return AssemblyChoice((), ())
    if len(stated) > 1 or stated[0][0] not in rotation_classes(old) \
            or len(rotation_classes(old)) != 1 or len(rotation_classes(new)) != 1:
        return None
    return AssemblyChoice(((rotation_classes(new)[0], stated[0][1]),), ())


def test_legs_represent_their_classes(mixed_run):
    """Other members of the same POC classes, under the same conditions, give the target."""
    target, result = mixed_run
    library = _library(RUNS[target])
    records = library.records
    a, b = _numbers(target)
    members = class_members(records, branch_candidates(library, a, b))
    checked = 0
    for row in _mixed_rows(result):
        keys = row["_key"]
        _, option = _row_options(row, records, a, b)
        for salt in (1, 2):
            substitute, choices = [], []
            for i, key in enumerate(keys):
                group = members[poc_class(records[key])]
                other = group[(len(group) - 1 - i * salt) % len(group)]
                choice = _transfer(option.leg(i), parse_key(key), parse_key(other))
                if choice is None:
                    other, choice = key, option.leg(i)
                substitute.append(other)
                choices.append(choice)
            patterns = [parse_key(k) for k in substitute]
            expected = [records[k].numbers for k in substitute]
            mechanism = build_mixed_mechanism(patterns, instance_seed("+".join(substitute), salt),
                                              expected, assembly=MixedAssembly(tuple(choices)))
            if mechanism is None:
                continue
            numbers = mechanism_numbers(mechanism)
            assert (numbers["translations"], numbers["rotations"]) == (a, b), (row["structure"],
                                                                              substitute)
            checked += 1
    assert checked >= len(_mixed_rows(result))


def test_accepted_mixed_assemblies_are_minimal(mixed_run):
    target, result = mixed_run
    a, b = _numbers(target)
    records = _library(RUNS[target]).records
    for row in _mixed_rows(result):
        keys = row["_key"]
        options, _ = _row_options(row, records, a, b)
        assert not any(is_weaker_mixed(x, y) for x in options for y in options)
        patterns = [parse_key(k) for k in keys]
        for weaker in mixed_assembly_options(patterns, prismatic=a < 3, same=keys):
            if not any(is_weaker_mixed(weaker, chosen) for chosen in options):
                continue
            mechanism = build_mixed_mechanism(patterns, instance_seed("+".join(keys), 9),
                                              [records[k].numbers for k in keys],
                                              assembly=weaker)
            if mechanism is None:
                continue
            numbers = mechanism_numbers(mechanism)
            assert (numbers["translations"], numbers["rotations"], numbers["dof"]) != \
                (a, b, a + b), (keys, weaker)


@pytest.mark.parametrize("target", [pytest.param("2T1R", marks=pytest.mark.slow), "3T1R"])
def test_pruning_loses_nothing_the_engine_accepts(target, synthesis):
    """The check mode builds every option of the whole vocabulary: the pruned search
    keeps a row of the same geometry for each it accepts, and the rows are unchanged
    (2T1R, whose whole vocabulary takes minutes, in the slow run)."""
    pruned = synthesis(target, mixed=True, jobs=1, **RUNS[target])
    checked = synthesis(target, mixed=True, jobs=1, check_rules=True, **RUNS[target])
    assert checked.counts["mixed_rule_disagreements"] == 0
    assert checked.counts["mixed_options_unpruned_accepted"] >= 1
    assert pruned.counts["mixed_options_pruned"] > 0
    assert [r["structure"] for r in _mixed_rows(checked)] == \
        [r["structure"] for r in _mixed_rows(pruned)]


def test_disagreements_are_found():
    """The check itself can fail: an accepted option with no counterpart is reported."""
    keys = ("R.R.R.P|0.0.0.1|||", "P.R.R.R|0.1.1.1|||") * 2
    task = MixedTask(keys, 3, 1, False, ((4, 1, 3, 3),) * 4)
    parallel = MixedAssembly.uniform([parse_key(k) for k in keys], "parallel")
    general = MixedAssembly()
    assert mixed_pruning_disagreements([(keys, parallel)], [], {keys: task}) == [(keys, parallel)]
    assert mixed_pruning_disagreements([(keys, parallel)], [(keys, parallel)],
                                       {keys: task}) == []
    # a weaker geometry kept covers a stronger one
    assert mixed_pruning_disagreements([(keys, parallel)], [(keys, general)],
                                       {keys: task}) == []


def _legs_of(records, a, b, n, count, seed):
    keys = [k for k, r in records.items() if r.dim and not r.degenerate and r.persistent
            and r.translations >= a and r.rotations >= b and not r.conditional]
    rng = random.Random(seed)
    return [tuple(rng.sample(keys, n)) for _ in range(count)]


@pytest.mark.parametrize("target", ["2T1R", "1T2R", "0T3R"])
def test_rule_bounds_hold_on_instances(target, synth_cache):
    """On built instances: platform rotations ≤ dim ∩ R_i and translations = dim ∩ T_i
    (where the rules know T_i), for random leg sets and options of the vocabulary."""
    a, b = _numbers(target)
    records = build_library(3, jobs=1).records
    checked = 0
    for keys in _legs_of(records, a, b, 3, 12, seed=len(target) + a):
        patterns = [parse_key(k) for k in keys]
        numbers = [records[k].numbers for k in keys]
        screen = IntersectionScreen(patterns, numbers, 0, 0, seed=5)
        options = mixed_assembly_options(patterns, prismatic=a < 3)
        for option in random.Random(checked).sample(options, min(6, len(options))):
            mechanism = build_mixed_mechanism(patterns, instance_seed("+".join(keys), 3),
                                              numbers, assembly=option)
            if mechanism is None:
                continue
            state = screen.start()
            known = True
            for i in range(3):
                state = screen.extend(state, i, option.leg(i))
                known = known and screen.spaces(i, option.leg(i)).translations.dim == numbers[i][2]
            engine = mechanism_numbers(mechanism)
            assert engine["rotations"] <= state[0].dim, (keys, option)
            assert engine["translations"] <= state[1].dim, (keys, option)
            if known:
                assert engine["translations"] == state[1].dim, (keys, option)
            checked += 1
    assert checked >= 20


def test_class_multisets_cover_every_class_combination(synth_cache):
    records = build_library(3, jobs=1).records
    keys = [k for k, r in records.items() if r.translations >= 2 and r.rotations >= 1
            and r.dim and not r.degenerate]
    members = class_members(records, keys)
    sets, count = mixed_leg_sets(records, keys, 3, 2, 1)
    assert count == len(members)
    seen = {tuple(sorted(poc_class(records[k]) for k in legs)) for legs, _ in sets}
    for combo in combinations_with_replacement(sorted(members), 3):
        if len(set(combo)) == 1 and len(members[combo[0]]) == 1:
            continue
        if sum(c[1][0] for c in combo) - 12 > 3:
            continue
        assert tuple(sorted(combo)) in seen


def test_leg_options_state_no_relation_inside_the_leg():
    for key in ("R.P.R.R|0.1.2.2|||", "R.R.R|0.1.2||0-1-2|", "R.R.P.R|0.0.1.2|0-1||",
                "R.R.R.R|0.1.1.0||0-1,2-3|"):
        pattern = parse_key(key)
        for prismatic in (False, True):
            options = leg_options(pattern, prismatic)
            assert options[0].is_general and len(set(options)) == len(options)
            for choice in options:
                conditions = [c for _, c in choice.directions]
                assert conditions.count("parallel") <= 1
                assert not ("parallel" in conditions and "normal" in conditions)
                assert conditions.count("normal") <= 2
                assert [c for _, c in choice.centres].count("common") <= 1


def test_vacuous_conditions_are_not_options():
    one = AssemblyChoice(((0, "parallel"),), ())
    normal, general = AssemblyChoice(((0, "normal"),), ()), AssemblyChoice(((0, "general"),), ())
    through = AssemblyChoice((), ((0, "common"),))
    assert not states_only_relations([one, general, general])
    assert not states_only_relations([normal, normal, general])      # d = the cross product
    assert states_only_relations([normal, normal, normal])
    assert states_only_relations([one, normal, general])
    assert not states_only_relations([through, AssemblyChoice((), ((0, "general"),))])
    assert states_only_relations([through, through])
    legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 3
    texts = [o.text for o in mixed_assembly_options(legs, same=["x"] * 3)]
    # legs of one type take their choices in order: no permutation of one choice twice
    assert len(texts) == len(set(texts)) == 7       # of the 10 multisets of {-, ⊥, ∥}


def test_mixed_options_and_order():
    legs = [parse_key("R.R.R|0.0.0|||"), parse_key("R.R.R|0.1.2||0-1-2|")]
    options = mixed_assembly_options(legs)
    assert options[0] == MixedAssembly(options[0].legs) and options[0].is_general
    ranks = [sum(("general", "normal", "parallel").index(c) for ch in o.legs
                 for _, c in ch.directions) + sum(c == "common" for ch in o.legs
                                                  for _, c in ch.centres) for o in options]
    assert ranks == sorted(ranks)
    three = [parse_key("R.R.R.P|0.0.0.1|||")] * 3
    normal, parallel = (MixedAssembly.uniform(three, x) for x in ("normal", "parallel"))
    assert is_weaker_mixed(normal, parallel)
    assert not is_weaker_mixed(parallel, normal) and not is_weaker_mixed(normal, normal)
    # one common d: ⊥ and ∥ on different legs is no case of ∥ on both
    crossed = MixedAssembly((AssemblyChoice(((0, "normal"),), ()),) + parallel.legs[1:])
    assert not is_weaker_mixed(crossed, parallel) and not is_weaker_mixed(parallel, crossed)
    assert is_weaker_mixed(MixedAssembly(), crossed)


def test_mixed_structure_round_trips():
    legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2 + [parse_key("P.R.R.R|0.1.1.1|||")]
    parallel = MixedAssembly.uniform(legs, "parallel")
    text = mixed_structure(legs, parallel)
    assert text == "2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}"
    assert str(parse_structure(text)) == text
    assert parse_structure(text) == mixed_structure_value(legs, parallel)
    assert mixed_structure(legs, MixedAssembly()) == "2-{-R∥R∥R-P-}+{-P-R∥R∥R-}"
    own = MixedAssembly((AssemblyChoice(((0, "normal"),), ()), AssemblyChoice((), ()),
                         AssemblyChoice(((1, "parallel"),), ())))
    text = mixed_structure(legs, own)
    assert str(parse_structure(text)) == text and "1⊥d" in text and "2∥d" in text


def test_bad_assembly_is_refused():
    legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2
    with pytest.raises(GapocError, match="3 leg choices for 2 legs"):
        mixed_structure(legs, MixedAssembly((AssemblyChoice((), ()),) * 3))
    with pytest.raises(GapocError, match="leg 2: class 5"):
        mixed_structure(legs, MixedAssembly((AssemblyChoice((), ()),
                                             AssemblyChoice(((5, "parallel"),), ()))))
    with pytest.raises(GapocError, match="condition 'sideways'"):
        mixed_structure(legs, MixedAssembly((AssemblyChoice(((0, "sideways"),), ()),) * 2))
