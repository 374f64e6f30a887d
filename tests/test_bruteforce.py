"""The independent brute-force enumerator of ``bench/bruteforce`` (issue 8's yardstick).

The default run checks the enumerator against answers known by hand (planar legs,
Cartesian and spherical PMs, a general 3-RRR), its normal form and minimality, its
reader of catalogue files, its finite-motion check against the engine's analysis
(two independent ways to one number) and against a change of frame.  The run marked
``bruteforce`` (by hand: over an hour with a cold cache, so not in CI)
compares it with the synthesiser at ``--max-joints 4`` and asserts the measured
comparison recorded in ``bench/bruteforce/recorded.json`` (issue 8 is open: the gaps
are data, so that a change of the synthesiser shows).
"""

from __future__ import annotations

import csv
import json
import random
import sys
from fractions import Fraction
from pathlib import Path

import pytest

BRUTEFORCE = Path(__file__).resolve().parents[1] / "bench" / "bruteforce"
sys.path.insert(0, str(BRUTEFORCE))

import compare  # noqa: E402
import enumeration  # noqa: E402
import families  # noqa: E402
import gapoc_rows  # noqa: E402
import geometry  # noqa: E402
import local_motion  # noqa: E402
import motion  # noqa: E402

from gapoc import Branch, Joint, Mechanism, analyze  # noqa: E402

NONE = geometry.Assembly(None, frozenset(), frozenset())


def _planar(word):
    """A planar leg type: R's ∥ one class ⊥ every P (P's general to each other), R ∥ d."""
    classes, c = [], 0
    r_class = None
    for x in word:
        if x == "R" and r_class is not None:
            classes.append(r_class)
            continue
        classes.append(c)
        if x == "R":
            r_class = c
        c += 1
    perps = frozenset((min(a, r_class), max(a, r_class)) for a, x in zip(classes, word)
                      if x == "P")
    leg = geometry.LegType(tuple(word), tuple(classes), perps, ())
    p_classes = frozenset(a for a, x in zip(classes, word) if x == "P")
    return leg, geometry.Assembly(r_class, p_classes, frozenset())


def _instance(leg, assembly, n_legs=3):
    wanted = geometry.stated_atoms(leg, assembly)
    for seed in range(3):
        drawn = geometry.draw_mechanism(leg, assembly, n_legs, seed)
        if drawn is not None and geometry.mechanism_atoms(drawn) == wanted:
            return drawn, wanted
    raise AssertionError("no generic instance")


def _verdict(leg, assembly, n_legs=3):
    drawn, wanted = _instance(leg, assembly, n_legs)
    return motion.finite_motion(drawn, seed=0, atoms=wanted), wanted


@pytest.mark.parametrize("word", ["PPR", "PRP", "RPP", "RRR", "RRP", "PRR", "RPR"])
def test_planar_legs_with_every_p_perpendicular_to_the_r_axes_are_2T1R(word):
    leg, assembly = _planar(word)
    v, wanted = _verdict(leg, assembly)
    assert (v.type, v.dof, v.agreed) == ("2T1R", 3, True)
    assert v.kept == wanted                      # the relations hold over the motion


@pytest.mark.parametrize("word", ["PPR", "PRP", "RPP"])
def test_the_planar_legs_without_the_common_direction_are_not_2T1R(word):
    leg, _ = _planar(word)
    v, _ = _verdict(leg, NONE)
    assert v.type != "2T1R" or v.dof != 3


def test_cartesian_and_general_3PPP_are_3T0R():
    cartesian = geometry.LegType(("P",) * 3, (0, 1, 2), frozenset({(0, 1), (0, 2), (1, 2)}), ())
    general = geometry.LegType(("P",) * 3, (0, 1, 2), frozenset(), ())
    for leg in (cartesian, general):
        v, _ = _verdict(leg, NONE)
        assert (v.type, v.dof, v.agreed) == ("3T0R", 3, True)


