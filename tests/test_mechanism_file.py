"""Reading and writing ``gapoc.mechanism/1`` files (gapoc.mechanism_file, SPEC §2).

Bad input is refused with a :class:`MechanismError` whose message names the
branch, the joint and the field; exact numbers stay exact through a round trip.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from gapoc.errors import GapocError, MechanismError
from gapoc.mechanism import Joint
from gapoc.mechanism_file import (FORMAT, dumps_mechanism, exact_json_number, load_mechanism,
                                  loads_mechanism, mechanism_to_dict, parse_mechanism,
                                  write_atomically)

VENDORED = Path(__file__).resolve().parent / "data" / "examples"


def _good():
    """Two branches; the second joint of the second branch is the one broken below."""
    return {"format": FORMAT, "name": "test", "reference_point": [0, 0, "3/2"],
            "branches": [
                {"name": "leg A", "joints": [
                    {"type": "R", "axis": [0, 1, 0], "point": [2, 0, 0]},
                    {"type": "P", "axis": [-1, 0, 1.5]},
                    {"type": "S", "point": [1, 0, 1.5]}]},
                {"joints": [
                    {"type": "U", "axes": [[1, 0, 0], [0, 1, 0]], "point": [0, 0, 0]},
                    {"type": "R", "axis": [0, 0, 1], "point": [1, 1, 1]},
                    {"type": "H", "axis": [1, 1, 0], "point": [0, 2, 0], "pitch": "1/4"},
                    {"type": "C", "axis": [0, 1, 1], "point": [3, 0, 0]},
                    {"type": "Pa", "axis": [0, 0, 1], "crank": [2, 1, 0], "name": "parallelogram"},
                ]}]}


def test_the_good_file_parses_exactly():
    m = parse_mechanism(_good())
    assert m.name == "test" and m.is_parallel
    assert m.reference_point == (0, 0, Fraction(3, 2))
    assert [j.name for j in m.branches[1].joints] == ["U21", "R22", "H23", "C24",
                                                      "parallelogram"]
    assert [b.name for b in m.branches] == ["leg A", "leg 2"]
    assert m.branches[0].joints[1].axis == (-1, 0, Fraction(3, 2))
    assert m.branches[1].joints[2].pitch == Fraction(1, 4)
    assert m.branches[1].freedom == 2 + 1 + 1 + 2 + 1


def _broken(branch, joint, change):
    data = _good()
    change(data["branches"][branch]["joints"][joint])
    return data


# (id, branch index, joint index, change, field named in the message)
BAD_JOINTS = [
    ("unknown type", 1, 1, lambda j: j.update(type="Q"), "type"),
    ("missing type", 1, 1, lambda j: j.pop("type"), "type"),
    ("missing axis", 1, 1, lambda j: j.pop("axis"), "axis"),
    ("missing point", 1, 1, lambda j: j.pop("point"), "point"),
    ("zero axis", 1, 1, lambda j: j.update(axis=[0, 0, 0]), "axis"),
    ("short axis", 1, 1, lambda j: j.update(axis=[0, 1]), "axis"),
    ("axis not a list", 1, 1, lambda j: j.update(axis="z"), "axis"),
    ("text in a vector", 1, 1, lambda j: j.update(point=[0, "one", 0]), "point"),
    ("boolean in a vector", 1, 1, lambda j: j.update(point=[0, True, 0]), "point"),
    ("NaN in a vector", 1, 1, lambda j: j.update(point=[0, float("nan"), 0]), "point"),
    ("infinity in a vector", 1, 1, lambda j: j.update(axis=[0, float("inf"), 1]), "axis"),
    ("unknown field", 1, 1, lambda j: j.update(colour="red"), "colour"),
    ("field of another type", 1, 1, lambda j: j.update(pitch=1), "pitch"),
    ("U axes parallel", 1, 0, lambda j: j.update(axes=[[1, 0, 0], [-2, 0, 0]]), "axes"),
    ("U one axis", 1, 0, lambda j: j.update(axes=[[1, 0, 0]]), "axes"),
    ("U zero axis", 1, 0, lambda j: j.update(axes=[[1, 0, 0], [0, 0, 0]]), "axes"),
    ("Pa crank not ⊥ axis", 1, 4, lambda j: j.update(crank=[2, 1, 1]), "crank"),
    ("Pa zero crank", 1, 4, lambda j: j.update(crank=[0, 0, 0]), "crank"),
    ("H bad pitch", 1, 2, lambda j: j.update(pitch="steep"), "pitch"),
    ("H missing pitch", 1, 2, lambda j: j.pop("pitch"), "pitch"),
    ("actuated S", 0, 2, lambda j: j.update(actuated=True), "actuated"),
    ("actuated U", 1, 0, lambda j: j.update(actuated=True), "actuated"),
    ("actuated C", 1, 3, lambda j: j.update(actuated=True), "actuated"),
    ("actuated not a boolean", 1, 1, lambda j: j.update(actuated="yes"), "actuated"),
    ("empty name", 1, 1, lambda j: j.update(name="  "), "name"),
]


@pytest.mark.parametrize("case", BAD_JOINTS, ids=[c[0] for c in BAD_JOINTS])
def test_bad_joint_is_refused_naming_branch_joint_and_field(case):
    _, branch, joint, change, field = case
    with pytest.raises(MechanismError) as caught:
        parse_mechanism(_broken(branch, joint, change))
    message = str(caught.value)
    assert f"branch {branch + 1}" in message
    assert f"joint {joint + 1}" in message
    assert f"'{field}'" in message
    if branch == 0:
        assert "'leg A'" in message                 # a named branch is named


NON_FINITE_TEXT = ["NaN", "Infinity", "-Infinity"]


@pytest.mark.parametrize("constant", NON_FINITE_TEXT)
def test_non_finite_json_number_is_refused_naming_branch_joint_and_field(constant):
    """``NaN``/``Infinity`` in the JSON text are refused where they stand (SPEC §2)."""
    text = json.dumps(_good()).replace('"point": [1, 1, 1]', f'"point": [1, {constant}, 1]')
    assert constant in text
    with pytest.raises(MechanismError) as caught:
        loads_mechanism(text)
    message = str(caught.value)
    assert "branch 2" in message and "joint 2" in message and "'point'" in message


def test_huge_json_number_is_exact_not_infinite():
    text = json.dumps(_good()).replace('"point": [1, 1, 1]', '"point": [1, 1e400, 1]')
    m = loads_mechanism(text)
    assert m.branches[1].joints[1].point[1] == 10**400


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(format="gapoc.mechanism/2"), ["'format'", "gapoc.mechanism/1"]),
    (lambda d: d.pop("format"), ["'format'"]),
    (lambda d: d.update(colour="red"), ["'colour'"]),
    (lambda d: d.update(branches=[]), ["'branches'"]),
    (lambda d: d.pop("branches"), ["'branches'"]),
    (lambda d: d.update(reference_point=[0, 0]), ["'reference_point'"]),
    (lambda d: d.update(reference_point=[0, "x", 0]), ["'reference_point'"]),
    (lambda d: d.update(name=7), ["'name'"]),
    (lambda d: d["branches"][1].update(joints=[]), ["branch 2", "'joints'"]),
    (lambda d: d["branches"][1].update(colour="red"), ["branch 2", "'colour'"]),
    (lambda d: d["branches"][1]["joints"].__setitem__(0, "R"), ["branch 2", "joint 1"]),
])
def test_bad_file_structure(change, words):
    data = _good()
    change(data)
    with pytest.raises(MechanismError) as caught:
        parse_mechanism(data)
    for word in words:
        assert word in str(caught.value)


def test_repeated_joint_names_are_refused():
    data = _good()
    data["branches"][1]["joints"][1]["name"] = "parallelogram"
    with pytest.raises(MechanismError, match="parallelogram"):
        parse_mechanism(data)


def test_not_json_and_not_an_object():
    with pytest.raises(MechanismError, match="not valid JSON"):
        loads_mechanism("{format: 1}")
    with pytest.raises(MechanismError, match="one JSON object"):
        loads_mechanism("[1, 2]")


def test_mechanism_error_is_a_gapoc_value_error():
    assert issubclass(MechanismError, GapocError) and issubclass(MechanismError, ValueError)


# -- exact numbers and round trips --------------------------------------------------------


def test_exact_strings_and_decimals_stay_exact():
    text = json.dumps(_good()).replace('"point": [1, 1, 1]', '"point": ["2/3", 0.1, "-7/21"]')
    m = loads_mechanism(text)
    assert m.branches[1].joints[1].point == (Fraction(2, 3), Fraction(1, 10), Fraction(-1, 3))
    again = json.loads(dumps_mechanism(m))
    assert again["branches"][1]["joints"][1]["point"] == ["2/3", "1/10", "-1/3"]


def test_round_trip_gives_an_equal_mechanism():
    data = _good()
    data["branches"][1]["joints"][1]["actuated"] = True
    m = parse_mechanism(data)
    text = dumps_mechanism(m)
    assert text.endswith("\n")
    again = loads_mechanism(text)
    assert again == m
    assert again.branches[1].joints[1].actuated
    assert dumps_mechanism(again) == text                        # deterministic
    assert mechanism_to_dict(again) == json.loads(text)


def test_round_trip_of_every_example(load_example, example_name):
    m = parse_mechanism(load_example(example_name), example_name)
    assert loads_mechanism(dumps_mechanism(m)) == m


def test_round_trip_without_reference_point():
    data = _good()
    del data["reference_point"]
    m = parse_mechanism(data)
    assert m.reference_point is None
    assert "reference_point" not in mechanism_to_dict(m)
    assert loads_mechanism(dumps_mechanism(m)) == m


@pytest.mark.parametrize("value, expected", [
    (Fraction(2, 3), "2/3"), (Fraction(4, 2), 2), (0, 0), (Fraction(-1, 3), "-1/3")])
def test_exact_json_number(value, expected):
    assert exact_json_number(value) == expected


def test_default_names_of_a_serial_chain():
    m = parse_mechanism({"format": FORMAT, "branches": [{"joints": [
        {"type": "R", "axis": [0, 0, 1], "point": [0, 0, 0]}, {"type": "P", "axis": [1, 0, 0]}]}]})
    assert [j.name for j in m.branches[0].joints] == ["R1", "P2"]
    assert m.branches[0].name == "chain" and not m.is_parallel
    assert isinstance(m.branches[0].joints[0], Joint)


# -- files on disk -----------------------------------------------------------------------


def test_load_and_write_atomically(tmp_path):
    m = parse_mechanism(_good())
    path = tmp_path / "sub" / "m.json"
    write_atomically(path, dumps_mechanism(m))
    assert load_mechanism(path) == m
    assert [p.name for p in path.parent.iterdir()] == ["m.json"]   # no temporary left
    write_atomically(path, dumps_mechanism(m).replace('"test"', '"renamed"'))
    assert load_mechanism(path).name == "renamed"


def test_unreadable_files_are_mechanism_errors(tmp_path):
    with pytest.raises(MechanismError, match="cannot read"):
        load_mechanism(tmp_path / "missing.json")
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe\x00{")
    with pytest.raises(MechanismError, match="UTF-8"):
        load_mechanism(binary)
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "gapoc.mechanism/1", "branches": [{"joints": [{"type": "Q"}]}]}',
                      encoding="utf-8")
    with pytest.raises(MechanismError) as caught:
        load_mechanism(broken)
    assert "branch 1, joint 1" in str(caught.value) and "'type'" in str(caught.value)


def test_every_example_file_loads(examples_dir, example_name):
    m = load_mechanism(examples_dir / example_name)
    assert m.name == example_name[:-5]
    assert m.reference_point is not None


def test_vendored_examples_match_the_shared_ones(examples_dir, example_table):
    """The fixture checks itself: the README table lists exactly the files, copies agree."""
    assert sorted(p.name for p in examples_dir.glob("*.json")) == sorted(example_table)
    assert len(example_table) == 8
    for name in example_table:
        vendored = json.loads((VENDORED / name).read_text(encoding="utf-8"))
        shared = json.loads((examples_dir / name).read_text(encoding="utf-8"))
        assert vendored == shared, f"tests/data/examples/{name} is out of date"
    assert (VENDORED / "README.md").read_text(encoding="utf-8") == \
        (examples_dir / "README.md").read_text(encoding="utf-8")


def test_float_written_numbers_are_counted_exact_intent_is_not():
    from gapoc.mechanism_file import float_written_numbers, is_float_written, loads_mechanism
    text = ('{"format": "gapoc.mechanism/1", "branches": [{"joints": ['
            '{"type": "R", "axis": [0, 0.30000000000000004, 1], "point": [0.1, "2/3", 1.5]},'
            '{"type": "P", "axis": [0.7071067811865476, 0, 0.7071067811865475]}]}]}')
    mechanism = loads_mechanism(text)
    assert float_written_numbers(mechanism) == 3
    assert not any(is_float_written(x) for x in (Fraction(1, 10), Fraction(2, 3),
                                                 Fraction(3, 2), Fraction(1, 10**12)))
