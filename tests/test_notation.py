"""Structure notation: parsing, printing, generic instances and their analysed POC.

Built instances are analysed with :func:`gapoc.analysis.analyze` and must give
the published numbers (SPEC §1, the example table) for several seeds.  The
geometry of every instance is also searched by brute force, here and
independently of the builder, for every pairwise relation among its axes:
the relations found must be exactly those the structure states.
"""

from __future__ import annotations

import random
from fractions import Fraction
from itertools import combinations

import pytest

from gapoc.analysis import analyze
from gapoc.errors import NotationError
from gapoc.exact import cross, dot, sub
from gapoc.mechanism import Mechanism
from gapoc.notation import (Assembly, BranchPattern, Relation, Structure, build_mechanism,
                            format_structure, looks_like_notation, parse_structure)

DELTA = "3-{-R∥R-Pa-R-; 4∥1, 3⊥1}"
TSAI = "3-{-U-P-U-; 1∥5, 2∥4}"
RPS = "3-{-R⊥P-S-}[1⊥d]"
SARRUS = "{-R∥R∥R-}+{-R∥R∥R-}"
SPHERICAL = "3-{-R-R-R-; concurrent(1,2,3)}[all@o]"
PLANAR = "3-{-R∥R∥R-}[all∥d]"


def _det(a, b, c):
    return dot(a, cross(b, c))


# --------------------------------------------------------------------------
# an independent brute-force look at the built geometry


def _elements(mechanism: Mechanism):
    """Lines ``(label, direction, point)``, free directions and joint centres."""
    lines, directions, centres = [], [], []
    for branch in mechanism.branches:
        for joint in branch.joints:
            if joint.type in ("R", "H", "C"):
                lines.append((joint.name, joint.axis, joint.point))
            elif joint.type == "U":
                lines.append((joint.name + "a", joint.axes[0], joint.point))
                lines.append((joint.name + "b", joint.axes[1], joint.point))
                centres.append((joint.name, joint.point))
            elif joint.type == "S":
                centres.append((joint.name, joint.point))
            elif joint.type == "P":
                directions.append((joint.name, joint.axis))
            elif joint.type == "Pa":
                directions.append((joint.name, joint.axis))
                directions.append((joint.name + "crank", joint.crank))
    return lines, directions, centres


def found_relations(mechanism: Mechanism) -> set:
    """Every relation that holds between two axes, an axis and a centre, or two centres."""
    lines, directions, centres = _elements(mechanism)
    found = set()

    def add(kind, a, b):
        found.add((kind,) + tuple(sorted((a, b))))

    vectors = [(label, d) for label, d, _ in lines] + directions
    for (a, u), (b, v) in combinations(vectors, 2):
        if not any(cross(u, v)):
            add("∥", a, b)
        elif dot(u, v) == 0:
            add("⊥", a, b)
    for (a, u, p), (b, v, q) in combinations(lines, 2):
        if not any(cross(u, v)):
            if not any(cross(sub(q, p), u)):
                add("coaxial", a, b)
        elif dot(sub(q, p), cross(u, v)) == 0:
            add("meet", a, b)
    for name, c in centres:
        for label, d, p in lines:
            if not label.startswith(name) and not any(cross(sub(c, p), d)):
                add("through", label, name)
    for (a, c), (b, e) in combinations(centres, 2):
        if c == e:
            add("same centre", a, b)
    return found


def pairs(kind, labels):
    return {(kind,) + tuple(sorted(p)) for p in combinations(labels, 2)}


def across(kind, left, right):
    return {(kind,) + tuple(sorted((a, b))) for a in left for b in right}


# --------------------------------------------------------------------------
# analysed values


CASES = [
    # text, dof, type, xi, platform dim, derived, branch redundancy
    ("R∥R∥R", 3, "2T1R", [], 3, 0, [0]),
    ("R∥R", 2, "1T1R", [], 2, 1, [0]),
    ("R∥R∥R∥R", 4, "2T1R", [], 3, 0, [1]),
    ("P-P-P", 3, "3T0R", [], 3, 0, [0]),
    (SARRUS, 1, "1T0R", [5], 1, 0, [0, 0]),
    (RPS, 3, "1T2R", [6, 6], 3, 2, [0, 0, 0]),
    (TSAI, 3, "3T0R", [6, 6], 3, 0, [0, 0, 0]),
    (DELTA, 3, "3T0R", [5, 4], 3, 0, [0, 0, 0]),
    (SPHERICAL, 3, "0T3R", [3, 3], 3, 2, [0, 0, 0]),
    (PLANAR, 3, "2T1R", [3, 3], 3, 0, [0, 0, 0]),
    ("6-UPS", 6, "3T3R", [6, 6, 6, 6, 6], 6, 0, [0] * 6),
]