def test_a_general_3RRR_is_not_2T1R_and_a_concurrent_one_is_spherical():
    general = geometry.LegType(("R",) * 3, (0, 1, 2), frozenset(), ())
    v, _ = _verdict(general, NONE)
    assert (v.type, v.dof) != ("2T1R", 3)
    assert v.dof == 0
    spherical = geometry.LegType(("R",) * 3, (0, 1, 2), frozenset(), ((0, 1, 2),))
    v, _ = _verdict(spherical, geometry.Assembly(None, frozenset(), frozenset({0, 1, 2})))
    assert (v.type, v.dof, v.agreed) == ("0T3R", 3, True)
    v, _ = _verdict(spherical, NONE)              # three different centres: rigid
    assert v.dof == 0


def test_a_stated_set_that_forces_another_relation_is_not_a_type():
    # class 3 ⊥ classes 0 and 1 is parallel to class 2, which is ⊥ both too
    leg = geometry.LegType(("R",) * 4, (0, 1, 2, 3),
                           frozenset({(0, 1), (0, 2), (1, 2), (0, 3), (1, 3)}), ())
    assert enumeration.leg_screen(leg, 1, 1) == "forces an unstated relation"
    closed = leg._replace(classes=(0, 1, 2, 2), perps=frozenset({(0, 1), (0, 2), (1, 2)}))
    assert enumeration.leg_screen(closed, 1, 1) == ""


def test_a_leg_with_fewer_translations_at_its_own_generic_pose_still_serves():
    # R-R-P-R; 4∥1 is 1T3R at a generic pose of its own, but in a planar PM R2 stays still
    leg = geometry.LegType(("R", "R", "P", "R"), (0, 1, 2, 0), frozenset({(0, 2)}), ())
    assert enumeration.leg_screen(leg, 2, 1) == ""
    v, wanted = _verdict(leg, geometry.Assembly(0, frozenset({2}), frozenset()))
    assert (v.type, v.dof, v.agreed, v.kept) == ("2T1R", 3, True, wanted)


def test_a_relation_the_motion_breaks_is_not_kept():
    # P-R-P with P1 ∥ P3 at home: the R turns P3 away, and every leg is singular at home
    leg = geometry.LegType(("P", "R", "P"), (0, 1, 0), frozenset({(0, 1)}), ())
    drawn, _ = _instance(leg, geometry.Assembly(1, frozenset({0}), frozenset()))
    assert motion.leg_singular_at_home(drawn)
    rows = enumeration._rows_of_leg(leg, 2, 1, 3)
    assert rows and not any(r["valid"] for r in rows)


def test_commuting_joints_and_a_C_are_one_chain():
    c = [("par", 0, 1)]
    assert families.normal_form(("R", "P"), c) == families.normal_form(("P", "R"), c)
    pp = [("perp", 0, 2), ("perp", 1, 2), ("pard", 2)]
    swapped = [("perp", 0, 2), ("perp", 1, 2), ("pard", 2)]
    assert families.normal_form(("P", "P", "R"), pp) == families.normal_form(("P", "P", "R"),
                                                                             swapped)
    # an R and a P not parallel do not commute; reversing a leg is another chain
    assert families.normal_form(("R", "P"), []) != families.normal_form(("P", "R"), [])
    assert families.normal_form(("R", "R", "P"), [("par", 0, 1)]) != \
        families.normal_form(("P", "R", "R"), [("par", 1, 2)])


def test_a_row_with_a_proper_subset_of_relations_makes_the_other_non_minimal():
    rows = [(("P", "P", "R"), [("perp", 0, 2), ("perp", 1, 2), ("perp", 0, 1)]),
            (("P", "P", "R"), [("perp", 0, 2), ("perp", 1, 2)]),
            (("R", "P"), [("par", 0, 1), ("pard", 0)]),
            (("P", "R"), [("par", 0, 1)])]
    assert families.minimal(rows) == [1, 3]


