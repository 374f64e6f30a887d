"""Catalogue CSV files (SPEC §4): round trip, refusals, and the columns a synthesis writes."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest

from gapoc.catalogue.csv_io import (REQUIRED_FIELDS, catalogue_text, read_catalogue,
                                    write_catalogue)
from gapoc.errors import GapocError
from gapoc.synth.output import write_outputs
from gapoc.synth.output import OUTPUT_FIELDS as CSV_FIELDS
from gapoc.synth.ranking import rank_result

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

#: SPEC §4, "At least:" — copied from the specification, not from the code
SPEC_COLUMNS = ("id, target, structure, n_branches, branch_structures, branch_poc, assembly, "
                "platform_poc, type, dof, over_constraints, derived, actuation, "
                "coupling_degree, verified, mechanism_file").split(", ")

FIELDS = ("id", "structure", "type", "dof", "verified", "note", "empty")
ROWS = [
    {"id": "3T0R-0001", "structure": "3-{-R∥R-Pa-R; 4∥1-}", "type": "3T0R", "dof": 3,
     "verified": True, "note": 'comma, "quote" and\nnewline', "empty": None},
    {"id": "3T0R-0002", "structure": "3-{-U-P-U; 5∥1, 4∥2-}", "type": "3T0R", "dof": 3,
     "verified": False, "note": "r²(∥◇(R1,R2))"},
]


def test_round_trip(tmp_path):
    path = tmp_path / "sub" / "catalogue.csv"
    write_catalogue(path, ROWS, FIELDS)
    back = read_catalogue(path)
    assert back == [
        {"id": "3T0R-0001", "structure": "3-{-R∥R-Pa-R; 4∥1-}", "type": "3T0R", "dof": "3",
         "verified": "true", "note": 'comma, "quote" and\nnewline', "empty": ""},
        {"id": "3T0R-0002", "structure": "3-{-U-P-U; 5∥1, 4∥2-}", "type": "3T0R", "dof": "3",
         "verified": "false", "note": "r²(∥◇(R1,R2))", "empty": ""},
    ]
    raw = path.read_bytes()
    assert raw.decode("utf-8").startswith(",".join(FIELDS) + "\n")
    assert b"\r" not in raw
    assert raw == catalogue_text(ROWS, FIELDS).encode("utf-8")
    assert [p.name for p in path.parent.iterdir()] == ["catalogue.csv"]   # no temporary left


def test_text_is_deterministic_and_ordered():
    assert catalogue_text(ROWS, FIELDS) == catalogue_text([dict(r) for r in ROWS], FIELDS)
    reordered = catalogue_text(ROWS[::-1], FIELDS)
    assert reordered != catalogue_text(ROWS, FIELDS)
    assert catalogue_text([], FIELDS) == ",".join(FIELDS) + "\n"


def test_rewrite_replaces_the_file(tmp_path):
    path = tmp_path / "catalogue.csv"
    write_catalogue(path, ROWS, FIELDS)
    write_catalogue(path, ROWS[:1], FIELDS)
    assert [r["id"] for r in read_catalogue(path)] == ["3T0R-0001"]


def test_refusals(tmp_path):
    with pytest.raises(GapocError, match="cannot read catalogue"):
        read_catalogue(tmp_path / "missing.csv")
    other = tmp_path / "other.csv"
    other.write_text("a,b\n1,2\n", encoding="utf-8")
    with pytest.raises(GapocError, match="missing columns: id, structure, type"):
        read_catalogue(other)


def test_required_fields_are_the_spec_columns():
    assert tuple(SPEC_COLUMNS) == REQUIRED_FIELDS
    assert set(REQUIRED_FIELDS) <= set(CSV_FIELDS)
    assert len(set(CSV_FIELDS)) == len(CSV_FIELDS)


def test_synthesised_catalogue_has_every_required_column(synthesis, tmp_path):
    result = synthesis("1T0R", max_joints=2)
    assert result.rows
    write_outputs([result], tmp_path)
    with open(tmp_path / "catalogue.csv", encoding="utf-8", newline="") as handle:
        header = next(csv.reader(handle))
    assert header == list(CSV_FIELDS)
    assert [f for f in SPEC_COLUMNS if f not in header] == []
    rows = read_catalogue(tmp_path / "catalogue.csv")
    ranked = rank_result(result)                   # the files are in catalogue order
    assert len(rows) == len(result.rows) == len(ranked.rows)
    for row, original in zip(rows, ranked.rows):
        assert row["id"] == original["id"] and row["structure"] == original["structure"]
        assert row["verified"] == "true" and row["dof"] == str(original["dof"])
        assert all(row[f] != "" for f in ("id", "target", "structure", "type", "dof",
                                          "platform_poc", "branch_poc", "mechanism_file"))


def test_the_normal_form_columns_are_written_and_read_back(synthesis, tmp_path):
    result = synthesis("1T0R", max_joints=3)
    write_outputs([result], tmp_path, page=False)
    rows = read_catalogue(tmp_path / "catalogue.csv")
    fields = ("inactive_joints", "variants", "special_cases")
    assert all(f in CSV_FIELDS for f in fields)
    assert CSV_FIELDS.index("leg_classes") + 1 == CSV_FIELDS.index("inactive_joints")
    by_structure = {r["structure"]: r for r in rank_result(result).rows}
    for row in rows:
        for f in fields:
            assert row[f] == str(by_structure[row["structure"]][f])
    assert all(any(r[f] for r in rows) for f in fields)                 # each column is used