@pytest.mark.parametrize("seed", [0, 11])
@pytest.mark.parametrize("text, dof, motion, xi, dim, derived, redundant", CASES,
                         ids=[c[0] for c in CASES])
def test_built_instances_analyse_to_the_published_numbers(text, dof, motion, xi, dim, derived,
                                                          redundant, seed):
    report = analyze(build_mechanism(text, seed=seed))
    assert report["dof"] == dof
    assert report["xi"] == xi
    assert report["platform"]["type"] == motion
    assert report["platform"]["dim"] == dim
    assert report["platform"]["derived"] == derived
    assert [b["redundant"] for b in report["branches"]] == redundant
    assert report["full_cycle"]["poses_agree"]
    assert report["full_cycle"].get("clear", True)


@pytest.mark.parametrize("text", ["R∥R", "R∥R∥R-P; 4∥1", SARRUS, "3-{-R∥R∥R-R∥R-}"])
def test_several_seeds_give_the_same_numbers(text):
    keys = ("dim", "rotations", "translations", "translation_span", "derived", "type")
    seen = set()
    for seed in (1, 2, 3):
        report = analyze(build_mechanism(text, seed=seed))
        seen.add((report["dof"], tuple(report["xi"]),
                  tuple(report["platform"][k] for k in keys)))
    assert len(seen) == 1


EXAMPLE_NOTATION = {
    "3-RCC-spherical.json": "3-{-R-C-C-}[all@o]",
    "3-RPS.json": RPS,
    "3-UPU-translational.json": TSAI,
    "6-UPS.json": "6-UPS",
    "delta-RRPaR.json": DELTA,
    "sarrus.json": SARRUS,
    "serial-2R-parallel.json": "R∥R",
    "serial-planar-3R.json": "R∥R∥R",
}


@pytest.mark.parametrize("file_name", sorted(EXAMPLE_NOTATION))
def test_notation_instances_agree_with_the_example_files(file_name, example_table):
    """Two ways to one answer: a hand-made example file and a generic instance."""
    if file_name not in example_table:
        pytest.skip(f"{file_name} is not in the example table")
    expected = example_table[file_name]
    report = analyze(build_mechanism(EXAMPLE_NOTATION[file_name], seed=5))
    assert report["dof"] == expected["dof"]
    assert report["xi"] == expected["xi"]
    assert report["platform"]["type"] == expected["type"]
    assert report["platform"]["derived"] == expected["derived"]


# --------------------------------------------------------------------------
# the geometry honours every stated relation and no other


@pytest.mark.parametrize("seed", [0, 4])
def test_delta_geometry_has_exactly_the_stated_relations(seed):
    m = build_mechanism(DELTA, seed=seed)
    expected = set()
    for i in (1, 2, 3):
        group = [f"R{i}1", f"R{i}2", f"R{i}4"]
        expected |= pairs("∥", group)
        expected |= across("⊥", [f"Pa{i}3"], group)
        expected |= across("⊥", [f"Pa{i}3"], [f"Pa{i}3crank"])
    assert found_relations(m) == expected
    for branch in m.branches:
        r1, r2, pa, r4 = branch.joints
        assert r1.axis == r2.axis == r4.axis          # proportional: the same primitive vector
        assert dot(pa.axis, r1.axis) == 0 and dot(pa.crank, pa.axis) == 0


def test_tsai_geometry_has_exactly_the_stated_relations():
    m = build_mechanism(TSAI, seed=2)
    expected = set()
    for i in (1, 2, 3):
        expected |= {("∥", f"U{i}1a", f"U{i}3b"), ("∥", f"U{i}1b", f"U{i}3a"),
                     ("meet", f"U{i}1a", f"U{i}1b"), ("meet", f"U{i}3a", f"U{i}3b")}
    assert found_relations(m) == expected
    u1, _, u3 = m.branches[0].joints
    assert not any(cross(u1.axes[0], u3.axes[1])) and not any(cross(u1.axes[1], u3.axes[0]))


