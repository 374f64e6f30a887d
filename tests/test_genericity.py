"""The one generic-instance builder and its one genericity check.

* :func:`gapoc.genericity.unstated_relations` refuses an instance with a right
  angle nobody stated between axes at a distance, with assembly conditions or
  without, and accepts relations the stated ones force;
* the notation (:func:`gapoc.notation.build_mechanism`) and the synthesiser
  (:func:`gapoc.synth.instances.build_branch`,
  :func:`gapoc.synth.assembly.build_parallel_mechanism`, ``build_mixed_mechanism``)
  build through the same function, and no module builds joints of a generic
  instance on its own;
* minimality by geometry: two label sets with one geometry are one row.
"""

from __future__ import annotations

import ast
import random
from pathlib import Path

import pytest

from gapoc.genericity import relations_holding, unstated_relations
from gapoc.mechanism import Branch, Joint, Mechanism
from gapoc.notation import build_mechanism, parse_structure
from gapoc.structure import plan_structure
from gapoc.synth.assembly import (AssemblyChoice, build_mixed_mechanism,
                                  build_parallel_mechanism, structure_value)
from gapoc.synth.instances import build_branch
from gapoc.synth.minimality import geometry, is_weaker_geometry, same_geometry
from gapoc.synth.patterns import parse_key

ROOT = Path(__file__).resolve().parents[1]


def _leg(b, axes, points):
    return Branch(f"leg {b + 1}", tuple(
        Joint("R", f"R{b + 1}{i + 1}", axis=a, point=p)
        for i, (a, p) in enumerate(zip(axes, points))))


def _unstated(text, mechanism):
    return unstated_relations(plan_structure(parse_structure(text)), mechanism)


def test_a_right_angle_at_a_distance_is_refused_without_assembly():
    # axis 1 ⊥ axis 3 (not adjacent), nothing else special
    leg = _leg(0, [(0, 0, 1), (1, 2, 3), (1, 0, 0)], [(0, 0, 0), (2, -1, 5), (-3, 4, 1)])
    found = _unstated("R-R-R", Mechanism("m", (leg,)))
    assert set(found) == {("⊥", ("a", 0, 1), ("a", 0, 3))}
    assert found[("⊥", ("a", 0, 1), ("a", 0, 3))] == "direction"
    assert _unstated("R-R-R; 1⊥3", Mechanism("m", (leg,))) == {}


def test_a_right_angle_at_a_distance_is_refused_with_assembly_conditions():
    # 3-{-R-R-R-}[1∥d]: every axis 1 ∥ d = z; leg 2 has axis 3 ⊥ axis 1 (unstated)
    seconds = [(1, 2, 3), (2, -1, 1), (3, 1, -2)]
    thirds = [(1, 1, 1), (4, -3, 0), (2, 3, 5)]
    legs = tuple(_leg(b, [(0, 0, 1), seconds[b], thirds[b]],
                      [(b, 2 * b, 0), (3, b, 1), (-2, 1, b + 4)]) for b in range(3))
    found = _unstated("3-{-R-R-R-}[1∥d]", Mechanism("m", legs))
    assert ("⊥", ("a", 1, 1), ("a", 1, 3)) in found
    # the across-legs relations the condition states are not reported
    assert not any(r[0] == "∥" for r in found)


def test_the_synthesiser_draws_no_unstated_right_angle_with_assembly_conditions():
    """Rows with such accidents before (bench/genericity.py counted 9 in 2T1R at 4 joints)."""
    for key, option in [
            ("P.R.R.R|0.1.1.2|0-1||",                     # 3-{-P⊥R∥R-R-}[2∥d]
             AssemblyChoice(((0, "general"), (1, "parallel"), (2, "general")), ())),
            ("R.P.R.R|0.1.0.2|0-1||",                     # 3-{-R⊥P-R-R-; 3∥1}[1⊥d]
             AssemblyChoice(((0, "normal"), (1, "general"), (2, "general")), ()))]:
        pattern = parse_key(key)
        plan = plan_structure(structure_value(pattern, 3, option))
        for seed in range(6):
            mechanism = build_parallel_mechanism(pattern, 3, option, seed)
            assert mechanism is not None
            found = unstated_relations(plan, mechanism)
            implied = " ".join(mechanism.notes)
            # whatever holds beyond the statement is forced and said so in the notes
            assert not found or implied, (key, seed, sorted(found)[:3])
            assert not any(r[0] == "⊥" for r in found), (key, seed)


