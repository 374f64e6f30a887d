"""Verification shared by the writings of one chain (:mod:`gapoc.synth.twins`).

The axis matching of two writings, the pair labels against a built
mechanism, and on real syntheses: the rows read from a twin are the rows a
full verification of every writing gives, and a wrong prediction is caught.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from gapoc.mechanism import branch_pairs
from gapoc.synth import search, twins
from gapoc.synth.assembly import AssemblyChoice, build_parallel_mechanism
from gapoc.synth.normal_form import leg_writing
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


def _run(target, check=False, **options):
    """A synthesis with every writing shared (default) or computed in full (``check``),
    on the session's library cache when the test asks for ``synth_cache``."""
    options.setdefault("cache", "GAPOC_CACHE" in os.environ)
    if check:
        def every_writing(tasks, verify, check=False, store=None):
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