def test_3rps_geometry_r_axes_parallel_to_one_plane_only():
    m = build_mechanism(RPS, seed=0)
    expected = set()
    for i in (1, 2, 3):
        expected.add(("⊥", f"P{i}2", f"R{i}1"))
    assert found_relations(m) == expected
    r_axes = [b.joints[0].axis for b in m.branches]
    p_axes = [b.joints[1].axis for b in m.branches]
    assert _det(*r_axes) == 0                     # [1⊥d]: parallel to one plane
    assert _det(*p_axes) != 0                     # nothing else is coplanar
    centres = [b.joints[2].point for b in m.branches]
    assert any(cross(sub(centres[1], centres[0]), sub(centres[2], centres[0])))


def test_spherical_geometry_every_axis_through_one_point():
    m = build_mechanism(SPHERICAL, seed=1)
    labels = [j.name for b in m.branches for j in b.joints]
    assert found_relations(m) == pairs("meet", labels)
    assert len({j.point for b in m.branches for j in b.joints}) == 1


def test_planar_and_sarrus_geometry():
    planar = build_mechanism(PLANAR, seed=3)
    labels = [j.name for b in planar.branches for j in b.joints]
    assert found_relations(planar) == pairs("∥", labels)
    sarrus = build_mechanism(SARRUS, seed=3)
    assert found_relations(sarrus) == pairs("∥", ["R11", "R12", "R13"]) | \
        pairs("∥", ["R21", "R22", "R23"])


def test_6ups_geometry_is_general():
    m = build_mechanism("6-UPS", seed=0)
    expected = {("meet", f"U{i}1a", f"U{i}1b") for i in range(1, 7)}
    assert found_relations(m) == expected


def test_forced_coplanarity_is_allowed_and_nothing_more():
    # axes 1, 2, 3 all ⊥ axis 4: their directions must be coplanar, the rest general
    m = build_mechanism("R-R-R-R; 4⊥1, 4⊥2, 4⊥3", seed=0)
    assert found_relations(m) == across("⊥", ["R4"], ["R1", "R2", "R3"])
    assert _det(*(j.axis for j in m.branches[0].joints[:3])) == 0
    frame = build_mechanism("R⊥R⊥R; 1⊥3", seed=0)
    assert found_relations(frame) == pairs("⊥", ["R1", "R2", "R3"])


def test_forced_direction_relations_are_accepted_and_named():
    m = build_mechanism("R⊥R⊥R⊥R; 1⊥3, 2⊥4", seed=0)     # 1, 2, 3 a frame; 4 ⊥ 2, 3 → 4 ∥ 1
    assert m.notes == ("relations implied by the structure, true in every instance: "
                       "axis 1 (R1) ∥ axis 4 (R4)",)
    stated = pairs("⊥", ["R1", "R2", "R3"]) | {("⊥", "R2", "R4"), ("⊥", "R3", "R4")}
    assert found_relations(m) == stated | {("∥", "R1", "R4")}
    # axis 1 of every leg ⊥ d and ⊥ d2: either d ∥ d2, or every axis 1 is d × d2; with
    # d ∥ d2 axes 2 and 3 of a leg are parallel lines whose offset lies in the plane of the
    # other translations (more relations between groups), so the builder keeps d × d2
    legs = build_mechanism("3-{-R⊥R-R∥R⊥P-; 5∥1}[2∥d, 3∥d2]", seed=0)
    assert legs.notes == ("relations implied by the structure, true in every instance: "
                          "axis 1 of branch 1 (R11) ∥ axis 1 of branch 2 (R21); "
                          "axis 1 of branch 1 (R11) ∥ axis 1 of branch 3 (R31); "
                          "axis 1 of branch 2 (R21) ∥ axis 1 of branch 3 (R31)",)
    firsts = [b.joints[0].axis for b in legs.branches]
    assert all(not any(cross(u, v)) for u, v in combinations(firsts, 2))     # all ∥ d × d2
    assert build_mechanism(TSAI).notes == ()


