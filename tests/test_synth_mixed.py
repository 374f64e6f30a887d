"""Mixed mechanisms (``--mixed``): legs of different branch types.

Checked from the outside: every mixed row's structure text is read back
with :mod:`gapoc.notation` and the mechanism it describes, built afresh,
has the row's type; every leg is the representative of its POC class and
other members of the same classes, put in its place, give the same
answer; no accepted assembly is weaker than another accepted one of the
same legs, and the weaker ones really fail.
"""

from __future__ import annotations

import sys
from itertools import combinations_with_replacement
from pathlib import Path

import pytest

from gapoc.analysis import analyze
from gapoc.notation import build_mechanism, parse_structure
from gapoc.synth.assembly import build_mixed_mechanism
from gapoc.synth.branches import instance_seed
from gapoc.synth.library import build_library
from gapoc.synth.mixed import (MixedAssembly, class_members, is_weaker_mixed,
                               mixed_assembly_options, mixed_leg_sets, mixed_structure,
                               mixed_structure_value, poc_class)
from gapoc.synth.normal_form import SAME, SEPARATOR
from gapoc.synth.patterns import parse_key
from gapoc.synth.search import branch_candidates, mechanism_numbers

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

RUNS = {"2T1R": {"max_joints": 3}, "3T1R": {"max_joints": 4, "branches": 4},
        "3T0R": {"max_joints": 3}}


@pytest.fixture(scope="module", params=sorted(RUNS))
def mixed_run(request, synthesis):
    target = request.param
    return target, synthesis(target, mixed=True, **RUNS[target])


def _mixed_rows(result):
    return [row for row in result.rows if isinstance(row["_key"], tuple)]


def _library(options):
    return build_library(options["max_joints"], jobs=2)




def test_mixed_rows_exist_and_are_verified(mixed_run):
    target, result = mixed_run
    rows = _mixed_rows(result)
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


def test_symmetric_rows_are_unchanged_by_mixed(mixed_run, synthesis):
    target, result = mixed_run
    plain = synthesis(target, **RUNS[target])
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
    result = synthesis("3T1R", mixed=True, **RUNS["3T1R"])
    rows = _mixed_rows(result)
    assert any(row["assembly_symbols"].count("∥d") == 4 for row in rows)


def test_legs_represent_their_classes(mixed_run):
    """Other members of the same POC classes, under the same assembly, give the target."""
    target, result = mixed_run
    library = _library(RUNS[target])
    records = library.records
    a, b = int(target[0]), int(target[2])
    members = class_members(records, branch_candidates(library, a, b))
    checked = 0
    for row in _mixed_rows(result):
        keys, option = row["_key"], _row_option(row)
        for salt in (1, 2):
            substitute = []
            for i, key in enumerate(keys):
                group = members[poc_class(records[key])]
                substitute.append(group[(len(group) - 1 - i * salt) % len(group)])
            patterns = [parse_key(k) for k in substitute]
            expected = [records[k].numbers for k in substitute]
            mechanism = build_mixed_mechanism(patterns, instance_seed("+".join(substitute), salt),
                                              expected, assembly=option)
            if mechanism is None:
                continue
            numbers = mechanism_numbers(mechanism)
            assert (numbers["translations"], numbers["rotations"]) == (a, b), (row["structure"],
                                                                              substitute)
            checked += 1
    assert checked >= len(_mixed_rows(result))


def _row_option(row):
    symbols = row["assembly_symbols"]
    direction = "parallel" if "∥d" in symbols else "normal" if "⊥d" in symbols else "general"
    return MixedAssembly(direction, "common" if "@o" in symbols else "general")


def test_accepted_mixed_assemblies_are_minimal(mixed_run):
    target, result = mixed_run
    a, b = int(target[0]), int(target[2])
    records = _library(RUNS[target]).records
    by_legs = {}
    for row in _mixed_rows(result):
        by_legs.setdefault(row["_key"], []).append(_row_option(row))
    for keys, options in by_legs.items():
        assert not any(is_weaker_mixed(x, y) for x in options for y in options)
        patterns = [parse_key(k) for k in keys]
        for weaker in mixed_assembly_options(patterns):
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


def test_class_multisets_cover_every_class_combination(synth_cache):
    records = build_library(3, jobs=2).records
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


def test_mixed_options_and_order():
    legs = [parse_key("R.R.R|0.0.0|||"), parse_key("R.R.R|0.1.2||0-1-2|")]
    options = mixed_assembly_options(legs)
    assert options[0] == MixedAssembly()
    assert MixedAssembly("parallel", "common") not in options  # the spherical leg has 3 classes
    assert MixedAssembly("normal", "common") in options
    ranks = [("general", "normal", "parallel").index(o.direction) + (o.centre == "common")
             for o in options]
    assert ranks == sorted(ranks)
    assert is_weaker_mixed(MixedAssembly("normal"), MixedAssembly("parallel"))
    assert not is_weaker_mixed(MixedAssembly("parallel"), MixedAssembly("normal", "common"))
    assert not is_weaker_mixed(MixedAssembly("normal"), MixedAssembly("normal"))


def test_mixed_structure_round_trips():
    legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2 + [parse_key("P.R.R.R|0.1.1.1|||")]
    text = mixed_structure(legs, MixedAssembly("parallel"))
    assert text == "2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}"
    assert str(parse_structure(text)) == text
    assert parse_structure(text) == mixed_structure_value(legs, MixedAssembly("parallel"))
    assert mixed_structure(legs, MixedAssembly()) == "2-{-R∥R∥R-P-}+{-P-R∥R∥R-}"
