"""The type synthesis on small targets: rows, mechanism files, minimality, options.

Every accepted row is checked again from the outside: its mechanism file is
written, read back with :mod:`gapoc.mechanism_file` and analysed afresh; no
accepted assembly is strictly weaker than another accepted one of the same
branch, and no strictly weaker assembly than an accepted one gives the
target (checked here by exact numbers on instances built independently).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from gapoc.analysis import analyze
from gapoc.errors import GapocError, TargetError
from gapoc.mechanism_file import load_mechanism
from gapoc.notation import parse_structure
from gapoc.synth.assembly import (assembly_options, assembly_text, build_parallel_mechanism,
                                  is_weaker, structure_notation, structure_value)
from gapoc.synth.branches import instance_seed
from gapoc.synth.output import write_outputs
from gapoc.synth.patterns import parse_key
from gapoc.synth.search import CSV_FIELDS, mechanism_numbers, synthesize
from gapoc.synth.targets import parse_target

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

# 2T0R at max-joints 4 takes minutes with right angles between any classes: 3 is enough here
SMALL = [("1T0R", {"max_joints": 3}), ("2T0R", {"max_joints": 3})]


@pytest.fixture(scope="module", params=SMALL, ids=[t for t, _ in SMALL])
def small(request, synthesis):
    target, options = request.param
    return synthesis(target, **options)


def test_rows_have_the_target(small):
    a, b = parse_target(small.target)
    assert small.rows
    assert small.counts["accepted"] == len(small.rows)
    for row in small.rows:
        assert row["target"] == small.target
        assert row["type"] == small.target
        assert row["dof"] == a + b
        assert row["verified"] is True and row["status"] == "accepted" and row["reason"] == ""
        assert row["n_branches"] == max(2, a + b)
        assert set(CSV_FIELDS) <= set(row)
    ids = [row["id"] for row in small.rows]
    assert ids == [f"{small.target}-{i:04d}" for i in range(1, len(ids) + 1)]
    assert set(small.mechanisms) >= set(ids)
    for row in small.rejected:
        assert row["verified"] is False and row["reason"]


def test_structures_are_unique(small):
    """Two rows with one structure text would be one mechanism type listed twice."""
    seen = {}
    for row in small.rows:
        seen.setdefault(row["structure"], []).append(row["_key"])
    twice = {s: keys for s, keys in seen.items() if len(keys) > 1}
    assert not twice, twice


def test_mechanism_files_reanalysed(small, tmp_path):
    written = write_outputs([small], tmp_path)
    assert [row["id"] for row in written] == [row["id"] for row in small.rows]
    for row in small.rows:
        path = tmp_path / row["mechanism_file"]
        mechanism = load_mechanism(path)
        report = analyze(mechanism)
        assert report["platform"]["type"] == row["type"], row["structure"]
        assert report["dof"] == row["dof"], row["structure"]
        assert len(mechanism.branches) == row["n_branches"]
        assert mechanism.reference_point is not None


def _options_by_text(pattern):
    return {assembly_text(pattern, option): option for option in assembly_options(pattern)}


def _accepts(mechanism, a, b):
    numbers = mechanism_numbers(mechanism)
    return numbers["translations"] == a and numbers["rotations"] == b and numbers["dof"] == a + b


def test_accepted_assemblies_are_minimal(small):
    a, b = parse_target(small.target)
    by_key = {}
    for row in small.rows:
        if isinstance(row["_key"], tuple):
            continue
        pattern = parse_key(row["_key"])
        option = _options_by_text(pattern)[row["assembly_symbols"]]
        by_key.setdefault(row["_key"], []).append(option)
    special = 0
    for key, options in by_key.items():
        pattern = parse_key(key)
        for x in options:
            assert not any(is_weaker(y, x) for y in options), (key, x)
            for weaker in assembly_options(pattern):
                if not is_weaker(weaker, x):
                    continue
                special += 1
                # two instances the search never drew; a special one may pass alone
                passes = 0
                for salt in (7, 8):
                    mechanism = build_parallel_mechanism(
                        pattern, max(2, a + b), weaker,
                        instance_seed(key + assembly_text(pattern, weaker), salt))
                    passes += mechanism is not None and _accepts(mechanism, a, b)
                assert passes < 2, \
                    (key, assembly_text(pattern, weaker), "is weaker and gives the target")
    assert special > 0  # some accepted rows need an assembly condition


def test_is_weaker_is_a_strict_order():
    pattern = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")     # the 3-RPS leg
    options = assembly_options(pattern)
    for x in options:
        assert not is_weaker(x, x)
        for y in options:
            if is_weaker(x, y):
                assert not is_weaker(y, x)
                for z in options:
                    if is_weaker(y, z):
                        assert is_weaker(x, z)
    general = next(o for o in options if o.is_general)
    assert all(is_weaker(general, o) for o in options if o is not general)


@pytest.mark.parametrize("key", ["R.P.R.R.R|0.1.2.3.4||2-3-4|", "R.R.Pa.R|0.0.1.0|0-1||",
                                 "R.R.P.R.R|0.1.2.1.0||0-1,3-4|", "R.R.R.R.P|0.0.1.1.1|||",
                                 "P.R.P.R|0.1.1.2|||1-2"])
def test_structure_text_reads_back_as_the_structure_value(key):
    """Two ways to a row's structure: printed by the synthesiser and read by the notation,
    or built as the notation's value directly; for every assembly of the vocabulary."""
    pattern = parse_key(key)
    for option in assembly_options(pattern):
        for n in (2, 3):
            text = structure_notation(pattern, n, option)
            assert parse_structure(text) == structure_value(pattern, n, option), text


