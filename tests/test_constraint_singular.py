"""Classic hard cases: where counting, POC theory and finite motion part ways.

Each case states what the counting formula and Yang's POC theory say and what
finite motion says; the tests hold gapoc to the finite motion and to a report
that says where the two differ.

* **Bennett 4R.**  Grübler–Kutzbach: 6(4 − 4 − 1) + 4 = −2; Yang's symbolic
  union of two skew RR branches gives ξ = 6 and F = −2 as well.  Finite
  motion: mobile with DOF 1 (the Bennett condition a/sin α = b/sin β).  The
  closure Jacobian has rank 3 at every pose, first-order and finite DOF 1.
* **Line-symmetric Bricard 6R.**  Counting: 6(6 − 6 − 1) + 6 = 0, rigid.
  Finite motion: DOF 1, the half-turn symmetry is kept along the motion.  A
  generic 6R loop (the symmetry broken) is rigid.
* **Tsai 3-UPU at a constraint singularity** (all inner U axes vertical, so
  the legs' constraint couples lie in one plane).  POC theory reads the
  translational assembly (a1 ∥ a2, b1 ∥ b2 in each leg): 3T0R, ξ = [6, 6].
  At the given pose the first-order mobility is 4 (3T1R).  Finite motion
  from there has DOF 3 in two operation modes that meet at this pose: the
  translational 3T0R mode and a rotational 0T3R mode; the report names both.
* **Constraint singular along the whole motion** (the parroblib designs of
  ``test_parroblib.py``): first-order 3T2R/5 at every pose, finite 3T0R/3.
* **A shaky 3-RPRR** (``data/constraint_singular/shaky-rprr.json`` and random
  draws of its kind): R1 ⊥ d through one common point, P ∥ d, R3 ∥ R4 =
  R1 × d.  Each leg's orientations ``{R : (R e)·r1 = 0}`` (``e = r1 × d``)
  are tangent at the identity to the rotations ⊥ d, but their second-order
  terms differ: first order 1T2R/3 at every pose of the motion, finite
  1T0R/1 (the P slide the platform along d).  At that persistent
  singularity plain Newton jumps far along the slide; the walk and the
  local dimension's samples must not take such jumps.
"""

from __future__ import annotations

import math
import random
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from gapoc.analysis import analyze, report_problems
from gapoc.mechanism import Branch, Joint, Mechanism, branch_pairs
from gapoc.mechanism_file import load_mechanism, parse_mechanism
from gapoc.motion import FARTHEST, float_pose, move_parallel, pose_twists
from gapoc.report import format_report


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    return m


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    m = np.eye(4)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def _tx(a):
    m = np.eye(4)
    m[0, 3] = a
    return m


def _dh_axes(thetas, lengths, twists):
    """Axes (direction, point) of a closed DH loop ``Π Rz(θ) Tx(a) Rx(α)`` and its closure error."""
    frame, axes = np.eye(4), []
    for theta, a, alpha in zip(thetas, lengths, twists):
        axes.append((frame[:3, 2].copy(), frame[:3, 3].copy()))
        frame = frame @ _rz(theta) @ _tx(a) @ _rx(alpha)
    return axes, float(np.linalg.norm(frame - np.eye(4)))


def _r(name, axis, point):
    return Joint("R", name, axis=tuple(Fraction(float(x)) for x in axis),
                 point=tuple(Fraction(float(x)) for x in point))


def bennett(alpha=0.6, beta=1.1, a=1.0, theta1=0.7):
    """A Bennett 4R loop at a closed pose: base link between axes 4 and 1, coupler between 2 and 3."""
    b = a * math.sin(beta) / math.sin(alpha)
    theta2 = 2 * math.atan(math.sin((beta + alpha) / 2) / math.sin((beta - alpha) / 2)
                           / math.tan(theta1 / 2))
    axes, error = _dh_axes([theta1, theta2, -theta1, -theta2], [a, b, a, b],
                           [alpha, beta, alpha, beta])
    assert error < 1e-12           # the fixture checks itself: the loop is closed
    (s1, p1), (s2, p2), (s3, p3), (s4, p4) = axes
    return Mechanism("Bennett", (Branch("a", (_r("R1", s1, p1), _r("R2", s2, p2))),
                                 Branch("b", (_r("R4", s4, p4), _r("R3", s3, p3)))))


def _half_turn(line_dir, line_point, vector, is_point):
    u = np.asarray(line_dir, float) / np.linalg.norm(line_dir)
    v = np.asarray(vector, float) - (np.asarray(line_point, float) if is_point else 0)
    turned = 2 * np.dot(v, u) * u - v
    return turned + (np.asarray(line_point, float) if is_point else 0)