def test_a_forced_relation_is_accepted_and_named():
    # 1, 2, 3 a frame and 4 ⊥ 2, 3: 4 ∥ 1 in every instance
    m = build_mechanism("R⊥R⊥R⊥R; 1⊥3, 2⊥4", seed=3)
    found = _unstated("R⊥R⊥R⊥R; 1⊥3, 2⊥4", m)
    assert set(found) == {("∥", ("a", 0, 1), ("a", 0, 4))}
    assert "axis 1 (R1) ∥ axis 4 (R4)" in m.notes[0]


def test_two_parallel_lines_through_one_stated_point_are_one_line():
    """Pa⊥P∥U [1⊥d, 2∥d2, 3,4@o]: every P ∥ d2, so every pivot is d × d2 and every U's
    first axis (∥ P) passes through o: forced, parallel and through one point."""
    pattern = parse_key("Pa.P.R.R|0.1.1.2|0-1|2-3|")
    option = AssemblyChoice(((0, "normal"), (1, "parallel"), (2, "general")), ((0, "common"),))
    m = build_parallel_mechanism(pattern, 3, option, 5)
    holds = relations_holding(m)
    assert ("coaxial", ("a", 0, 3), ("a", 1, 3)) in holds
    assert "Pa11) ∥ axis 1 of branch 2 (Pa21)" in m.notes[0]


def _calls(monkeypatch):
    import gapoc.generic_builder as builder

    calls = []
    original = builder.build_mechanism

    def spy(*args, **kwargs):
        calls.append(args[0])
        return original(*args, **kwargs)

    monkeypatch.setattr(builder, "build_mechanism", spy)
    monkeypatch.setattr(builder, "_original_build_mechanism", original, raising=False)
    return calls


def test_the_notation_and_the_synthesiser_use_the_same_builder(monkeypatch):
    calls = _calls(monkeypatch)
    pattern = parse_key("R.R.Pa.R|0.0.1.0|0-1||")
    assert build_branch(pattern, random.Random(1)) is not None
    assert len(calls) == 1
    option = AssemblyChoice(((0, "parallel"), (1, "general")), ())
    assert build_parallel_mechanism(pattern, 3, option, 2) is not None
    assert calls[-1] == structure_value(pattern, 3, option)
    legs = [pattern, parse_key("R.R.R.P|0.0.0.1|||")]
    assert build_mixed_mechanism(legs, 4) is not None
    assert len(calls) >= 3
    import gapoc.generic_builder
    import gapoc.notation

    # the notation's (and the API's, through it) is the same function object
    assert gapoc.notation.build_mechanism is original_builder()


def original_builder():
    import gapoc.generic_builder as builder

    return builder.__dict__.get("_original_build_mechanism", builder.build_mechanism)


