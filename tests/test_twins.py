"""Verification shared by the writings of one chain (:mod:`gapoc.synth.twins`).

The axis matching of two writings, the pair labels against a built
mechanism, and on real syntheses: the rows read from a twin are the rows a
full verification of every writing gives, and a wrong prediction is caught.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from gapoc.mechanism import branch_pairs
from gapoc.synth import search, twins
from gapoc.synth.assembly import AssemblyChoice, build_parallel_mechanism
from gapoc.synth.normal_form import leg_writing, mechanism_key, mechanism_legs
from gapoc.synth.patterns import parse_key
from gapoc.synth.twins import axis_permutation, pair_labels

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401


def _writing(key):
    return leg_writing(parse_key(key))


def test_an_r_and_a_p_along_its_axis_swap_places():
    assert axis_permutation(_writing("R.P.P|0.0.1|||"), _writing("P.R.P|0.0.1|||")) == (1, 0, 2)


def test_a_c_is_matched_with_r_parallel_p():
    # C-P-P and P∥R-P-P: the C's R and P change places
    assert axis_permutation(_writing("R.P.P.P|0.0.1.2|||0-1"),
                            _writing("P.R.P.P|0.0.1.2|||")) == (1, 0, 2, 3)


def test_translations_side_by_side_follow_every_order():
    source = _writing("P.P.Pa|0.1.2|||")
    target = _writing("Pa.P.P|0.1.2|||")
    origin = axis_permutation(source, target)
    assert origin is not None and source[0][origin[0]] == "Pa"
    assert [source[0][k] for k in origin] == list(target[0])


def test_joints_that_do_not_commute_are_not_matched():
    assert axis_permutation(_writing("R.P|0.1|||"), _writing("P.R|0.1|||")) is None


@pytest.mark.parametrize("key", ["R.P.P.P|0.0.1.2|||0-1",      # C-P-P
                                 "R.R.P|0.1.2|0-1|0-1|",         # U-P
                                 "P.R.R.R|0.1.1.1|||",           # P-R∥R∥R
                                 "P.P.Pa|0.1.2|||"])
def test_pair_labels_are_the_mechanisms(key):
    pattern = parse_key(key)
    option = AssemblyChoice((), ())
    mechanism = build_parallel_mechanism(pattern, 3, option, seed=7)
    assert mechanism is not None
    assert pair_labels(pattern, 3, option) == \
        [[p.label for p in branch_pairs(b)] for b in mechanism.branches]


@pytest.mark.parametrize("source, target, shared", [
    ("P.P.R|0.1.1|||", "P.P.R|0.1.0|||", True),                 # the classes renumbered
    ("P.R.P|0.1.1|||", "P.P.R|0.1.0|||", True),                 # the lone R moves
    ("R.P.R.R.R|0.0.1.2.3||2-3-4|", "P.R.R.R.R|0.0.1.2.3||2-3-4|", False)])  # C-S, P∥R-S
def test_lone_r_centres_and_a_shared_d_are_carried_to_a_twin(source, target, shared):
    # the map once raised KeyError on a lone R through o and refused every shared d
    first = search.AssemblyTask(source, a=2, b=1, n=3, allow_idle=False, expected=None)
    second = first._replace(key=target)
    options = search.ordered_options(parse_key(source), 2)
    groups = len(parse_key(source).concurrent)
    assert any(c == "common" for o in options for g, c in o.centres if g >= groups)
    assert any(o.shared for o in options) == shared
    for option in options:
        mapped = twins.map_options([option], first, second, search.ordered_options)
        assert mapped is not None and len(mapped) == 1
        assert twins.map_options(mapped, second, first, search.ordered_options) == [option]
        # the same chain by its normal form, the other way to it
        assert mechanism_key(mechanism_legs([parse_key(source)] * 3, option)) == \
            mechanism_key(mechanism_legs([parse_key(target)] * 3, mapped[0]))


def test_an_option_the_map_does_not_know_is_assembled_in_full():
    @dataclass(frozen=True)
    class Wider(AssemblyChoice):
        lines: tuple = ()

    first = search.AssemblyTask("R.P.P|0.0.1|||", a=2, b=1, n=3, allow_idle=False, expected=None)
    second = first._replace(key="P.R.P|0.0.1|||")
    known = AssemblyChoice(((0, "normal"), (1, "general")), ((0, "general"),))
    unknown = Wider(known.directions, known.centres, lines=((0, "common"),))
    assert twins.map_options([known], first, second, search.ordered_options) is not None
    assert twins.map_options([known, unknown], first, second, search.ordered_options) is None

    def doubled(pattern, a):
        return search.ordered_options(pattern, a) * 2

    assert twins.map_options([known], first, second, doubled) is None


def test_twin_keys_are_assembled_once_per_set_of_task_fields():
    calls = []

    def evaluate(tasks):
        calls.extend(tasks)
        return [(t.key, [], 1) for t in tasks]

    first = search.AssemblyTask("R.P.P|0.0.1|||", a=2, b=1, n=3, allow_idle=False, expected=None)
    tasks = [first, first._replace(key="P.R.P|0.0.1|||"),
             first._replace(key="P.R.P|0.0.1|||", prune=False)]
    _, counts = twins.evaluate_sharing_twins(tasks, evaluate, search.ordered_options)
    assert [t.key for t in calls] == ["R.P.P|0.0.1|||", "P.R.P|0.0.1|||"]
    assert counts["assemblies_read_from_a_twin"] == 1


def _run(target, check=False, **options):
    """A synthesis with every writing shared (default) or computed in full (``check``),
    on the session's library cache when the test asks for ``synth_cache``."""
    options.setdefault("cache", "GAPOC_CACHE" in os.environ)
    if check:
        def every_writing(tasks, verify, check=False, store=None, read=None):
            return twins.verify_sharing_twins(tasks, verify, store=store, share=False)

        def every_key(tasks, evaluate, options_of, check=False):
            results = list(evaluate(tasks))
            return results, {"assembled_in_full": len(tasks), "assemblies_read_from_a_twin": 0,
                             "assembly_twin_disagreements": 0}

        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(search, "verify_sharing_twins", every_writing)
            patch.setattr(search, "evaluate_sharing_twins", every_key)
            return search.synthesize(target, **options)
    return search.synthesize(target, **options)


