"""An outside test suite: parallel robots of a public database (parroblib).

Each case of ``tests/data/parroblib/pm_cases.csv`` is built by our own
construction (:mod:`parroblib_cases`) and analysed; the expected type is the
list the database files it in (2T0R, 2T1R, 3T0R, 3T1R, 3T2R, 3T3R).  Where the
database's notion of "valid" differs from the motion the mechanism has, the
case is listed in ``tests/data/parroblib/exceptions.csv`` with the motion
gapoc must report and the reason, and the reason is checked where it can be:

* ``orientation held``: the database's check holds the platform orientation
  fixed, so a design whose platform has an extra rotation no actuator drives
  is still listed (P8 platform couplings, all parallel; G9 and G10 base
  couplings, all legs in one orientation);
* ``shared rotation axis``: every leg has a joint axis parallel to the
  platform's extra rotation, so the platform turns about it (3T0R list, 3T1R
  motion);
* ``constraint singular``: the type agrees, but first-order counting
  overstates it (3T2R/5 at every pose, finite 3T0R/3);
* ``not built``: the construction does not reproduce the case (P7 couplings
  need the toolbox's inverse kinematics; no closed pose found from the
  seeded starts);
* ``not reproduced``: our construction gives another type and no database
  semantics explains it (the free angles marked ``a`` are random here, the
  database's optimised values are not in the extract); the recorded type
  pins gapoc's answer;
* ``unclear``: the two generic poses disagree or a rank decision is not
  clear-cut; the test holds gapoc to saying so.

The default run takes a sample of every list type; ``-m slow`` runs them all.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from parroblib_cases import DATA, AssemblyError, build_case, case_key, read_cases, read_legs  # noqa: E402

from gapoc.analysis import analyze, report_problems  # noqa: E402
from gapoc.report import format_report  # noqa: E402

LEGS = read_legs()
CASES = {case_key(c): c for c in read_cases()}
LIST_TYPES = ("2T0R", "2T1R", "3T0R", "3T1R", "3T2R", "3T3R")


def _exceptions():
    with (DATA / "exceptions.csv").open(encoding="utf-8") as handle:
        rows = [line for line in handle if not line.startswith("#")]
    return {row["case"]: row for row in csv.DictReader(rows, delimiter=";")}


EXCEPTIONS = _exceptions()

#: a sample of every list type and every kind of exception, for the default run
SAMPLE = [
    "P2PP1G1P1:-", "P3RRR1G1P1:-", "P3PRRRR8G1P2:oo", "P3RRPRR12V1G2P2:-",
    "P3RRPRR5G3P2:a", "P3PRRRR2G2P3:-", "P3RRRRR2G1P1:-", "P3PRRRR4V1G1P8:a",
    "P4RRRRR1G1P1:-", "P4PRRRR7G2P8:o", "P5RRRRR5V1G1P8:-", "P6RRRPRR6V2G1P2:a",
]


def expected(key):
    """``(type, dof, constraint_singular, reason)`` gapoc must report for a case."""
    case = CASES[key]
    row = EXCEPTIONS.get(key)
    default_dof = int(case.type[0]) + int(case.type[2])
    if row is None:
        return case.type, default_dof, False, ""
    return row["type"], int(row["dof"]) if row["dof"] else None, \
        row["reason"] == "constraint singular", row["reason"]


def _check(key):
    motion, dof, singular, reason = expected(key)
    case = CASES[key]
    if reason == "not built":
        with pytest.raises(AssemblyError):
            build_case(case, LEGS)
        return
    mechanism = build_case(case, LEGS).mechanism
    report = analyze(mechanism, at_configuration=False)
    assert report_problems(report) == []
    info = report["full_cycle"]
    if reason == "unclear":
        # the answer is not trusted, and the report must say so
        assert not (info["poses_agree"] and info.get("clear", True)), key
        return
    assert info["poses_agree"], key
    assert report["platform"]["type"] == motion, (key, reason)
    assert report["dof"] == dof, key
    assert info["constraint_singular"] is singular, key
    if singular:
        assert info["first_order_dof"] == 5 and report["dof"] == 3
        assert not report["actuation"]["valid"]
    if reason == "orientation held":
        assert case.platform == 8 or case.base in (9, 10), key
        assert report["platform"]["translations"] == int(case.type[0])
        assert report["platform"]["rotations"] > int(case.type[2])
    if reason == "shared rotation axis":
        _check_shared_axis(mechanism, report)


def _check_shared_axis(mechanism, report):
    """The platform's one rotation is parallel to an R axis of every leg."""
    poc = report["platform"]["poc"]
    assert "r^1(∥" in poc, poc
    label = poc.split("r^1(∥")[1].rstrip(")]")
    named = [j for b in mechanism.branches for j in b.joints if j.name == label]
    assert named, label
    axis = [float(x) for x in named[0].axis]
    for branch in mechanism.branches:
        assert any(j.type == "R" and _parallel(axis, [float(x) for x in j.axis])
                   for j in branch.joints), branch.name


def _parallel(a, b):
    cross = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    norm = (sum(x * x for x in a) * sum(x * x for x in b)) ** 0.5
    return sum(x * x for x in cross) ** 0.5 < 1e-8 * norm


def test_extract_is_vendored_with_every_list_type():
    assert (DATA / "pm_cases.csv").is_file() and (DATA / "legs.csv").is_file()
    assert {c.type for c in CASES.values()} == set(LIST_TYPES)
    assert {CASES[k].type for k in SAMPLE} == set(LIST_TYPES)


def test_every_exception_names_a_case_and_a_known_reason():
    reasons = {"orientation held", "shared rotation axis", "constraint singular", "not built",
               "not reproduced", "unclear"}
    for key, row in EXCEPTIONS.items():
        assert key in CASES, key
        assert row["reason"] in reasons, (key, row["reason"])
        assert row["note"].strip(), key


def test_sample_covers_every_reason():
    assert {expected(k)[3] for k in SAMPLE} >= {"", "orientation held", "shared rotation axis",
                                                "constraint singular"}


@pytest.mark.parametrize("key", SAMPLE)
def test_sample_case(key):
    _check(key)


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(CASES))
def test_every_case(key):
    _check(key)


def test_constraint_singular_design_is_reported_in_words():
    mechanism = build_case(CASES["P3PRRRR2G2P3:-"], LEGS).mechanism
    report = analyze(mechanism)
    text = format_report(report)
    assert "CONSTRAINT SINGULAR" in text and "first-order mobility 5" in text
    assert "finite mobility 3" in text
    assert report["platform"]["type"] == "3T0R"
    assert report_problems(report) == []


def test_float_built_pose_says_how_its_relations_were_judged():
    """The built pose holds its relations to rounding: read within the tolerance, said so."""
    mechanism = build_case(CASES["P3RRPRR12V1G2P2:-"], LEGS).mechanism
    report = analyze(mechanism)
    tolerance = report["tolerance"]
    assert tolerance["float_written_numbers"] > 0
    assert report["at_configuration"]["platform"]["type"] == report["platform"]["type"]
    if not tolerance["exact_reading_agrees"]:
        assert tolerance["reading"].startswith("within tolerance")
        assert tolerance["relations"] and tolerance["exact"]["platform"] != \
            report["at_configuration"]["platform"]
        assert "tolerance" in format_report(report)