def test_four_branches(synthesis):
    result = synthesis("1T0R", max_joints=2, branches=4)
    assert result.rows
    for row in result.rows:
        assert row["n_branches"] == 4 and row["structure"].startswith("4-")
        assert len(result.mechanisms[row["id"]].branches) == 4
        assert row["type"] == "1T0R" and row["dof"] == 1 and row["verified"] is True


@pytest.mark.parametrize("options, parameter", [
    ({"max_joints": 7}, "max_joints"), ({"max_joints": 0}, "max_joints"),
    ({"branches": 1}, "branches"), ({"jobs": 0}, "jobs"),
    ({"joint_types": ("R", "Q")}, "joint_types"), ({"joint_types": ()}, "joint_types"),
    ({"backend": "spark"}, "backend"),
    ({"backend": "dask"}, "scheduler"),           # no scheduler
])
def test_invalid_options_raise_naming_the_parameter(options, parameter, synth_cache):
    """A library error names the parameter (the CLI translates it to its flag), never a flag."""
    options = {"max_joints": 2, **options}
    with pytest.raises(GapocError) as info:
        synthesize("1T0R", cache=False, **options)
    message = str(info.value)
    assert message.startswith(f"{parameter} must") or message.startswith(f"{parameter}:")
    assert "--" not in message


@pytest.mark.parametrize("target", ["4T0R", "0T0R", "3T", "xyz", "", "3T4R"])
def test_invalid_targets_raise(target):
    with pytest.raises(TargetError, match="accepted"):
        synthesize(target, max_joints=2)


# --------------------------------------------------------------------------
# one instance never decides


def test_acceptance_needs_a_second_instance(monkeypatch):
    from gapoc.synth import search

    verdicts = {}
    monkeypatch.setattr(search, "_accepts_mechanism", lambda m, a, b, idle: verdicts[m])

    def decide(*votes):
        verdicts.clear()
        verdicts.update({salt: vote for salt, vote in enumerate(votes)})
        return search._accepted_generically(lambda salt: salt, 2, 0, False)

    assert decide(True, True, False) == (True, 2)      # two agree: no third
    assert decide(True, False, False) == (False, 3)    # a special first instance
    assert decide(True, False, True) == (True, 3)      # a special second instance
    assert decide(False, True, True) == (False, 1)     # the first instance must pass
    assert search._accepted_generically(lambda salt: None, 2, 0, False) == (False, 0)
    # draws that cannot be built are skipped, and one instance alone is not enough
    verdicts.clear()
    verdicts.update({0: True, 3: True})
    assert search._accepted_generically(lambda salt: salt if salt in (0, 3) else None,
                                        2, 0, False) == (True, 2)
    assert search._accepted_generically(lambda salt: salt if salt == 0 else None,
                                        2, 0, False) == (False, 1)


def test_a_special_instance_is_outvoted():
    """2-{-P∥U-P-}[1∥d] once passed as 2T0R: its first instance had the legs' last P
    directions in one plane with d, which the assembly does not state.  The one
    genericity check now refuses such an instance."""
    from gapoc.genericity import unstated_relations
    from gapoc.structure import plan_structure
    from gapoc.synth import search
    from gapoc.synth.assembly import AssemblyChoice

    key = "P.R.R.P|0.0.1.2||1-2|"
    option = AssemblyChoice(((0, "parallel"), (1, "general"), (2, "general")), ((0, "general"),))
    pattern = parse_key(key)
    first = build_parallel_mechanism(pattern, 2, option, search._seed(key, option))
    plan = plan_structure(structure_value(pattern, 2, option))
    assert unstated_relations(plan, first) == {}
    assert not search._accepts_mechanism(first, 2, 0, False)
    ok, _ = search._accepted_generically(
        lambda salt: build_parallel_mechanism(pattern, 2, option, search._seed(key, option, salt)),
        2, 0, False)
    assert not ok