def bricard(symmetric=True, seed=3):
    """A line-symmetric Bricard 6R: axes 4, 5, 6 are the half-turn images of 1, 2, 3.

    The loop base −R1− l1 −R2− l2 −R3− platform −R4− l4 −R5− l5 −R6− base is
    closed by construction (the links are the bodies between consecutive
    axes); the half-turn maps the base link onto the platform.  With
    ``symmetric=False`` axis 5 is moved off the symmetry.
    """
    rng = np.random.default_rng(seed)
    first = [(rng.normal(size=3), rng.normal(size=3)) for _ in range(3)]
    line = (np.array([0.3, -0.2, 1.0]), np.array([0.1, 0.4, -0.3]))
    images = [(_half_turn(*line, s, False), _half_turn(*line, p, True)) for s, p in first]
    if not symmetric:
        images[1] = (images[1][0] + np.array([0.3, -0.1, 0.2]), images[1][1])
    legs = (Branch("a", tuple(_r(f"R{k + 1}", s, p) for k, (s, p) in enumerate(first))),
            Branch("b", tuple(_r(f"R{6 - k}", s, p) for k, (s, p) in
                              reversed(list(enumerate(images))))))
    return Mechanism("Bricard", legs)


def tsai_at_constraint_singularity():
    """Tsai 3-UPU, translational assembly, all inner U axes vertical (exact numbers)."""
    centres = [(4, 0, 0), (-2, 3, 0), (-2, -3, 0)]
    outer = [(0, 1, 0), (-3, -2, 0), (3, -2, 0)]
    tops = [(2, 0, 3), (-1, 2, 3), (-1, -2, 3)]
    legs = []
    for c, a, top in zip(centres, outer, tops):
        legs.append({"joints": [
            {"type": "U", "axes": [list(a), [0, 0, 1]], "point": list(c)},
            {"type": "P", "axis": [t - s for t, s in zip(top, c)]},
            {"type": "U", "axes": [[0, 0, 1], list(a)], "point": list(top)}]})
    return parse_mechanism({"format": "gapoc.mechanism/1", "name": "Tsai 3-UPU singular",
                            "reference_point": [0, "1/3", 3], "branches": legs})


@pytest.fixture(scope="module")
def bennett_report():
    return analyze(bennett())


def test_bennett_moves_with_one_dof_though_counting_gives_minus_two(bennett_report):
    report = bennett_report
    grubler = 6 * (4 - 4 - 1) + 4
    assert grubler == -2
    assert report["dof"] == 1
    assert report["full_cycle"]["first_order_dof"] == 1
    assert report["full_cycle"]["constraint_singular"] is False
    assert report["xi"] == [3]                 # the four axes span a 3-system at every pose
    assert report["platform"]["dim"] == 1 and report["platform"]["rotations"] == 1
    assert report["full_cycle"]["moved"] and report["full_cycle"]["poses_agree"]
    assert report["full_cycle"]["local_dimension"]["method"] == "sampled"
    assert report_problems(report) == []


def test_bennett_is_read_as_the_nearby_exact_linkage(bennett_report):
    """Its float-built file closes to rounding only: the report says how it was read."""
    tolerance = bennett_report["tolerance"]
    assert tolerance["float_written_numbers"] > 0
    assert bennett_report["at_configuration"]["dof"] == 1
    if not tolerance["exact_reading_agrees"]:
        assert tolerance["reading"].startswith("within tolerance")
        assert tolerance["exact"]["dof"] == 0      # exactly, the float-built loop is rigid
        assert "tolerance" in format_report(bennett_report)


def test_bennett_with_one_axis_moved_is_rigid():
    """Axis 3 shifted by 0.05: the link lengths break a/sin α = b/sin β, the 4R is rigid.

    Any four lines form a closed 4R loop at that pose (the links are the
    bodies between consecutive axes); only the Bennett proportions move.
    """
    mechanism = bennett()
    (r4, r3) = mechanism.branches[1].joints
    shifted = Joint("R", "R3", axis=r3.axis,
                    point=tuple(x + Fraction(1, 20) * k for x, k in zip(r3.point, (1, -1, 1))))
    report = analyze(Mechanism("broken Bennett", (mechanism.branches[0],
                                                  Branch("b", (r4, shifted)))),
                     at_configuration=False)
    assert report["dof"] == 0 and report["platform"]["dim"] == 0
    assert report["xi"] == [4]


def test_line_symmetric_bricard_moves_with_one_dof():
    report = analyze(bricard(), at_configuration=False)
    assert 6 * (6 - 6 - 1) + 6 == 0            # counting: rigid
    assert report["dof"] == 1
    assert report["full_cycle"]["first_order_dof"] == 1
    assert not report["full_cycle"]["constraint_singular"]
    assert report["platform"]["dim"] == 1
    assert report_problems(report) == []


def test_generic_6r_loop_is_rigid():
    report = analyze(bricard(symmetric=False), at_configuration=False)
    assert report["dof"] == 0 and report["platform"]["dim"] == 0


def test_tsai_3upu_at_a_constraint_singularity_names_both_modes():
    report = analyze(tsai_at_constraint_singularity())
    at = report["at_configuration"]
    assert at["dof"] == 4 and at["platform"]["type"] == "3T1R"     # first order at the pose
    assert report["dof"] == 3
    modes = {(m["type"], m["dof"]) for m in report["full_cycle"]["modes"]}
    assert modes == {("3T0R", 3), ("0T3R", 3)}
    text = format_report(report)
    assert "first-order mobility 4 exceeds the finite DOF 3" in text
    assert "OPERATION MODES" in text and "3T0R" in text and "0T3R" in text
    assert report_problems(report) == []


