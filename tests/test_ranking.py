"""Families, score, filters and orderings: on rows in memory and read back from the CSV,
ids in catalogue order, ``write_outputs`` options, and the ``synthesize`` flags."""

from __future__ import annotations

import csv
import random
import subprocess
import sys
from pathlib import Path

import pytest

from gapoc.catalogue.csv_io import read_catalogue
from gapoc.analysis import analyze
from gapoc.errors import GapocError
from gapoc.synth.output import OUTPUT_FIELDS, write_outputs
from gapoc.synth.ranking import (RANK_FIELDS, actuator_distance, base_actuated, family,
                                 filter_rows, joints_per_leg, parallelograms, rank_result, score,
                                 sort_rows)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesis, synthesize_command  # noqa: E402,F401

FILTERS = [{"max_joints_per_leg": 2}, {"max_over_constraints": 1}, {"max_kappa": 0},
           {"base_actuated_only": True}, {"no_parallelogram": True}, {"no_inactive": True}]


@pytest.fixture(scope="module")
def result(synthesis):
    return synthesis("2T0R", max_joints=3)


@pytest.fixture(scope="module")
def written(result, tmp_path_factory):
    out = tmp_path_factory.mktemp("ranked")
    write_outputs([result], out, page=False)
    return out


def test_the_csv_has_the_ranking_columns_and_the_same_answers(written):
    with open(written / "catalogue.csv", encoding="utf-8", newline="") as handle:
        assert tuple(next(csv.reader(handle))) == OUTPUT_FIELDS
    assert set(RANK_FIELDS) <= set(OUTPUT_FIELDS)
    for row in read_catalogue(written / "catalogue.csv"):    # every value a string
        assert row["family"] == family(row) == row["branch_structures"]
        assert int(row["joints_per_leg"]) == joints_per_leg(row)
        assert int(row["score"]) == score(row)


def test_ids_follow_the_score(result, written):
    rows = read_catalogue(written / "catalogue.csv")
    assert [r["id"] for r in rows] == [f"2T0R-{k:04d}" for k in range(1, len(rows) + 1)]
    scores = [(int(r["score"]), int(r["joints_per_leg"]), r["structure"]) for r in rows]
    assert scores == sorted(scores)
    assert sorted(r["structure"] for r in rows) == sorted(r["structure"] for r in result.rows)


def test_ranking_keeps_each_mechanism_with_its_row(result):
    ranked = rank_result(result)
    assert [r["id"] for r in ranked.rows] == [r["id"] for r in result.rows]   # 0001.. again
    for row in ranked.rows:
        assert ranked.mechanisms[row["id"]].name == row["structure"]
        assert row["mechanism_file"] == f"mechanisms/{row['id']}.json"
    assert rank_result(ranked).rows == ranked.rows                              # idempotent
    assert [r["id"] for r in result.rows][0] == "2T0R-0001"                       # input kept


def test_the_order_does_not_depend_on_the_input_order(result):
    rows = list(result.rows)
    shuffled = rows[:]
    random.Random(3).shuffle(shuffled)
    for column in (None, "over_constraints", "structure", "actuation", "coupling_degree"):
        assert [r["structure"] for r in sort_rows(rows, column)] == \
            [r["structure"] for r in sort_rows(shuffled, column)]


def test_sort_by_a_column_orders_numbers_as_numbers():
    rows = [{"structure": s, "branch_structures": "P-P", "over_constraints": o,
             "coupling_degree": k, "actuation": "P11"}
            for s, o, k in (("a", "10", ""), ("b", "9", "2"), ("c", "", "0"))]
    assert [r["structure"] for r in sort_rows(rows, "over_constraints")] == ["b", "a", "c"]
    assert [r["structure"] for r in sort_rows(rows, "coupling_degree")] == ["c", "b", "a"]


def test_score_terms():
    base = {"structure": "x", "branch_structures": "R-R-R", "over_constraints": 0,
            "coupling_degree": 0, "actuation": "R11, R21"}
    assert score(base) == 9
    assert score({**base, "branch_structures": "R-R-R-R"}) == 12          # a joint: +3
    assert score({**base, "over_constraints": 2}) == 11                   # +1 each
    assert score({**base, "coupling_degree": 1}) == 11                    # κ: +2 each
    assert score({**base, "actuation": "R12, R21"}) == 11                 # one joint up: +2
    assert score({**base, "branch_structures": "R-Pa-R"}) == 11           # a Pa: +2
    assert score({**base, "actuation": ""}) == 19                         # none valid: +10
    assert score({**base, "coupling_degree": ""}) == 15                   # κ unknown = 3
    mixed = {**base, "branch_structures": "R-R + Pa-Pa-P-R; 4⊥3"}
    assert joints_per_leg(mixed) == 4 and parallelograms(mixed) == 2
    compound = {**base, "branch_structures": "C-U-S"}                    # as --max-joints
    assert joints_per_leg(compound) == 7 and score(compound) == 9 + 3 * 4


def test_actuation_labels_of_compound_joints():
    assert actuator_distance({"actuation": "C11p, U22a, S31x"}) == 1
    assert base_actuated({"actuation": "Pa11, Pa21"})
    with pytest.raises(GapocError, match="cannot read the joint label 'motor'"):
        actuator_distance({"actuation": "motor"})


def _first_joints(mechanism):
    return [branch.joints[0].name for branch in mechanism.branches]