def test_a_row_is_built_from_a_draw_that_gives_the_target():
    """3-{-R∥R-P-P-R-; 4∥1, 5∥3}: the first draw of its general assembly puts the three
    legs' constraint couples in one plane (a determinant of six directions, no relation of
    the vocabulary), so it reads 3T1R with ξ = (6, 5); the assembly stage outvotes it,
    and the row is built from the next draw, which gives 3T0R."""
    from gapoc.genericity import unstated_relations
    from gapoc.structure import plan_structure
    from gapoc.synth import search

    key = "R.R.P.P.R|0.0.1.0.1|||"
    pattern = parse_key(key)
    option = search.ordered_options(pattern, 3)[0]
    assert option.is_general
    first = build_parallel_mechanism(pattern, 3, option, search._seed(key, option))
    assert unstated_relations(plan_structure(structure_value(pattern, 3, option)), first) == {}
    numbers = search.mechanism_numbers(first)
    assert (numbers["dim"], numbers["xi"]) == (4, [6, 5])
    task = search.VerifyTask(key, option, 3, 0, 3, False, None)
    assert search.generic_candidate(*task)[3] == 1
    row, mechanism = search.verify_candidate(task)
    assert (row["status"], row["type"], row["xi"], row["dof"]) == ("accepted", "3T0R", "6 6", 3)
    second = build_parallel_mechanism(pattern, 3, option, search._seed(key, option, 1))
    assert [b.joints for b in mechanism.branches] == [b.joints for b in second.branches]


def test_a_row_keeps_its_first_draw_when_no_draw_gives_the_target(monkeypatch):
    from gapoc.synth import search

    built = []

    def build(key, assembly, n, expected, salt=0):
        built.append(salt)
        return (f"draw {salt}", "structure", [])

    monkeypatch.setattr(search, "_build_candidate", build)
    monkeypatch.setattr(search, "_screen_accepts", lambda m, a, b, idle: m == "draw 3")
    monkeypatch.setattr(search, "mechanism_numbers", lambda m: {"translations": 0,
                                                                 "rotations": 0, "dof": 0})
    assert search.generic_candidate("k", None, 3, 0, 3, False, None)[::3] == ("draw 0", 0)
    monkeypatch.setattr(search, "mechanism_numbers", lambda m: {"translations": 3,
                                                                 "rotations": 0, "dof": 3}
                        if m == "draw 3" else {"translations": 0, "rotations": 0, "dof": 0})
    built.clear()
    assert search.generic_candidate("k", None, 3, 0, 3, False, None)[::3] == ("draw 3", 3)
    assert built == [0, 1, 2, 3]


def test_the_verification_takes_the_assembly_stage_instance_as_built():
    """An accepted option's first instance, kept by the assembly stage, is the mechanism a
    rebuild for its row gives (only the name differs before renaming)."""
    from gapoc.synth import search
    from gapoc.synth.library import build_library

    library = build_library(3, targets=[(2, 1)], cache=False)
    compared = 0
    for key in search.branch_candidates(library, 2, 1):
        task = search.AssemblyTask(key, 2, 1, 3, False, library.records[key].numbers)
        kept = {}
        _, options, _ = search.evaluate_assemblies(task, kept)
        assert set(kept) <= set(options)
        for option in kept:
            row = search.VerifyTask(key, option, 2, 1, 3, False, task.expected)
            assert search.generic_candidate(*row, built=kept[option]) == \
                search.generic_candidate(*row)
            compared += 1
    assert compared >= 20


def test_synthesize_hands_each_kept_instance_to_its_verification(monkeypatch):
    """Verification builds only the rows whose instance the assembly stage did not keep, and
    the rows are those of building every row afresh."""
    from gapoc.synth import search

    builds = []
    build = search._build_candidate

    def counted(*args, **kwargs):
        builds.append(args[0])
        return build(*args, **kwargs)

    monkeypatch.setattr(search, "_build_candidate", counted)
    reused = synthesize("2T0R", max_joints=3, jobs=1, cache=False)
    with_reuse = len(builds)
    monkeypatch.setattr(search, "_verify_chunk",
                        lambda pairs: [search.verify_candidate(task) for task, _ in pairs])
    builds.clear()
    fresh = synthesize("2T0R", max_joints=3, jobs=1, cache=False)
    assert fresh.counts["verified_in_full"] == reused.counts["verified_in_full"]
    assert len(builds) >= with_reuse + reused.counts["verified_in_full"] // 2
    assert reused.rows == fresh.rows and reused.rejected == fresh.rejected


def test_a_mixed_candidate_takes_its_kept_instance_as_built():
    from gapoc.synth import search
    from gapoc.synth.mixed_search import MixedTask, evaluate_mixed

    keys = ("R.R.R.P|0.0.0.1|||", "P.R.R.R|0.1.1.1|||") * 2           # 3T1R, 4 legs
    expected = ((4, 1, 3, 3),) * 4
    kept = {}
    _, options, _ = evaluate_mixed(MixedTask(keys, 3, 1, False, expected), kept)
    assert options and set(kept) == set(options)
    for option in options:
        row = search.VerifyTask(keys, option, 3, 1, 4, False, expected)
        assert search.generic_candidate(*row, built=kept[option]) == search.generic_candidate(*row)