def _rotate(mechanism, seed):
    """The mechanism under an exact rational rigid motion (Cayley rotation, translation)."""
    rng = random.Random(seed)
    w = [Fraction(rng.randint(-5, 5), rng.randint(1, 5)) for _ in range(3)]
    k = ((0, -w[2], w[1]), (w[2], 0, -w[0]), (-w[1], w[0], 0))
    k2 = [[sum(k[i][m] * k[m][j] for m in range(3)) for j in range(3)] for i in range(3)]
    f = Fraction(2) / (1 + sum(x * x for x in w))
    rot = [[int(i == j) + f * (k[i][j] + k2[i][j]) for j in range(3)] for i in range(3)]
    shift = [rng.randint(-3, 3) for _ in range(3)]

    def apply(v, moved):
        out = tuple(sum(rot[i][j] * v[j] for j in range(3)) for i in range(3))
        return tuple(x + s for x, s in zip(out, shift)) if moved else out

    return tuple(tuple((kind, apply(s, False), None if p is None else apply(p, True))
                       for kind, s, p in leg) for leg in mechanism)


@pytest.mark.parametrize("seed", [1, 2])
def test_atoms_and_verdict_do_not_depend_on_the_frame(seed):
    leg, assembly = _planar("PRP")
    drawn, wanted = _instance(leg, assembly)
    moved = _rotate(drawn, seed)
    assert geometry.mechanism_atoms(moved) == wanted
    v = motion.finite_motion(moved, seed=0, atoms=wanted)
    assert (v.type, v.dof, v.kept) == ("2T1R", 3, wanted)


def _as_gapoc(mechanism):
    branches = []
    for k, leg in enumerate(mechanism):
        joints = tuple(Joint("R", f"R{k + 1}{i + 1}", axis=tuple(map(Fraction, s)),
                             point=tuple(map(Fraction, p))) if kind == "R" else
                       Joint("P", f"P{k + 1}{i + 1}", axis=tuple(map(Fraction, s)))
                       for i, (kind, s, p) in enumerate(leg))
        branches.append(Branch(f"leg {k + 1}", joints))
    return Mechanism("brute force", tuple(branches))


@pytest.mark.parametrize("case", ["planar PRP", "planar RRP", "cartesian PPP", "spherical RRR",
                                  "general RRR", "PRRR 3T1R"])
def test_the_independent_check_agrees_with_the_engine(case):
    legs = {
        "planar PRP": _planar("PRP"),
        "planar RRP": _planar("RRP"),
        "cartesian PPP": (geometry.LegType(("P",) * 3, (0, 1, 2),
                                           frozenset({(0, 1), (0, 2), (1, 2)}), ()), NONE),
        "spherical RRR": (geometry.LegType(("R",) * 3, (0, 1, 2), frozenset(), ((0, 1, 2),)),
                          geometry.Assembly(None, frozenset(), frozenset({0, 1, 2}))),
        "general RRR": (geometry.LegType(("R",) * 3, (0, 1, 2), frozenset(), ()), NONE),
        "PRRR 3T1R": (geometry.LegType(("P", "R", "R", "R"), (0, 1, 1, 1), frozenset(), ()),
                      geometry.Assembly(1, frozenset(), frozenset())),
    }
    leg, assembly = legs[case]
    n = 4 if case == "PRRR 3T1R" else 3
    drawn, wanted = _instance(leg, assembly, n)
    mine = motion.finite_motion(drawn, seed=0, atoms=wanted)
    report = analyze(_as_gapoc(drawn))
    assert (mine.type, mine.dof) == (report.platform.type, report.dof)