def test_assembly_can_make_axes_of_different_branches_one_line():
    m = build_mechanism("3-{-P⊥U⊥P-; 3∥1, 4∥2}[1⊥d, 2∥d2, 2,3@o]", seed=0)
    centres = {b.joints[1].point for b in m.branches}
    first_axes = {b.joints[1].axes[0] for b in m.branches}
    assert len(centres) == 1 and len(first_axes) == 1     # U·1a of every leg: one line
    # axis 1 of every leg ⊥ d and ⊥ d2 (through axis 2): d ∥ d2 would also solve it, but
    # two names are two directions, so every axis 1 is d × d2, and the instance says so
    assert m.notes == ("relations implied by the structure, true in every instance: "
                       "axis 1 of branch 1 (P11) ∥ axis 1 of branch 2 (P21); "
                       "axis 1 of branch 1 (P11) ∥ axis 1 of branch 3 (P31); "
                       "axis 1 of branch 2 (P21) ∥ axis 1 of branch 3 (P31)",)
    with pytest.raises(NotationError, match="unless they are coaxial"):
        parse_structure("2-{-R-R-R-}[1∥d, 3∥d, 1,3@o]")     # inside one branch: say coaxial


def test_coaxial_and_concurrent_clauses():
    m = build_mechanism("R-R-R-R; coaxial(1,3), concurrent(2,3,4)", seed=0)
    expected = {("∥", "R1", "R3"), ("coaxial", "R1", "R3")} | \
        pairs("meet", ["R2", "R3", "R4"]) | across("meet", ["R1"], ["R2", "R4"])
    assert found_relations(m) == expected
    c = build_mechanism("C∥R-U; concurrent(1,3)", seed=0)
    assert found_relations(c) == {("∥", "C1", "R2"), ("meet", "C1", "U3a"),
                                  ("meet", "U3a", "U3b")}


def _random_branch_text(rng):
    letters = ["R", "R", "R", "P", "P", "H", "C", "U", "S", "Pa"]
    joints = [rng.choice(letters) for _ in range(rng.randint(1, 5))]
    text = joints[0]
    for j in joints[1:]:
        text += rng.choice(["-", "-", "∥", "⊥"]) + j
    n = sum({"U": 2, "S": 3}.get(j, 1) for j in joints)
    clauses = []
    for _ in range(rng.randint(0, 2)):
        a, b = rng.randint(1, n), rng.randint(1, n)
        kind = rng.choice(["∥", "⊥", "coaxial", "concurrent"])
        clauses.append(f"{a}{kind}{b}" if kind in "∥⊥" else f"{kind}({a},{b})")
    return text + ("; " + ", ".join(clauses) if clauses else "")


def _expected_relations(mechanism, structure):
    """The relations a single-branch structure states, expanded to joint labels."""
    pattern = structure.branches[0]
    labels, kinds = [], []
    for j, letter in enumerate(pattern.joints, start=1):
        if letter == "U":
            labels += [f"U{j}a", f"U{j}b"]
            kinds += ["line", "line"]
        elif letter == "S":
            labels += [None] * 3
            kinds += ["S"] * 3
        else:
            labels.append(f"{letter}{j}")
            kinds.append("line" if letter in ("R", "H", "C") else "direction")
    group = {a: (a,) for a in range(1, len(labels) + 1) if labels[a - 1]}
    line = dict(group)
    for r in pattern.relations:
        for a in r.axes:
            if r.kind == "parallel":
                group[a] = r.axes
            if r.kind == "coaxial":
                line[a] = r.axes
    expected = set()
    for r in pattern.relations:
        if r.kind == "parallel":
            expected |= pairs("∥", [labels[a - 1] for a in r.axes])
        elif r.kind == "perpendicular":
            expected |= across("⊥", [labels[a - 1] for a in group[r.axes[0]]],
                               [labels[a - 1] for a in group[r.axes[1]]])
        elif r.kind == "coaxial":
            expected |= pairs("coaxial", [labels[a - 1] for a in r.axes])
    points = [[line[a] for a in r.axes] for r in pattern.relations if r.kind == "concurrent"]
    points += [[(a,), (a + 1,)] for a in range(1, len(labels)) if labels[a - 1] and
               labels[a - 1].endswith("a") and labels[a - 1].startswith("U")]
    points = [[line.get(g[0], g) for g in p] for p in points]
    for point in points:
        for g1, g2 in combinations(point, 2):
            expected |= across("meet", [labels[a - 1] for a in g1], [labels[a - 1] for a in g2])
    for a, label in enumerate(labels, start=1):
        if label and label.startswith("Pa"):
            # the crank is ⊥ its pivots, so ⊥ every axis parallel to them
            expected |= across("⊥", [label + "crank"], [labels[g - 1] for g in group[a]])
    return expected