def test_an_unclear_full_cycle_is_printed():
    """The text report says when the full cycle's reading was not clear-cut (the JSON has
    ``full_cycle.clear``); a clear one says nothing more."""
    import gapoc

    report = gapoc.analyze("delta").to_dict()
    assert report["full_cycle"]["clear"] is True
    assert "UNCLEAR" not in format_report(report)
    unclear = dict(report, full_cycle=dict(report["full_cycle"], clear=False))
    assert "UNCLEAR: a rank or the local dimension was not clear-cut" in format_report(unclear)


SHAKY_RPRR = Path(__file__).resolve().parent / "data" / "constraint_singular" / "shaky-rprr.json"


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def shaky_rprr(seed):
    """A random exact 3-RPRR of the file's kind: R1 ⊥ d through o, P ∥ d, R3 ∥ R4 = R1 × d."""
    rng = random.Random(seed)

    def draw():
        return [rng.randint(-30, 30) for _ in range(3)]

    d, o = draw(), draw()
    legs = []
    for _ in range(3):
        r1 = _cross(d, draw())
        r3 = _cross(r1, d)
        legs.append({"joints": [
            {"type": "R", "axis": list(r1), "point": o}, {"type": "P", "axis": d},
            {"type": "R", "axis": list(r3), "point": draw()},
            {"type": "R", "axis": list(r3), "point": draw()}]})
    return parse_mechanism({"format": "gapoc.mechanism/1", "name": f"shaky 3-RPRR {seed}",
                            "branches": legs})


def _assert_translates_along_the_slide(report):
    assert report["at_configuration"]["dof"] == 3
    assert report["at_configuration"]["platform"]["type"] == "1T2R"
    assert report["full_cycle"]["first_order_dof"] == 3
    assert report["full_cycle"]["constraint_singular"] is True
    assert report["dof"] == 1 and report["platform"]["type"] == "1T0R"
    assert report["platform"]["dim"] == 1
    assert report["full_cycle"]["local_dimension"]["clear"] is True
    assert report_problems(report) == []


def test_shaky_rprr_file_translates_along_its_slides_only():
    _assert_translates_along_the_slide(analyze(load_mechanism(SHAKY_RPRR)))


@pytest.mark.parametrize("seed", [1, 2, 3, 8, 15])
def test_shaky_rprr_draw_translates_along_its_slides_only(seed):
    """Draws 1 and 8 read 0T1R/1, UNCLEAR, before the pose was brought onto the variety
    by deflated Newton before its count (their walk poses stalled with residuals of
    1e-13 to 1e-12 and two singular values near 1e-8 that vanish on the variety, so
    the first-order count read 1 and the samples 2).  Draws 2 and 15 read 1T0R/1 and
    1T1R/2, UNCLEAR, until a sampled share that grows as the scale shrinks (a
    projection stopped off the variety) was no longer counted as a direction."""
    _assert_translates_along_the_slide(analyze(shaky_rprr(seed)))


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 4, 5, 7, 9, 10, 11, 12, 13, 14, 16, 17, 18, 19, 20])
def test_more_shaky_rprr_draws_translate_along_their_slides_only(seed):
    _assert_translates_along_the_slide(analyze(shaky_rprr(seed)))


def test_shaky_rprr_draw_6_reads_right_and_says_when_it_is_not_clear_cut():
    """Known limit: at draw 6's second walk pose, once deflated onto the variety, the
    samples can lose the real direction; whether they do turns on the last bits of the
    LAPACK underneath (they did with the numpy of 2026-12-15; with numpy 2.4.6 and
    OpenBLAS 0.3.31 they do not, and the reading is clear).  Either way the answer is the
    true 1T0R with DOF 1, and the report says UNCLEAR exactly when it is not clear-cut."""
    from gapoc.report import format_report

    report = analyze(shaky_rprr(6))
    assert (report["platform"]["type"], report["dof"]) == ("1T0R", 1)
    assert report_problems(report) == []
    clear = report["full_cycle"]["clear"]
    assert isinstance(clear, bool)
    assert ("UNCLEAR" in format_report(report)) is (not clear)


def test_walk_of_the_shaky_rprr_stays_near_home_and_does_not_rotate():
    """Each step's Newton correction lands within FARTHEST steps of its start."""
    mechanism = load_mechanism(SHAKY_RPRR)
    pairs = [branch_pairs(b) for b in mechanism.branches]
    reference = (Fraction(1, 3), Fraction(2, 7), Fraction(-1, 5))
    home = float_pose(pairs, reference, 40.0)
    pose, moved = move_parallel(home, steps=4, step_size=0.35)
    assert moved
    angles = np.concatenate(pose.angles)
    assert np.linalg.norm(angles) <= 4 * FARTHEST * 0.35
    rotation = pose_twists(pose)[0][2][0]
    assert np.linalg.norm(rotation - np.eye(3)) < 1e-5