@pytest.mark.parametrize("flt", FILTERS, ids=lambda f: next(iter(f)))
def test_each_filter_keeps_exactly_what_it_says(result, flt):
    rows = sort_rows(result.rows)
    kept = filter_rows(rows, **flt)
    (name, value), = flt.items()

    def passes(r):
        if name == "max_joints_per_leg":       # from the mechanism's own joint freedoms
            legs = result.mechanisms[r["id"]].branches
            return max(b.freedom for b in legs) <= value
        if name == "max_over_constraints":
            return r["over_constraints"] <= value
        if name == "max_kappa":
            return r["coupling_degree"] != "" and r["coupling_degree"] <= value
        if name == "base_actuated_only":        # read from the mechanism, not the labels
            labels = [x.strip() for x in r["actuation"].split(",") if x.strip()]
            first = _first_joints(result.mechanisms[r["id"]])
            return bool(labels) and all(any(x.startswith(f) for f in first) for x in labels)
        if name == "no_inactive":               # read from the analysis, not the column
            report = analyze(result.mechanisms[r["id"]], at_configuration=False)
            return not report["full_cycle"]["inactive_joints"]
        return "Pa" not in r["branch_structures"]

    assert kept == [r for r in rows if passes(r)]


def test_filters_compose_and_commute(result):
    rows = sort_rows(result.rows)
    one, two = FILTERS[1], FILTERS[4]
    both = filter_rows(rows, **one, **two)
    assert both == filter_rows(filter_rows(rows, **one), **two) == \
        filter_rows(filter_rows(rows, **two), **one)
    assert filter_rows(rows) == rows
    assert len(filter_rows(rows, max_over_constraints=0)) < len(rows)    # the data can fail


def test_write_outputs_filters_and_sorts_keeping_ids(result, written, tmp_path):
    everything = {r["structure"]: r["id"] for r in read_catalogue(written / "catalogue.csv")}
    low = min(r["over_constraints"] for r in result.rows)
    write_outputs([result], tmp_path, sort="actuation", page=False,
                  filters={"max_over_constraints": low, "no_parallelogram": True})
    rows = read_catalogue(tmp_path / "catalogue.csv")
    assert rows and len(rows) < len(everything)
    for row in rows:
        assert everything[row["structure"]] == row["id"]               # the same id as unfiltered
        assert int(row["over_constraints"]) <= low and "Pa" not in row["family"]
    assert [r["actuation"] for r in rows] == sorted(r["actuation"] for r in rows)
    assert sorted(p.name for p in (tmp_path / "mechanisms").iterdir()) == \
        sorted(f"{r['id']}.json" for r in rows)


@pytest.mark.parametrize("options, message", [
    ({"sort": "colour"}, "sort: unknown column 'colour'"),
    ({"filters": {"max_kappa": -1}}, "max_kappa must be a whole number at least 0, got -1"),
    ({"filters": {"kappa": 1}}, "filters: unknown filter kappa"),
])
def test_bad_options_write_nothing(result, tmp_path, options, message):
    with pytest.raises(GapocError, match=message):
        write_outputs([result], tmp_path / "out", page=False, **options)
    assert not (tmp_path / "out").exists()


def _cli(args, env):
    return subprocess.run(synthesize_command() + [str(a) for a in args], env=env,
                          capture_output=True, text=True, timeout=600)


def test_the_command_line_filters_and_sorts(result, written, cli_env, tmp_path):
    others = filter_rows(read_catalogue(written / "catalogue.csv"), max_joints_per_leg=3,
                         max_kappa=0, base_actuated_only=True)
    low = min(int(r["over_constraints"]) for r in others)
    done = _cli(["--target", "2T0R", "--max-joints", 3, "--out", tmp_path, "--jobs", 1,
                 "--max-over-constraints", low, "--sort", "actuation",
                 "--max-joints-per-leg", 3, "--max-kappa", 0, "--base-actuated", "--quiet"],
               cli_env)
    assert done.returncode == 0, done.stderr
    rows = read_catalogue(tmp_path / "catalogue.csv")
    expected = filter_rows(others, max_over_constraints=low)
    assert 0 < len(expected) < len(result.rows)
    assert [r["actuation"] for r in rows] == sorted(r["actuation"] for r in rows)
    assert sorted(r["id"] for r in rows) == sorted(r["id"] for r in expected)


@pytest.mark.parametrize("args, message", [
    (["--sort", "colour"], "error: --sort: unknown column 'colour'"),
    (["--max-kappa", "-1"], "error: --max-kappa must be a whole number at least 0, got -1"),
    (["--max-joints-per-leg", "-2"], "error: --max-joints-per-leg must be"),
])
def test_the_command_line_refuses_bad_options_in_one_line(cli_env, tmp_path, args, message):
    done = _cli(["--target", "2T0R", "--max-joints", 3, "--out", tmp_path / "out", *args],
                cli_env)
    assert done.returncode == 2
    assert done.stderr.startswith(message) and done.stderr.count("\n") == 1, done.stderr
    assert not (tmp_path / "out").exists()


def test_no_parallelogram_and_no_page_flags(written, cli_env, tmp_path):
    done = _cli(["--target", "2T0R", "--max-joints", 3, "--out", tmp_path, "--jobs", 1,
                 "--no-parallelogram", "--no-page", "--quiet"], cli_env)
    assert done.returncode == 0, done.stderr
    rows = read_catalogue(tmp_path / "catalogue.csv")
    expected = filter_rows(read_catalogue(written / "catalogue.csv"), no_parallelogram=True)
    assert 0 < len(rows) == len(expected) and all("Pa" not in r["family"] for r in rows)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["catalogue.csv", "mechanisms"]