@pytest.mark.parametrize("target, joints", [
    ("3T0R", 3), ("2T0R", 3),
    pytest.param("1T0R", 3, marks=pytest.mark.slow),
    pytest.param("3T0R", 4, marks=pytest.mark.slow)])
def test_rows_read_from_a_twin_are_the_full_verification(target, joints, synth_cache):
    shared = _run(target, max_joints=joints)
    full = _run(target, check=True, max_joints=joints)
    assert shared.counts["read_from_a_twin"] > 0                  # the test can fail
    assert full.counts["read_from_a_twin"] == full.counts["assemblies_read_from_a_twin"] == 0
    assert shared.counts["assemblies_read_from_a_twin"] > 0
    assert shared.counts["twin_prediction_disagreements"] == 0
    assert shared.rows == full.rows and shared.rejected == full.rejected


def test_the_check_compares_every_reading_and_keeps_the_rows(synth_cache):
    shared = _run("2T0R", max_joints=3)
    checked = search.synthesize("2T0R", max_joints=3, check_rules=True)
    assert checked.counts["read_from_a_twin"] == shared.counts["read_from_a_twin"] > 0
    assert checked.counts["twin_prediction_disagreements"] == 0
    assert checked.counts["assembly_twin_disagreements"] == 0
    assert checked.rows == shared.rows


def test_a_wrong_prediction_is_caught_and_the_chain_verified_in_full(monkeypatch):
    true_rows = _run("3T0R", max_joints=3, cache=False).rows
    predict = twins.predicted_row

    def better_than_it_is(*arguments):
        row = predict(*arguments)
        if row is not None:                # a score better than the primary's
            row["over_constraints"] = int(row["over_constraints"]) - 1
        return row

    monkeypatch.setattr(twins, "predicted_row", better_than_it_is)
    caught = _run("3T0R", max_joints=3, cache=False)
    assert caught.counts["twin_prediction_disagreements"] > 0
    assert caught.rows == true_rows


def test_a_wrong_assembly_reading_is_listed_by_the_check(monkeypatch):
    def nothing_accepted(accepted, primary_task, task, options_of):
        return []

    monkeypatch.setattr(twins, "map_options", nothing_accepted)
    checked = search.synthesize("3T0R", max_joints=3, cache=False, check_rules=True)
    assert checked.counts["assembly_twin_disagreements"] > 0


def test_twin_readings_in_parallel_are_the_readings_in_this_process(monkeypatch):
    """The search reads the twins in chunks of chains on ``--jobs`` workers
    (:func:`twins.read_twins`); the rows are the rows read in this process."""
    seen = []
    serial = twins.read_twins

    def counted(readings):
        seen.append(len(readings))
        return serial(readings)

    monkeypatch.setattr(search, "read_twins", counted)     # jobs=1 runs it here: counted
    here = search.synthesize("3T0R", max_joints=4, jobs=1, cache=False)
    parallel = search.synthesize("3T0R", max_joints=4, jobs=2, cache=False)
    assert here.counts["read_from_a_twin"] > 0 and sum(seen) > 0
    assert repr(here.rows) == repr(parallel.rows)
    assert here.counts == parallel.counts