def test_random_structures_round_trip_and_build_exactly_what_they_state():
    rng = random.Random(20261213)
    parsed = built = implied = 0
    for _ in range(300):
        text = _random_branch_text(rng)
        try:
            structure = parse_structure(text)
        except NotationError:
            continue
        parsed += 1
        assert parse_structure(format_structure(structure)) == structure, text
        assert parse_structure(format_structure(structure, ascii=True)) == structure, text
        if built < 60:
            try:
                m = build_mechanism(structure, seed=built)
            except NotationError as error:
                assert "cannot build a generic instance" in str(error)
                continue
            built += 1
            found, expected = found_relations(m), _expected_relations(m, structure)
            if m.notes:
                # relations the stated ones force are accepted, and named
                implied += 1
                assert found > expected, text
                assert m.notes[0].startswith("relations implied by the structure"), text
            else:
                assert found == expected, text
    assert parsed > 100 and built == 60 and implied < built // 2


def test_building_is_deterministic_and_named():
    assert build_mechanism(TSAI, seed=3) == build_mechanism(TSAI, seed=3)
    assert build_mechanism(TSAI, seed=3) != build_mechanism(TSAI, seed=4)
    m = build_mechanism("3-{-R_|_P-S-}[1_|_d]")
    assert m.name == RPS and m.reference_point is None
    assert [j.name for j in m.branches[1].joints] == ["R21", "P22", "S23"]
    assert [b.name for b in m.branches] == ["leg 1", "leg 2", "leg 3"]
    assert build_mechanism("R∥R", name="two R").name == "two R"
    serial = build_mechanism("U-P-S")
    assert [j.name for j in serial.branches[0].joints] == ["U1", "P2", "S3"]
    assert build_mechanism(parse_structure(DELTA), seed=1) == build_mechanism(DELTA, seed=1)
    for joint in (j for b in build_mechanism(DELTA).branches for j in b.joints):
        for vec in (joint.axis, joint.point, joint.crank):
            assert vec is None or all(isinstance(x, Fraction) and x.denominator == 1
                                      for x in vec)
    helix = build_mechanism("H-H").branches[0].joints[0]
    assert isinstance(helix.pitch, Fraction) and helix.pitch != 0


# --------------------------------------------------------------------------
# parsing and printing


def test_parsed_values():
    delta = parse_structure(DELTA)
    assert delta == Structure((BranchPattern(("R", "R", "Pa", "R"), frozenset({
        Relation("parallel", (1, 2, 4)), Relation("perpendicular", (1, 3))})),) * 3)
    tsai = parse_structure("U-P-U; 1∥5, 2∥4").branches[0]
    assert tsai.relations == {Relation("parallel", (1, 5)), Relation("parallel", (2, 4))}
    assert tsai.axis_count == 5
    rps = parse_structure(RPS)
    assert rps.assembly == (Assembly("perpendicular", "d", (1,)),)
    spherical = parse_structure(SPHERICAL)
    assert spherical.assembly == (Assembly("through", "o", (), True),)
    assert spherical.branches[0].relations == {Relation("concurrent", (1, 2, 3))}
    mixed = parse_structure("2-{-R∥R∥R-}+{-P-P-P-}")
    assert [b.joints for b in mixed.branches] == [("R",) * 3, ("R",) * 3, ("P",) * 3]
    assert mixed.is_parallel and not parse_structure("R∥R∥R").is_parallel


