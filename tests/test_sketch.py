"""Sketches: every joint drawn and named, deterministic small SVG, common centres found
exactly and unchanged by a rigid motion of the frame, ``gapoc analyze --plot``."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest

from gapoc import catalogue
from gapoc.errors import GapocError
from gapoc.exact import add, cross, dot
from gapoc.mechanism import Mechanism
from gapoc.notation import build_mechanism
from gapoc.sketch import VIEW, common_centres, project, sketch_svg, write_sketch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

SVG = "{http://www.w3.org/2000/svg}"
NAMES = catalogue.names()


def _texts(svg):
    return [t.text or "" for t in ET.fromstring(svg).iter(SVG + "text")]


@pytest.mark.parametrize("name", NAMES)
def test_every_joint_is_drawn_and_named(name):
    mechanism = catalogue.load_named(name)
    svg = sketch_svg(mechanism, title=name)
    root = ET.fromstring(svg)                              # well-formed XML
    drawn = [e for e in root.iter() if e.tag in (SVG + "path", SVG + "circle", SVG + "ellipse")]
    joints = [j for b in mechanism.branches for j in b.joints]
    assert len(drawn) > len(joints)
    labels = " ".join(_texts(svg))
    for joint in joints:
        assert joint.name in labels, joint.name
    assert name in _texts(svg)
    assert len(svg) < 20_000
    assert sketch_svg(mechanism, title=name) == svg


@pytest.mark.parametrize("text", ["2-{-C⊥Pa-}", "3-{-Pa-Pa-Pa-}", "2-{-R∥R∥C-}[1∥d]",
                                  "R-H-P", "3-{-P-S-}[2,3,4@o]"])
def test_notation_mechanisms_give_well_formed_svg(text):
    svg = sketch_svg(build_mechanism(text))
    root = ET.fromstring(svg)
    assert root.tag == SVG + "svg" and len(list(root.iter())) > 10


def test_every_synthesised_sketch_is_well_formed(synthesis):
    """Regression: matplotlib writes some patch collections as <defs>/<use> inside
    anonymous groups; the size trimming once dropped their closing tags."""
    result = synthesis("1T0R", max_joints=3)
    assert len(result.rows) > 20              # one row per kinematic chain
    for row in result.rows:
        root = ET.fromstring(sketch_svg(result.mechanisms[row["id"]]))
        assert len(list(root.iter())) > 10, row["structure"]


def _red_labels(svg):
    root = ET.fromstring(svg)
    rules = " ".join(e.text or "" for e in root.iter(SVG + "style"))
    red = {m.group(1) for m in re.finditer(r"\.(t\d+)\{[^}]*fill:#c0392b", rules)}
    return {t.text.split()[0] for t in root.iter(SVG + "text") if t.get("class") in red}


def test_actuated_joints_are_red_and_only_they():
    mechanism = catalogue.load_named("delta")
    actuated = {j.name for b in mechanism.branches for j in b.joints if j.actuated}
    assert actuated and _red_labels(sketch_svg(mechanism)) == actuated


def test_a_row_actuation_marks_compound_joints():
    mechanism = build_mechanism("3-{-C-P-U-}")
    assert _red_labels(sketch_svg(mechanism)) == set()
    assert _red_labels(sketch_svg(mechanism, actuated=["C11p", "P22", "U33a"])) == \
        {"C11", "P22", "U33"}


def test_the_view_is_orthonormal_and_parallel_axes_project_parallel():
    u, v = VIEW
    assert abs(sum(a * a for a in u) - 1) < 1e-12 and abs(sum(a * a for a in v) - 1) < 1e-12
    assert abs(sum(a * b for a, b in zip(u, v))) < 1e-12
    for axis in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (2, -3, 5)):
        a, b = project(axis), project(tuple(-7 * x for x in axis))
        assert abs(a[0] * b[1] - a[1] * b[0]) < 1e-9      # parallel on screen
        assert abs(b[0] + 7 * a[0]) < 1e-9
        assert (a[0] ** 2 + a[1] ** 2) > 0.1               # no frame axis is seen end-on


def _moved(mechanism: Mechanism) -> Mechanism:
    """The mechanism after an exact rigid motion (a rational rotation and a shift)."""
    c, s = Fraction(3, 5), Fraction(4, 5)
    about_z = ((c, -s, 0), (s, c, 0), (0, 0, 1))
    c, s = Fraction(5, 13), Fraction(12, 13)
    about_x = ((1, 0, 0), (0, c, -s), (0, s, c))
    rows = tuple(tuple(sum(about_z[i][k] * about_x[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))

    def turn(v):
        return None if v is None else tuple(sum(r[k] * v[k] for k in range(3)) for r in rows)

    def place(p):
        return None if p is None else add(turn(p), (Fraction(7), Fraction(-2), Fraction(1, 3)))

    branches = tuple(replace(b, joints=tuple(
        replace(j, axis=turn(j.axis), point=place(j.point), crank=turn(j.crank),
                axes=None if j.axes is None else tuple(turn(a) for a in j.axes))
        for j in b.joints)) for b in mechanism.branches)
    return replace(mechanism, branches=branches)


@pytest.mark.parametrize("name", ["spherical-3-RRR", "3-RCC-spherical", "delta", "3-UPU",
                                  "tricept"])
def test_common_centres_do_not_depend_on_the_frame(name):
    mechanism = catalogue.load_named(name)
    assert [c.members for c in common_centres(mechanism)] == \
        [c.members for c in common_centres(_moved(mechanism))]


def test_common_centres_are_the_stated_ones():
    (sphere,) = common_centres(catalogue.load_named("spherical-3-RRR"))
    assert sphere.members == ("R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33")
    mechanism = catalogue.load_named("spherical-3-RRR")
    for branch in mechanism.branches:                       # the centre is on every axis
        for joint in branch.joints:
            offset = tuple(a - b for a, b in zip(sphere.point, joint.point))
            assert not any(cross(offset, joint.axis))
    (centre,) = common_centres(build_mechanism("3-{-P-S-}[2,3,4@o]"))
    assert centre.members == ("S12", "S22", "S32")
    assert common_centres(build_mechanism("3-{-P-S-}")) == []
    assert common_centres(catalogue.load_named("3-UPU")) == []   # a U alone is no relation


def test_two_intersecting_axes_are_a_centre_and_two_skew_ones_are_not():
    meeting = build_mechanism("R-R-P; concurrent(1,2)")
    (centre,) = common_centres(meeting)
    first, second = meeting.branches[0].joints[:2]
    assert set(centre.members) == {first.name, second.name}
    general = build_mechanism("R-R-P")
    a, b = general.branches[0].joints[:2]
    gap = tuple(x - y for x, y in zip(a.point, b.point))
    assert dot(gap, cross(a.axis, b.axis)) != 0             # skew, so no centre
    assert common_centres(general) == []


def test_the_centre_is_marked_on_the_drawing():
    svg = sketch_svg(build_mechanism("3-{-P-S-}[2,3,4@o]"))
    texts = _texts(svg)
    assert sum("⊕o1" in t for t in texts) == 4             # three joints and the legend


def test_write_sketch_refuses_an_unwritable_path(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    with pytest.raises(GapocError, match="cannot write sketch"):
        write_sketch(catalogue.load_named("delta"), blocker / "sketch.svg")
    write_sketch(catalogue.load_named("delta"), tmp_path / "delta.svg")
    assert (tmp_path / "delta.svg").read_text(encoding="utf-8").startswith("<svg")


def _analyze(*args):
    return subprocess.run([sys.executable, "-m", "gapoc", "analyze", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def test_analyze_plot_writes_the_sketch(tmp_path):
    out = tmp_path / "tsai.svg"
    done = _analyze("3-{-U-P-U-; 1∥5, 2∥4}", "--plot", out)
    assert done.returncode == 0, done.stderr
    assert "platform" in done.stdout                          # the report is still printed
    assert "U11" in " ".join(_texts(out.read_text(encoding="utf-8")))


def test_analyze_plot_errors_are_one_line(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    done = _analyze("delta", "--plot", blocker / "x.svg")
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert done.stderr.startswith("error: ") and "Traceback" not in done.stderr
    done = _analyze("no-such-mechanism", "--plot", tmp_path / "y.svg")
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert not (tmp_path / "y.svg").exists()