def test_a_family_mobile_to_first_order_only_is_found_shaky():
    """P-P-R-R; 2⊥3, 2⊥4, meet(3,4) with both P's ⊥ one d (three legs): a valid 2T1R
    family of the enumeration (first order, DOF 3), which gapoc has no row for.  The
    platform would turn about d, in the plane of each leg's U; a U turns finitely only
    about its own axes, so the real motion has DOF 2, which the engine's full cycle
    says too; planar legs stay smooth."""
    leg = geometry.LegType(("P", "P", "R", "R"), (0, 1, 2, 3),
                           frozenset({(1, 2), (1, 3)}), ((2, 3),))
    drawn, wanted = _instance(leg, geometry.Assembly(None, frozenset({0, 1}), frozenset()))
    first = motion.finite_motion(drawn, seed=0, atoms=wanted)
    assert (first.type, first.dof, first.agreed) == ("2T1R", 3, True)
    assert local_motion.local_dof(drawn, seed=0) == (2, 3)
    assert analyze(_as_gapoc(drawn)).dof == 2
    planar, assembly = _planar("RRP")
    assert local_motion.local_dof(_instance(planar, assembly)[0], seed=0) == (3, 3)


def test_a_first_order_remainder_is_told_from_a_real_direction_at_two_lengths():
    """P-R-R-P with a U of perpendicular axes (both ⊥ P1) and P1, P4 ⊥ one d: to first
    order the platform turns about d, as a real 2T1R would; its remainder after projection
    has a fixed size, which at one step length of 1e-3 passed for a real direction (the
    brute force then listed it as a family gapoc misses).  The two lengths tell them apart:
    the real motion is the two translations ⊥ d."""
    leg = geometry.LegType(("P", "R", "R", "P"), (0, 1, 2, 3),
                           frozenset({(0, 1), (0, 2), (1, 2)}), ((1, 2),))
    drawn, _ = _instance(leg, geometry.Assembly(None, frozenset({0, 3}), frozenset()))
    assert local_motion.local_dof(drawn, seed=0) == (2, 3)


def test_the_local_motion_and_mixed_check_examples_run():
    import doctest

    import confirm_mixed

    assert doctest.testmod(local_motion).failed == 0
    assert doctest.testmod(confirm_mixed).failed == 0


@pytest.fixture(scope="module")
def brute_2T1R_3():
    return compare.brute_force("2T1R", 3, cache=False)


def test_the_three_joint_2T1R_families_are_the_seven_planar_ones(brute_2T1R_3):
    texts = sorted(r["text"] for r in brute_2T1R_3["families"].values())
    assert texts == sorted([
        "R-R-R; 1∥2, 1∥3, 2∥3 [1∥d, 2∥d, 3∥d]",
        "R-R-P; 1∥2, 1⊥3, 2⊥3 [1∥d, 2∥d, 3⊥d]",
        "R-P-R; 1∥3, 1⊥2, 2⊥3 [1∥d, 3∥d, 2⊥d]",
        "P-R-R; 2∥3, 1⊥2, 1⊥3 [2∥d, 3∥d, 1⊥d]",
        "P-P-R; 1⊥3, 2⊥3 [3∥d, 1⊥d, 2⊥d]",
        "P-R-P; 1⊥2, 2⊥3 [2∥d, 1⊥d, 3⊥d]",
        "R-P-P; 1⊥2, 1⊥3 [1∥d, 2⊥d, 3⊥d]"])
    valid = brute_2T1R_3["valid"]
    assert all(r["type"] == "2T1R" and r["dof"] == 3 for r in valid)
    # the Cartesian-like special case (P ⊥ P too) is valid and not minimal
    assert "P-P-R; 1⊥2, 1⊥3, 2⊥3 [3∥d, 1⊥d, 2⊥d]" in {r["text"] for r in valid}


def _json_joint(kind, s, p, name):
    joint = {"type": kind, "name": name, "axis": [str(x) for x in s]}
    if p is not None:
        joint["point"] = [str(x) for x in p]
    return joint