@pytest.mark.parametrize("left, right", [
    ("R∥R∥R", "{-R∥R∥R-}"),
    ("R∥R∥R", "R||R||R"),
    ("R∥R∥R", "R‖R‖R"),
    ("R∥R∥R", "R-R-R; 1∥2, 3∥2"),
    ("R∥R∥R", "{ - R ∥ R ∥ R - }"),
    ("3-RPS", "3-{-R-P-S-}"),
    ("3-RPS", "{-R-P-S-}+{R-P-S}+{-R-P-S-}"),
    ("6-UPS", "6-{-U-P-S-}"),
    ("3-RRPaR", "3-{-R-R-Pa-R-}"),
    (RPS, "3-{-R_|_P-S-}[1_|_d]"),
    (RPS, "3-{−R⟂P−S−}[1⊥d]"),
    (DELTA, "3-{-R||R-Pa-R-; 4||1, 3_|_1}"),
    (DELTA, "3-{-R∥R⊥Pa⊥R-; 4∥1}"),
    (DELTA, "3-{-R∥R⊥Pa⊥R; 4∥1-}"),
    (TSAI, "3-{-U-P-U-; 5||1, 4||2}"),
    (TSAI, "3-UPU; 1∥5, 2∥4"),
    (SPHERICAL, "3-{-R-R-R-; concurrent(1,2,3)}[all@o]"),
    ("2-RRR[1∥d, 2∥d]", "2-RRR[1,2∥d]"),
    ("R-R-R; concurrent(1,2,3), concurrent(1,2)", "R-R-R; concurrent(1,2,3)"),
    ("U-R; concurrent(1,2,3)", "U-R; concurrent(3,2,1)"),
    ("U-R; concurrent(1,2)", "U-R"),
])
def test_equal_spellings_give_equal_structures(left, right):
    assert parse_structure(left) == parse_structure(right)


@pytest.mark.parametrize("left, right", [
    ("R∥R∥R", "R∥R-R"),
    ("R-P", "R⊥P"),
    ("R-R; coaxial(1,2)", "R∥R"),
    ("3-RPS", "3-RPS[1⊥d]"),
    ("2-RRR[1∥d]", "2-RRR[1∥d, 2∥e]"),
])
def test_different_structures_differ(left, right):
    assert parse_structure(left) != parse_structure(right)


@pytest.mark.parametrize("text, canonical", [
    ("R||R||R", "{-R∥R∥R-}"),
    ("3-{-R||R-Pa-R-; 4||1, 3_|_1}", "3-{-R∥R⊥Pa⊥R-; 4∥1}"),
    ("U-P-U; 1∥5, 2∥4", "{-U-P-U-; 5∥1, 4∥2}"),
    (SARRUS, "2-{-R∥R∥R-}"),
    ("2-{-R∥R∥R-}+{-P-P-P-}", "2-{-R∥R∥R-}+{-P-P-P-}"),
    ("3-RPS[1_|_d]", "3-{-R-P-S-}[1⊥d]"),
    ("R-R-R-R; coaxial(1,3), 2∥4", "{-R-R-R-R-; 4∥2, coaxial(1,3)}"),
    ("R-R-R; concurrent(3,1,2)", "{-R-R-R-; concurrent(1,2,3)}"),
    ("3-RRR[all@o, 1⊥d]", "3-{-R-R-R-}[1⊥d, all@o]"),
])
def test_canonical_text(text, canonical):
    structure = parse_structure(text)
    assert format_structure(structure) == canonical
    assert str(structure) == canonical
    assert parse_structure(canonical) == structure
    ascii_text = format_structure(structure, ascii=True)
    assert ascii_text.isascii() and parse_structure(ascii_text) == structure


def test_looks_like_notation():
    for text in ("R∥R∥R", "R||R||R", "3-RPS", "6-UPS", RPS, TSAI, DELTA, "{-R-P-S-}", "Pa",
                 "2-{-R∥R∥R-}+{-P-P-P-}", " 3-RPS "):
        assert looks_like_notation(text), text
    for text in ("", "  ", "sarrus", "Sarrus", "delta-RRPaR", "3-RPS.json",
                 "examples/3-RPS", "C:\\mech\\x", "my file", None):
        assert not looks_like_notation(text), text


# --------------------------------------------------------------------------
# errors


