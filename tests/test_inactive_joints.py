"""Inactive joints: joints that no full-cycle motion moves.

The analyser names them (``full_cycle.inactive_joints``, a text line, the API's
``AnalysisReport.inactive_joints``); the catalogue has an ``inactive_joints``
column, the filter ``no_inactive`` and the flag ``--no-inactive``.  The
independent check: removing the named joints leaves the mechanism's motion as it
was, removing any other joint loses some of it.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gapoc
from gapoc.analysis import analyze, inactive_axes
from gapoc.catalogue.csv_io import read_catalogue
from gapoc.mechanism import Mechanism
from gapoc.synth.ranking import filter_rows, has_inactive_joints

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesis, synthesize_command  # noqa: E402,F401


def test_the_r_of_a_pppr_leg_is_inactive_in_3t0r():
    report = gapoc.analyze("3-{-P-P-P-R-}")
    assert report.platform.type == "3T0R" and report.dof == 3
    assert report.inactive_joints == ("R14", "R24", "R34")
    data = report.to_dict()["full_cycle"]
    assert data["inactive_joints"] == ["R14", "R24", "R34"] and data["inactive_joints_agree"]
    assert "inactive    R14, R24, R34: no full-cycle motion moves them" in report.text()


@pytest.mark.parametrize("text", ["3-{-P-R∥R∥R-}", "delta", "3-{-R⊥P-S-}[1⊥d]", "R∥R∥R"])
def test_mechanisms_whose_joints_all_move(text):
    report = gapoc.analyze(text)
    assert report.inactive_joints == ()
    assert "inactive    none" in report.text()


def test_a_joint_is_inactive_when_no_motion_has_its_rate():
    basis = np.linalg.qr(np.array([[1.0, 2.0, 0.0, 0.0], [0.0, 1.0, 0.0, 3.0]]).T)[0].T
    assert inactive_axes(basis) == [2]
    assert inactive_axes(np.zeros((0, 3))) == [0, 1, 2]   # a rigid structure


def _without(mechanism, labels):
    """The mechanism with the joints named ``labels`` (R joints) taken out."""
    branches = tuple(dataclasses.replace(b, joints=tuple(j for j in b.joints
                                                         if j.name not in labels))
                     for b in mechanism.branches)
    return Mechanism(mechanism.name, branches, reference_point=mechanism.reference_point)


def test_removing_the_inactive_joints_keeps_the_motion(synthesis):
    """Synthesised rows: without their inactive R joints the DOF and type stay; without
    an active joint of every leg they do not."""
    result = synthesis("1T0R", max_joints=3)
    flagged = [r for r in result.rows if r["inactive_joints"]]
    assert flagged and len(flagged) < len(result.rows)            # the test can fail
    checked = 0
    for row in flagged:
        labels = {x.strip() for x in row["inactive_joints"].split(",")}
        mechanism = result.mechanisms[row["id"]]
        names = {j.name for b in mechanism.branches for j in b.joints}
        if not labels <= names:
            continue                     # a part of a compound joint (C11r): not removable
        reduced = analyze(_without(mechanism, labels), at_configuration=False)
        assert (reduced["platform"]["type"], reduced["dof"]) == (row["type"], row["dof"])
        active = {b.joints[0].name for b in mechanism.branches} - labels
        if active and len(active) == len(mechanism.branches):
            cut = analyze(_without(mechanism, active), at_configuration=False)
            assert (cut["platform"]["type"], cut["dof"]) != (row["type"], row["dof"])
        checked += 1
    assert checked >= 3


def test_the_filter_and_the_command_line_flag(synthesis, cli_env, tmp_path):
    rows = synthesis("1T0R", max_joints=3).rows
    kept = filter_rows(rows, no_inactive=True)
    assert 0 < len(kept) < len(rows)
    assert kept == [r for r in rows if not r["inactive_joints"]]
    assert all(has_inactive_joints(r) for r in rows if r not in kept)
    done = subprocess.run(synthesize_command() + ["--target", "1T0R", "--max-joints", "3",
                                                  "--jobs", "1", "--no-inactive", "--no-page",
                                                  "--out", str(tmp_path)],
                          env=cli_env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    written = read_catalogue(tmp_path / "catalogue.csv")
    assert sorted(r["structure"] for r in written) == sorted(r["structure"] for r in kept)
    assert all(r["inactive_joints"] == "" for r in written)
    assert "rows with inactive joints" in done.stdout              # the summary line


def test_the_api_filter_writes_the_same_rows(synth_cache, tmp_path):
    catalogue = gapoc.synthesize("1T0R", max_joints=3, jobs=1)
    flagged = {row.id for row in catalogue.rows if row.inactive_joints}
    assert flagged
    catalogue.write(tmp_path, filters={"no_inactive": True}, page=False)
    written = {r["id"] for r in read_catalogue(tmp_path / "catalogue.csv")}
    assert written == {row.id for row in catalogue.rows} - flagged