def test_no_second_builder_appears():
    """Only the builder, the file reader and the motion/analysis code construct joints."""
    allowed = {"gapoc_core/generic_builder.py", "gapoc_core/mechanism_file.py",
               "gapoc_core/mechanism.py", "gapoc_core/motion.py", "gapoc_core/analysis.py",
               "gapoc_core/derivation.py", "gapoc_core/local_dimension.py",
               "gapoc_core/report.py", "gapoc_core/sketch.py", "catalogue/relations.py"}
    builders = []
    for folder in ("gapoc_core", "synth", "rules", "catalogue"):
        for path in sorted((ROOT / folder).glob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            makes = any(isinstance(node, ast.Call) and getattr(node.func, "id", None) == "Joint"
                        for node in ast.walk(tree))
            name = f"{folder}/{path.name}"
            if makes and name not in allowed:
                builders.append(name)
            if folder == "synth":   # (patterns.direction_order probes directions, builds none)
                assert "random_direction" not in path.read_text(encoding="utf-8"), name
    assert builders == []


@pytest.mark.parametrize("seed", [5, 6])
def test_two_label_sets_with_one_geometry_are_one(seed):
    """Pa⊥P∥U with [1∥d, 2⊥d2] and [1⊥d, 2∥d2]: pivots parallel, P's parallel, either way."""
    pattern = parse_key("Pa.P.R.R|0.1.1.2|0-1|2-3|")
    first = AssemblyChoice(((0, "parallel"), (1, "normal"), (2, "general")), ((0, "common"),))
    second = AssemblyChoice(((0, "normal"), (1, "parallel"), (2, "general")), ((0, "common"),))
    a = geometry(build_parallel_mechanism(pattern, 3, first, seed))
    b = geometry(build_parallel_mechanism(pattern, 3, second, seed))
    assert same_geometry(a, b)
    weaker = AssemblyChoice(((0, "parallel"), (1, "general"), (2, "general")), ((0, "common"),))
    c = geometry(build_parallel_mechanism(pattern, 3, weaker, seed))
    assert is_weaker_geometry(c, a) and not is_weaker_geometry(a, c)


def test_the_search_keeps_one_row_per_geometry():
    from gapoc.synth.assembly import assembly_text
    from gapoc.synth.branches import branch_record
    from gapoc.synth.search import AssemblyTask, evaluate_assemblies

    key = "Pa.P.R.R|0.1.1.2|0-1|2-3|"
    record = branch_record(key)
    _, accepted, _ = evaluate_assemblies(AssemblyTask(key, 2, 1, 3, False, record.numbers))
    pattern = parse_key(key)
    texts = [assembly_text(pattern, o) for o in accepted]
    assert not ({"[1∥d, 2⊥d2, 3,4@o]", "[1⊥d, 2∥d2, 3,4@o]"} <= set(texts)), texts
    shapes = [geometry(build_parallel_mechanism(pattern, 3, o, 11)) for o in accepted]
    for i, x in enumerate(shapes):
        for j, y in enumerate(shapes):
            assert i == j or not (is_weaker_geometry(x, y) or same_geometry(x, y)), \
                (texts[i], texts[j])


def test_coplanar_directions_are_every_coplanar_triple_of_classes():
    """The coplanar relations are those of every triple of direction classes (the search
    makes each pair's cross product once), on axes of small integers that fall into
    parallel classes and coplanar triples often."""
    from itertools import combinations

    from gapoc import genericity

    rng = random.Random(5)
    found = 0
    for _ in range(60):
        def axis():
            while True:
                v = tuple(rng.randint(-1, 1) for _ in range(3))
                if any(v):
                    return v
        legs = tuple(Branch(f"leg{b}", tuple(Joint("R", f"R{b}{j}", axis=axis(),
                                                   point=tuple(rng.randint(-3, 3) for _ in range(3)))
                                             for j in range(4)))
                     for b in range(3))
        mechanism = Mechanism("random", legs)
        directions = genericity._entities(genericity._Branches(legs))[0]
        classes = genericity._parallel_classes(directions)
        expected = {("coplanar",) + tuple(sorted((x, y, z)))
                    for (v1, k1), (v2, k2), (v3, k3) in combinations(classes, 3)
                    if genericity._dot(v1, genericity._cross(v2, v3)) == 0
                    for x in k1 for y in k2 for z in k3}
        found += bool(expected)
        assert {r for r in relations_holding(mechanism) if r[0] == "coplanar"} == expected
    assert found > 30


@pytest.mark.parametrize("text", [
    "3-{-R-R-R-}", "3-{-R∥R∥R-}", "3-{-R-R∥R-}", "3-{-P-R-R-}", "3-{-Pa-R-R-}",
    "3-{-R⊥P-R-}", "2-{-R-R-R-R-}", "3-{-R-U-}", "3-{-S-R-}", "2-{-P⊥R∥R∥R-}"])
def test_unstated_relations_test_stated_groups_once_and_find_the_same(text):
    """:func:`unstated_relations` tests a stated relation of directions once per stated
    groups, not per axis; it finds what testing every measured relation finds, on draws of
    small integer axes (parallel classes, right angles and coplanar triples everywhere)
    read against the plan of ``text`` and against the plans of two stronger structures."""
    from gapoc.genericity import _stated
    from gapoc.mechanism import Branch, Joint, Mechanism

    structure = parse_structure(text)
    plan = plan_structure(structure)
    rng = random.Random(len(text))
    compared = nonempty = 0
    for draw in range(40):
        mechanism = build_mechanism(structure, seed=draw)
        # the same joints with small integer directions: relations everywhere

        def axis():
            while True:
                v = tuple(rng.randint(-1, 1) for _ in range(3))
                if any(v):
                    return v
        legs = []
        for branch in mechanism.branches:
            joints = []
            for j in branch.joints:
                if j.type == "U":
                    joints.append(Joint("U", j.name, axes=(axis(), axis()), point=j.point))
                elif j.type == "S":
                    joints.append(j)
                elif j.type == "Pa":
                    joints.append(Joint("Pa", j.name, axis=axis(), crank=axis()))
                else:
                    joints.append(Joint(j.type, j.name, axis=axis(), point=j.point))
            legs.append(Branch(branch.name, tuple(joints)))
        special = Mechanism("special", tuple(legs))
        for instance in (mechanism, special):
            stated = _stated(plan)
            expected = {r for r in relations_holding(instance) if not stated(r)}
            try:
                found = unstated_relations(plan, instance)
            except ValueError:        # a U whose two axes were drawn parallel: no instance
                continue
            assert set(found) == expected
            assert all(level == ("direction" if r[0] in ("∥", "⊥", "coplanar") else
                                 "position") for r, level in found.items())
            compared += 1
            nonempty += bool(expected)
    assert compared >= 60 and nonempty >= 30


def _small_vectors(rng, count):
    out = []
    while len(out) < count:
        v = tuple(rng.randint(-2, 2) for _ in range(3))
        if any(v):
            out.append(v)
    return out


def test_the_vectorised_pair_and_triple_tests_are_the_plain_ones():
    """:func:`perpendicular_pairs` and :func:`coplanar_triples` in int64 give the pairs and
    triples (in their order) of the plain loops, and of the Python-int path they take on
    large entries (the same vectors scaled past the int64 bound: the same relations)."""
    from itertools import combinations

    from gapoc.genericity import _INT64_SAFE, _cross, _dot, coplanar_triples, perpendicular_pairs

    rng = random.Random(3)
    seen_pairs = seen_triples = 0
    for _ in range(150):
        vectors = _small_vectors(rng, rng.randint(0, 14))
        big = [tuple(x * 2 * _INT64_SAFE for x in v) for v in vectors]
        pairs = [(i, j) for (i, v1), (j, v2) in combinations(enumerate(vectors), 2)
                 if _dot(v1, v2) == 0]
        triples = sorted(((i, j, m) for i, j, m in combinations(range(len(vectors)), 3)
                          if _dot(vectors[i], _cross(vectors[j], vectors[m])) == 0),
                         key=lambda t: (t[1], t[2], t[0]))
        assert perpendicular_pairs(vectors) == perpendicular_pairs(big) == pairs
        assert coplanar_triples(vectors) == coplanar_triples(big) == triples
        seen_pairs += bool(pairs)
        seen_triples += bool(triples)
    assert seen_pairs > 80 and seen_triples > 80


def test_parallel_classes_by_line_are_the_pairwise_classes():
    from gapoc.genericity import _parallel_classes, _parallel_classes_pairwise

    rng = random.Random(4)
    merged = 0
    for _ in range(200):
        vectors = [tuple(rng.randint(-1, 1) or 1 for _ in range(2)) + (rng.randint(-1, 1),)
                   for _ in range(rng.randint(1, 12))]
        scales = [rng.choice((-3, -1, 1, 2)) for _ in vectors]      # parallel, not equal
        directions = {("a", 0, i): tuple(k * x for x in v)
                      for i, (k, v) in enumerate(zip(scales, vectors))}
        classes = _parallel_classes(directions)
        assert classes == _parallel_classes_pairwise(directions)
        merged += len(classes) < len(directions)
    assert merged > 100
    zero = {"x": (1, 0, 0), "y": (0, 0, 0), "z": (0, 1, 0)}        # the pairwise rule's answer
    assert _parallel_classes(zero) == [((1, 0, 0), ["x", "y"]), ((0, 1, 0), ["z"])]


@pytest.mark.parametrize("text", ["3-{-R-R∥R-}", "3-{-R⊥P-R-}", "2-{-P⊥R∥R∥R-}",
                                  "3-{-Pa-R-R-}"])
def test_unstated_directions_come_in_the_order_of_the_measured_relations(text):
    """The builder counts problems in the order the relations are found (ties in its
    message go to the first): the unstated relations of directions are the measured
    relations filtered, in :func:`_direction_relations`' order, not merely the same set."""
    from gapoc import genericity

    plan = plan_structure(parse_structure(text))
    stated = genericity._stated(plan)
    rng = random.Random(9)
    listed = 0
    for draw in range(30):
        mechanism = build_mechanism(parse_structure(text), seed=draw)
        directions = genericity._entities(genericity._Branches(mechanism.branches))[0]
        directions = {k: tuple(rng.randint(-1, 1) or 1 for _ in range(3))
                      if rng.random() < 0.5 else v for k, v in directions.items()}
        classes = genericity._parallel_classes(directions)
        expected = [r for _, _, relations in genericity._direction_relations(classes)
                    for r in relations() if not stated(r)]
        assert genericity._unstated_directions(classes, stated) == expected
        listed += len(expected)
    assert listed > 50


@pytest.mark.parametrize("text", ["3-{-R-R∥R-}", "3-{-R⊥P-R-}[1⊥d]", "3-{-Pa-R-U-}",
                                  "3-{-S-R-}", "2-{-P⊥R∥R∥H-}",
                                  "3-{-R-R-R-; concurrent(1,2,3)}[1⊥d]",
                                  "3-{-Pa⊥P∥U-}[1∥d, 2⊥d2]"])
def test_a_draw_is_checked_on_its_integers_as_on_its_mechanism(text):
    """The builder checks each draw on its integer joints (``_accidental``) and makes the
    Fraction mechanism only for the draw it keeps: the relations found are those of
    :func:`unstated_relations` on that mechanism, in the same order."""
    import random as _random

    from gapoc import generic_builder as gb
    from gapoc.direction_draw import direction_order, draw_directions

    structure = parse_structure(text)
    plan = plan_structure(structure)
    found_any = 0
    for seed in range(25):
        rng = _random.Random(seed)
        pitches = gb._draw_pitches(structure, rng)
        order = direction_order(plan, rng if seed % 3 else None)
        directions, cranks, problem = draw_directions(plan, order, rng)
        if problem is not None:
            continue
        geometry = gb._Geometry(directions, cranks, *gb._draw_positions(plan, directions, rng))
        mechanism = gb._mechanism(plan, *geometry, pitches, "instance")
        expected = list(unstated_relations(plan, mechanism).items())
        found = gb._accidental(plan, geometry, pitches)
        assert [(r, level) for r, (level, _) in found.items()
                if r[0] != "∥named"] == expected
        found_any += bool(found)
    assert found_any >= 1          # draws with unstated relations are compared too