@pytest.mark.parametrize("text, position, fragment", [
    ("R-Q", 3, "unknown joint letter 'Q'"),
    ("r-p", 1, "joint letters are upper case"),
    ("{}", 2, "empty branch"),
    ("{-}", 3, "empty branch"),
    ("3-", 3, "expected a joint letter"),
    ("R-", 3, "cannot end with a relation"),
    ("R∥S", 2, "an S joint has no axis"),
    ("R-R; 3∥1", 6, "axis 3 is out of range"),
    ("R-S-R; 2∥1", 8, "S axes cannot be referenced"),
    ("R∥R; 1⊥2", 6, "both parallel and perpendicular"),
    ("R-R; 1∥2, 1⊥2", 11, "both parallel and perpendicular"),
    ("U; 1∥2", 4, "two axes of one U joint"),
    ("R-P; coaxial(1,2)", 16, "a direction without a position"),
    ("R∥R; concurrent(1,2)", 6, "cannot pass through one point unless they are coaxial"),
    ("R-R; 1∥1", 8, "related to itself"),
    ("R-R; concurrent(1,1)", 19, "listed twice"),
    ("R-R; concurrent(1)", 6, "two or more axes"),
    ("R-R; 1-2", 7, "'-' is not a relation between axes"),
    ("R-R; 1", 7, "expected ∥, ⊥ or @ after axis 1"),
    ("R-R; foo(1,2)", 6, "unknown relation 'foo'"),
    ("R-R; 1∥2 2∥1", 10, "expected ',' between relation clauses"),
    ("0-RPS", 1, "count must be 1 or more"),
    ("3RPS", 2, "expected '-' after the branch count 3"),
    ("3-{-R-P-S-", 11, "not closed"),
    ("3-RPS[]", 7, "empty assembly conditions"),
    ("3-RPS[1]", 8, "axis 1 needs a relation"),
    ("3-RPS[1,all]", 12, "axes 1, all need a relation"),
    ("3-RPS[4∥d]", 7, "S joint"),
    ("3-RPS[2@o]", 7, "cannot pass through a point"),
    ("3-RPS[1∥all]", 9, "expected a name"),
    ("3-RPS[1∥d, 1@d]", 12, "used both as a direction"),
    ("3-{R∥R}[1∥d, 2⊥d]", 14, "both parallel and perpendicular"),
    ("2-RRR[1∥d, 3∥d, 1,3@o]", 17, "cannot pass through one point unless they are coaxial"),
    ("R|R", 2, "a single '|'"),
    ("R_R", 2, "unexpected character"),
    ("RR-R", 3, "compact chain"),
    ("R-RR", 4, "either separated"),
    ("{-R-R-}+", 9, "to start a branch"),
    ("-R-R", 1, "needs braces"),
    ("100-R", 1, "too many"),
    # conditions of one branch
    ("{-P-P-; 1@o}+{-R-R-}", 9, "cannot pass through a point"),
    ("{-R-R-; 1∥}+{-R-R-}", 11, "expected an axis number or the name of a common direction"),
    ("{-R-R-; 1∥all}+{-R-R-}", 11, "expected a name for the common direction"),
    ("{-R-R-; 1@d}+{-R-R-}[1∥d]", 22, "used both as a direction"),
    ("{-R-R-; 1∥d, 1⊥d}+{-R-R-}", 14, "both parallel and perpendicular"),
    ("{-R-S-; 2∥d}+{-R-R-}", 9, "S axes cannot be referenced"),
    ("{-R-R-; 1@}+{-R-R-}", 11, "expected a name for the common point"),
])
def test_errors_name_the_position_and_what_was_expected(text, position, fragment):
    with pytest.raises(NotationError) as caught:
        parse_structure(text)
    message = str(caught.value)
    assert fragment in message
    assert f"character {position} " in message
    assert repr(text) in message


def test_empty_text_and_wrong_types():
    with pytest.raises(NotationError, match="empty structure notation"):
        parse_structure("  ")
    with pytest.raises(TypeError):
        parse_structure(3)
    with pytest.raises(TypeError):
        build_mechanism(["R"])
    with pytest.raises(TypeError):
        build_mechanism("R", seed="1")


def test_impossible_or_forcing_relations_are_refused_when_building():
    with pytest.raises(NotationError, match="cannot all hold in space"):
        build_mechanism("R⊥R⊥R⊥R; 1⊥3, 2⊥4, 1⊥4")       # four mutually ⊥ directions
    with pytest.raises(NotationError, match="pass through one point"):
        # three lines meeting pairwise at three points: the builder draws directions first
        build_mechanism("R-R-R; concurrent(1,2), concurrent(2,3), concurrent(1,3)")
    with pytest.raises(NotationError, match="contradictory relations"):
        build_mechanism(Structure((BranchPattern(("R", "R"), frozenset({
            Relation("parallel", (1, 2)), Relation("perpendicular", (1, 2))})),)))
    with pytest.raises(NotationError, match="out of range"):
        build_mechanism(Structure((BranchPattern(("R",), frozenset({
            Relation("parallel", (1, 2))})),)))
    with pytest.raises(NotationError, match="both parallel and perpendicular"):
        format_structure(Structure((BranchPattern(("R", "R"), frozenset({
            Relation("parallel", (1, 2)), Relation("perpendicular", (1, 2))})),)))