def _write_catalogue(folder, rows):
    """A catalogue folder in the synthesiser's format: rows of (id, structure, legs)."""
    (folder / "mechanisms").mkdir(parents=True)
    with open(folder / "catalogue.csv", "w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, ["id", "structure", "status", "mechanism_file"])
        writer.writeheader()
        for ident, structure, legs in rows:
            document = {"format": "gapoc.mechanism/1", "name": structure, "branches": [
                {"name": f"leg {k + 1}", "joints": legs[k]} for k in range(len(legs))]}
            path = f"mechanisms/{ident}.json"
            (folder / path).write_text(json.dumps(document), encoding="utf-8")
            writer.writerow({"id": ident, "structure": structure, "status": "accepted",
                             "mechanism_file": path})


def test_the_comparison_finds_gaps_twins_and_non_minimal_rows(brute_2T1R_3, tmp_path):
    leg, assembly = _planar("PPR")
    drawn, _ = _instance(leg, assembly)
    plain = [[_json_joint(k, s, p, f"J{i}") for i, (k, s, p) in enumerate(one)] for one in drawn]
    swapped = [[one[1], one[0], one[2]] for one in plain]          # P's in the other order
    stronger_leg = leg._replace(perps=leg.perps | {(0, 1)})
    strong, _ = _instance(stronger_leg, assembly)
    strong = [[_json_joint(k, s, p, f"J{i}") for i, (k, s, p) in enumerate(one)]
              for one in strong]
    pa = [[{"type": "Pa", "axis": [0, 0, 1], "crank": [1, 0, 0]}] for _ in range(3)]
    _write_catalogue(tmp_path, [("A", "PPR", plain), ("B", "PPR swapped", swapped),
                                ("C", "PPR; 1⊥2", strong), ("D", "Pa", pa)])
    gapoc = compare.judge_gapoc_rows(gapoc_rows.read_catalogue(tmp_path), "2T1R")
    assert [r["check"] for r in gapoc] == ["confirmed"] * 3 + [""]
    result = compare.compare(brute_2T1R_3, gapoc)
    assert result["counts"]["families_missing"] == 6
    assert result["twins"] == [[("A", "PPR"), ("B", "PPR swapped")]]
    assert [r["id"] for r in result["non_minimal"]] == ["C"]
    assert result["outside"] == ["joint type Pa"]


def test_compound_joints_are_read_as_their_pairs():
    u = {"type": "U", "axes": [[1, 0, 0], [0, 1, 0]], "point": [1, 2, 3]}
    assert gapoc_rows.expand_joint(u, 0) == [("R", (1, 0, 0), (1, 2, 3)),
                                            ("R", (0, 1, 0), (1, 2, 3))]
    s = gapoc_rows.expand_joint({"type": "S", "point": [0, 0, 0]}, 0)
    assert len(s) == 3 and geometry.rank([j[1] for j in s]) == 3
    with pytest.raises(geometry.OutsideVocabulary):
        gapoc_rows.expand_joint({"type": "H", "axis": [0, 0, 1], "point": [0, 0, 0],
                                 "pitch": 1}, 0)


def test_the_axes_of_an_s_carry_no_relation_of_their_own():
    # an R-S leg in twenty legs: an S axis drawn ⊥ or ∥ the R axis in one leg only would make
    # the legs differ ("legs with different in-leg relations": read as outside)
    legs = [[{"type": "R", "axis": [1, 0, 0], "point": [0, 0, 0]},
             {"type": "S", "point": [0, 3, 1]}] for _ in range(20)]
    mechanism = gapoc_rows.legs_of({"branches": [{"joints": j} for j in legs]})
    atoms = {geometry.leg_atoms(leg) for leg in mechanism}
    assert len(atoms) == 1
    assert {a[0] for a in atoms.pop()} == {"meet"}        # the S axes meet each other only
    # an R through the centre meets all three axes; one off it none
    through = [[{"type": "S", "point": [1, 1, 1]},
                {"type": "R", "axis": [1, 2, 0], "point": [2, 3, 1]}] for _ in range(5)]
    mechanism = gapoc_rows.legs_of({"branches": [{"joints": j} for j in through]})
    assert {geometry.leg_atoms(leg) for leg in mechanism} == {frozenset(
        ("meet", i, j) for i in range(4) for j in range(i + 1, 4))}
    assert len(geometry.mechanism_atoms(mechanism)) > 0


RECORDED = json.loads((BRUTEFORCE / "recorded.json").read_text(encoding="utf-8")) \
    if (BRUTEFORCE / "recorded.json").is_file() else {}


@pytest.mark.bruteforce     # over an hour with a cold cache: run by hand, not in CI
@pytest.mark.parametrize("target", sorted(RECORDED))
def test_the_synthesiser_against_the_brute_force_at_four_joints(target, tmp_path):
    """The measured comparison of ``results.md``: a change of either side shows here."""
    expected = RECORDED[target]
    n_legs = enumeration.default_legs(target)
    brute = compare.brute_force(target, 4, n_legs)
    folder = compare.run_synthesiser(target, 4, n_legs, tmp_path)
    result = compare.compare(brute, compare.judge_gapoc_rows(
        gapoc_rows.read_catalogue(folder), target))
    counts = result["counts"]
    assert counts["families"] == expected["families"]
    assert sorted(m["family"] for m in result["missing"]) == expected["missing"]
    assert counts["twin_rows"] == expected["twin_rows"]
    assert counts["gapoc_non_minimal"] == expected["gapoc_non_minimal"]
    assert counts["gapoc_confirmed"] == counts["gapoc_inside_vocabulary"] - \
        expected["gapoc_not_confirmed"]
    assert counts["gapoc_not_brute_valid_one_direction"] == \
        expected["gapoc_not_brute_valid_one_direction"]


def test_the_check_of_mixed_rows_confirms_a_right_one_and_refuses_a_wrong_one(tmp_path):
    """``confirm_mixed`` judges each mixed row of a catalogue on its own instance: a 2T1R
    row is confirmed, a row whose legs move as 3T1R is refused, a symmetric row is left
    out, a Pa leg is outside; the exit status says whether every row inside is confirmed."""
    import confirm_mixed

    from gapoc.mechanism_file import mechanism_to_dict
    from gapoc.notation import build_mechanism

    right = "2-{-P-P-P-R-; 4∥1, 1∥d}+{-P-P-R-R-; 3∥1, 4∥2, 2∥d}"
    wrong = "2-{-P-P-P-R-; 4∥1, 1∥d}+{-P-P-P-R-; 4∥2, 2∥d}"      # all R ∥ d: 3T1R
    rows = [("2T1R-0001", right, "x"), ("2T1R-0002", wrong, "x"),
            ("2T1R-0003", "3-{-P-P-R∥R-; 3⊥1}[3∥d]", ""), ("2T1R-0004", "3-{-P-Pa-R-}", "x")]
    (tmp_path / "mechanisms").mkdir()
    with open(tmp_path / "catalogue.csv", "w", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, ["id", "structure", "type", "status", "leg_classes",
                                         "mechanism_file"])
        writer.writeheader()
        for ident, structure, classes in rows:
            path = f"mechanisms/{ident}.json"
            document = mechanism_to_dict(build_mechanism(structure, seed=1))
            (tmp_path / path).write_text(json.dumps(document), encoding="utf-8")
            writer.writerow({"id": ident, "structure": structure, "type": "2T1R",
                             "status": "accepted", "leg_classes": classes,
                             "mechanism_file": path})
    out = tmp_path / "verdicts.json"
    status = confirm_mixed.main(["--catalogue", str(tmp_path), "--target", "2T1R",
                                 "--json", str(out)])
    verdicts = {v["id"]: v for v in json.loads(out.read_text(encoding="utf-8"))}
    assert sorted(verdicts) == ["2T1R-0001", "2T1R-0002", "2T1R-0004"]
    assert verdicts["2T1R-0001"]["check"] == "confirmed"
    assert verdicts["2T1R-0002"]["check"].startswith("3T1R")
    assert verdicts["2T1R-0004"]["outside"] and not verdicts["2T1R-0004"]["check"]
    assert status == 1