def _catalogue_notations():
    try:
        from gapoc import catalogue
        entries = catalogue.catalogue_entries()
    except (ImportError, AttributeError):
        return []
    return [(e["name"], e["notation"], e["dof"], e["type"], e["xi"])
            for e in entries if e.get("notation")]


@pytest.mark.parametrize("name, text, dof, motion, xi", _catalogue_notations()
                         or [pytest.param(None, None, None, None, None,
                                          marks=pytest.mark.skip("no catalogue"))])
def test_catalogue_notations_build_to_the_published_numbers(name, text, dof, motion, xi):
    """The catalogue's hand-placed files and a generic instance of its notation agree."""
    report = analyze(build_mechanism(text, seed=2))
    assert (report["dof"], report["platform"]["type"], report["xi"]) == (dof, motion, xi), name


# --------------------------------------------------------------------------
# conditions of one branch (mixed mechanisms)

MIXED_SCHOENFLIES = "2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}"


@pytest.mark.parametrize("text, canonical", [
    (MIXED_SCHOENFLIES, MIXED_SCHOENFLIES),
    ("{-R∥R∥R-P-; 1∥d}+{-R∥R∥R-P-; 1∥d}", "2-{-R∥R∥R-P-}[1∥d]"),
    ("{-R-P-S-; 1⊥d}+{-R-P-S-}[1⊥d]", "2-{-R-P-S-}[1⊥d]"),
    ("{-R-R-; 1∥2∥d}+{-R-R-}", "{-R∥R-; 2∥d}+{-R-R-}"),
    ("{-R-R-R-; concurrent(1,2,3), 1@o}+{-R-R-R-; concurrent(1,2,3)}[2@o]",
     "{-R-R-R-; concurrent(1,2,3), 1@o}+{-R-R-R-; concurrent(1,2,3)}[2@o]"),
    ("2-{-R_|_P-S-; 1_|_d}+{-P_|_R-S-; 2_|_d}", "2-{-R⊥P-S-; 1⊥d}+{-P⊥R-S-; 2⊥d}"),
])
def test_branch_conditions_print_canonically(text, canonical):
    structure = parse_structure(text)
    assert format_structure(structure) == canonical
    assert parse_structure(canonical) == structure


def test_branch_conditions_are_values_of_their_branches():
    structure = parse_structure(MIXED_SCHOENFLIES)
    assert structure.assembly == (Assembly("parallel", "d", (1,), branches=(0, 1)),
                                  Assembly("parallel", "d", (2,), branches=(2,)))


def test_branch_conditions_are_honoured_by_the_instance():
    mechanism = build_mechanism(MIXED_SCHOENFLIES + "+{-R∥R∥R-P-}", seed=4)
    first = [b.joints[0].axis for b in mechanism.branches[:2]]
    second = mechanism.branches[2].joints[1].axis
    free = mechanism.branches[3].joints[0].axis
    assert cross(first[0], first[1]) == (0, 0, 0) and cross(first[0], second) == (0, 0, 0)
    assert cross(first[0], free) != (0, 0, 0)
    assert analyze(mechanism)["platform"]["type"] == "3T0R"   # the free leg's R axes differ
    assert analyze(build_mechanism(MIXED_SCHOENFLIES, seed=4))["platform"]["type"] == "3T1R"


@pytest.mark.parametrize("text", ["3-{-P-S-}[2,3,4@o]", "3-{-R-S-}[2@o]",
                                  "{-R-S-; 2@o}+{-P-S-; 3@o}+{-P-S-}"])
def test_s_centres_through_a_common_point(text):
    structure = parse_structure(text)
    assert parse_structure(format_structure(structure)) == structure
    mechanism = build_mechanism(structure, seed=2)
    placed = [b.joints[-1].point for b in mechanism.branches]
    at_o = placed if text.startswith("3-") else placed[:2]
    assert len(set(at_o)) == 1
    assert len(set(placed)) == (1 if text.startswith("3-") else 2)


def test_s_axes_take_only_a_point():
    with pytest.raises(NotationError, match=r"S joint, whose axes cannot be referenced.*2@o"):
        parse_structure("3-{-P-S-}[2∥d]")
    with pytest.raises(NotationError, match=r"S axes cannot be referenced"):
        parse_structure("{-P-S-; 2∥d}+{-P-S-}")
