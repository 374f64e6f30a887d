"""The analyser (gapoc.analysis.analyze) on published tables, special poses and frame changes.

Every answer must come from invariants: the same under a rigid motion of
the base frame, the type the same for any reference point, and a special
pose (a stretched chain, a symmetric home pose) must not decide the
full-cycle answer.
"""

from __future__ import annotations

import copy
import random
from fractions import Fraction

import pytest

from gapoc.analysis import analyze, choose_reference_point, report_problems
from gapoc.exact import cross, dot, is_zero, rational, sub
from gapoc.mechanism import branch_pairs
from gapoc.mechanism_file import exact_json_number, parse_mechanism

#: answers that must not change under a rigid motion of the base frame
FRAME_FREE_KEYS = ("dof", "xi", "over_constraints", "idle_motions", "platform", "branches",
                   "at_configuration", "actuation", "coupling")
#: the numbers of a POC that do not depend on the reference point
REFERENCE_FREE = ("dim", "rotations", "translations", "type")

FRAMES = [((Fraction(1, 3), Fraction(-2, 5), Fraction(3, 7)), (Fraction(5, 2), -7, 11)),
          ((2, 1, -3), (0, Fraction(1, 9), -4))]


def run(data, reference_point=None):
    return analyze(parse_mechanism(data), reference_point)


_FILE_REPORTS: dict = {}


@pytest.fixture
def file_report(load_example):
    """``name -> analyze(example)``, computed once per file (reports are not mutated)."""
    def report(name):
        if name not in _FILE_REPORTS:
            _FILE_REPORTS[name] = run(load_example(name))
        return _FILE_REPORTS[name]
    return report


def _check_consistency(report):
    """Laws every report obeys, whatever the mechanism."""
    xi = report["xi"]
    platform = report["platform"]
    assert report["over_constraints"] == sum(6 - x for x in xi)
    assert report["dof"] == sum(b["dof"] for b in report["branches"]) - sum(xi)   # Yang
    assert report["idle_motions"] == report["dof"] - platform["dim"]
    assert platform["dim"] == platform["translations"] + platform["rotations"]
    assert platform["type"] == f"{platform['translations']}T{platform['rotations']}R"
    assert platform["derived"] == platform["translation_span"] - platform["translations"]
    for branch in report["branches"]:
        assert branch["redundant"] == branch["dof"] - branch["dim"] >= 0
        assert branch["dim"] >= platform["dim"]
    at = report["at_configuration"]
    assert at["idle_motions"] == at["dof"] - at["platform"]["dim"]
    assert report["full_cycle"]["poses_agree"]
    assert report_problems(report) == []
    assert report["full_cycle"]["first_order_dof"] == report["dof"]
    assert report["full_cycle"]["constraint_singular"] is False


# -- the example files ------------------------------------------------------------------


def test_example_table(load_example, file_report, example_table, example_name):
    report = file_report(example_name)
    expected = example_table[example_name]
    assert report["dof"] == expected["dof"]
    assert report["xi"] == expected["xi"]
    assert report["platform"]["type"] == expected["type"]
    assert report["platform"]["derived"] == expected["derived"]
    assert report["reference_point_chosen"] is False
    _check_consistency(report)
    info = report["full_cycle"]
    assert info["moved"]
    if len(load_example(example_name)["branches"]) > 1:
        assert info["clear"] and info["mobility_cross_check"]
        assert info["closure_residual"] < 1e-10


def test_example_answers_do_not_depend_on_the_frame(load_example, file_report, rigid_motion,
                                                    example_name):
    data = load_example(example_name)
    report = file_report(example_name)
    for w, shift in FRAMES:
        moved = run(rigid_motion(data, w, shift))
        for key in FRAME_FREE_KEYS:
            assert moved[key] == report[key], key


def test_example_type_does_not_depend_on_the_reference_point(load_example, file_report,
                                                             example_name):
    data = load_example(example_name)
    report = file_report(example_name)
    for o in ((0, 0, 0), ("1/3", "-2/7", 5), (100, -3, "7/2")):
        other = run(data, tuple(map(rational, o)))
        assert (other["dof"], other["xi"], other["over_constraints"]) == \
            (report["dof"], report["xi"], report["over_constraints"])
        for key in REFERENCE_FREE:
            assert other["platform"][key] == report["platform"][key]
            assert other["at_configuration"]["platform"][key] == \
                report["at_configuration"]["platform"][key]
        for mine, theirs in zip(other["branches"], report["branches"]):
            assert [mine[k] for k in REFERENCE_FREE] == [theirs[k] for k in REFERENCE_FREE]


def test_dof_does_not_depend_on_the_branch_order(load_example, file_report,
                                                parallel_example_name):
    """Yang: F = Σf − Σξ is the same whichever branch closes which loop."""
    data = load_example(parallel_example_name)
    report = file_report(parallel_example_name)
    data["branches"].reverse()
    reordered = run(data)
    assert reordered["dof"] == report["dof"]
    assert sum(reordered["xi"]) == sum(report["xi"])
    assert reordered["over_constraints"] == report["over_constraints"]
    assert reordered["idle_motions"] == report["idle_motions"]
    numbers = ("dim", "rotations", "translations", "translation_span", "derived", "type")
    assert [reordered["platform"][k] for k in numbers] == [report["platform"][k] for k in numbers]


def test_example_without_reference_point_chooses_a_generic_one(load_example, example_table,
                                                              example_name):
    data = load_example(example_name)
    del data["reference_point"]
    report = run(data)
    assert report["reference_point_chosen"] is True
    mechanism = parse_mechanism(data)
    o = choose_reference_point(mechanism)
    assert report["reference_point"] == [exact_json_number(x) for x in o]
    for branch in mechanism.branches:
        for pair in branch_pairs(branch):
            if pair.point is not None:
                assert not is_zero(cross(sub(o, pair.point), pair.direction))
    expected = example_table[example_name]
    assert (report["dof"], report["platform"]["type"]) == (expected["dof"], expected["type"])


def test_spherical_3rcc_read_at_its_centre_has_no_derived_translation(load_example,
                                                                     file_report):
    data = load_example("3-RCC-spherical.json")
    centre = tuple(map(rational, data["branches"][0]["joints"][0]["point"]))
    report = run(data, centre)
    assert report["platform"]["type"] == "0T3R"
    assert report["platform"]["derived"] == 0
    assert report["platform"]["poc"] == "[t^0; r^3]"
    assert file_report("3-RCC-spherical.json")["platform"]["derived"] == 2   # o′ off the centre


# -- SPEC §1 reference table on instances built here -------------------------------------


def _rng_vector(rng, low=-5, high=5, nonzero=True):
    while True:
        v = [rng.randint(low, high) for _ in range(3)]
        if not nonzero or any(v):
            return v


def R(axis, point, **extra):
    return {"type": "R", "axis": list(axis), "point": list(point), **extra}


def P(axis, **extra):
    return {"type": "P", "axis": list(axis), **extra}


def S(point):
    return {"type": "S", "point": list(point)}


def U(a, b, point):
    return {"type": "U", "axes": [list(a), list(b)], "point": list(point)}


def Pa(axis, crank, **extra):
    return {"type": "Pa", "axis": list(axis), "crank": list(crank), **extra}


def _perpendicular(rng, u):
    """A random nonzero integer vector ⊥ u."""
    while True:
        v = cross(u, _rng_vector(rng))
        if not is_zero(v):
            return [int(x) for x in v]


def serial_parallel_r(count, seed):
    rng = random.Random(seed)
    u = _rng_vector(rng)
    return [[R(u, _rng_vector(rng, nonzero=False)) for _ in range(count)]]


def sarrus(seed):
    rng = random.Random(seed)
    u, v = _rng_vector(rng), _rng_vector(rng)
    return [[R(u, _rng_vector(rng, nonzero=False)) for _ in range(3)],
            [R(v, _rng_vector(rng, nonzero=False)) for _ in range(3)]]


def spherical_3rcc(seed):
    rng = random.Random(seed)
    centre = _rng_vector(rng, nonzero=False)
    return [[R(_rng_vector(rng), centre), {"type": "C", "axis": _rng_vector(rng), "point": centre},
             {"type": "C", "axis": _rng_vector(rng), "point": centre}] for _ in range(3)]


def rps(seed):
    """3-RPS: R axes parallel to the plane z = 0, each P ⊥ its R."""
    rng = random.Random(seed)
    legs = []
    for _ in range(3):
        axis = [rng.randint(-5, 5), rng.randint(1, 5), 0]
        legs.append([R(axis, [rng.randint(-5, 5), rng.randint(-5, 5), 0]),
                     P(_perpendicular(rng, axis)), S(_rng_vector(rng, nonzero=False))])
    return legs


def tsai_upu(seed):
    """3-UPU translational: each leg U(a, b) − P − U(b, a), R1 ∥ R5 and R2 ∥ R4."""
    rng = random.Random(seed)
    legs = []
    for _ in range(3):
        a = _rng_vector(rng)
        b = _perpendicular(rng, a) if rng.random() < 0.5 else _rng_vector(rng)
        while is_zero(cross(a, b)):
            b = _rng_vector(rng)
        legs.append([U(a, b, _rng_vector(rng, nonzero=False)), P(_rng_vector(rng)),
                     U(b, a, _rng_vector(rng, nonzero=False))])
    return legs


def delta(seed):
    """Delta: 3 × {R∥R−Pa−R}, Pa pivots ⊥ R, the R directions not all parallel."""
    rng = random.Random(seed)
    legs = []
    for _ in range(3):
        u = [rng.randint(-5, 5), rng.randint(1, 5), 0]
        n = _perpendicular(rng, u)
        crank = _perpendicular(rng, n)
        legs.append([R(u, _rng_vector(rng, nonzero=False)), R(u, _rng_vector(rng, nonzero=False)),
                     Pa(n, crank), R(u, _rng_vector(rng, nonzero=False))])
    return legs


def ups6(seed):
    rng = random.Random(seed)
    legs = []
    for _ in range(6):
        a = _rng_vector(rng)
        b = _perpendicular(rng, a)
        legs.append([U(a, b, _rng_vector(rng, nonzero=False)), P(_rng_vector(rng)),
                     S(_rng_vector(rng, nonzero=False))])
    return legs


# (name, branches, dof, xi, type, extra platform checks)
SPEC_TABLE = [
    ("serial R∥R∥R", serial_parallel_r(3, 1), 3, [], "2T1R",
     {"poc": "[t^2(⊥R1); r^1(∥R1)]", "dim": 3}),
    ("serial R∥R", serial_parallel_r(2, 2), 2, [], "1T1R",
     {"translation_span": 2, "derived": 1}),
    ("Sarrus", sarrus(3), 1, [5], "1T0R", {"poc": "[t^1(⊥◇(R11,R21)); r^0]"}),
    ("3-RCC concurrent", spherical_3rcc(4), 3, [6, 6], "0T3R", {}),
    ("3-RPS", rps(5), 3, [6, 6], "1T2R", {"derived": 2}),
    ("Tsai 3-UPU", tsai_upu(6), 3, [6, 6], "3T0R", {"poc": "[t^3; r^0]"}),
    ("Delta", delta(7), 3, [5, 4], "3T0R", {"poc": "[t^3; r^0]"}),
    ("6-UPS", ups6(8), 6, [6] * 5, "3T3R", {"poc": "[t^3; r^3]"}),
]


@pytest.mark.parametrize("case", SPEC_TABLE, ids=[c[0] for c in SPEC_TABLE])
def test_spec_reference_table(build, case):
    name, branches, dof, xi, motion, extra = case
    report = run(build(branches, reference_point=(Fraction(-7, 3), 4, Fraction(19, 2))))
    assert report["dof"] == dof
    assert report["xi"] == xi
    assert report["platform"]["type"] == motion
    for key, value in extra.items():
        assert report["platform"][key] == value, key
    _check_consistency(report)


# -- exact values at the given pose ------------------------------------------------------


def test_at_configuration_is_exact_where_floats_would_round(build):
    """Parallel axes 10⁻¹² off one plane: exactly not coplanar, so dim 3 at the pose."""
    tiny = Fraction(1, 10**12)
    report = run(build([[R((0, 0, 1), (0, 0, 0)), R((0, 0, 1), (1, 0, 0)),
                         R((0, 0, 1), (2, str(tiny), 0))]], reference_point=(5, 1, 2)))
    assert report["at_configuration"]["platform"]["dim"] == 3
    assert report["at_configuration"]["platform"]["poc"] == "[t^2(⊥R1); r^1(∥R1)]"


def test_at_configuration_reads_the_example_pose(file_report):
    """3-RPS example: at its pose the one translation is exactly along P22 = (0, 0, 1)."""
    at = file_report("3-RPS.json")["at_configuration"]
    assert at["dof"] == 3 and at["xi"] == [6, 6]
    assert at["platform"]["poc"] == "[t^1(∥P22) ∪ t^2(derived); r^2]"


# -- special poses must not decide --------------------------------------------------------


def test_stretched_planar_3r_is_2t1r_full_cycle(build):
    data = build([[R((0, 0, 1), (0, 0, 0)), R((0, 0, 1), (1, 0, 0)), R((0, 0, 1), (3, 0, 0))]],
                 reference_point=(5, 0, 0))
    report = run(data)
    at = report["at_configuration"]
    assert at["platform"]["dim"] == 2 and at["platform"]["type"] == "1T1R"
    assert at["dof"] == 3 and at["idle_motions"] == 1
    assert report["platform"]["dim"] == 3 and report["platform"]["type"] == "2T1R"
    assert report["platform"]["poc"] == "[t^2(⊥R1); r^1(∥R1)]"
    assert report["dof"] == 3 and report["idle_motions"] == 0


def symmetric_3rps():
    """A 3-RPS at a mirror-symmetric home pose: base pivots on a circle of radius 5,
    R axes tangent to it, S centres on a circle of radius 5/2 at height 4, P ⊥ R."""
    legs = []
    for x, y in ((5, 0), (-3, 4), (-3, -4)):
        s = (Fraction(x, 2), Fraction(y, 2), 4)
        legs.append([R((-y, x, 0), (x, y, 0)), P(sub(s, (x, y, 0))), S(s)])
    return [[{k: ([str(rational(c)) for c in v] if isinstance(v, (list, tuple)) else v)
              for k, v in joint.items()} for joint in leg] for leg in legs]


def test_symmetric_3rps_fixture_is_symmetric():
    legs = symmetric_3rps()
    mirror = lambda v: (rational(v[0]), -rational(v[1]), rational(v[2]))
    centres = {tuple(map(rational, leg[2]["point"])) for leg in legs}
    assert {mirror(c) for c in centres} == centres
    for leg in legs:
        r, p, s = leg
        axis, point = tuple(map(rational, r["axis"])), tuple(map(rational, r["point"]))
        assert dot(axis, point) == 0 and dot(point, point) == 25 and axis[2] == 0   # tangent
        assert dot(axis, tuple(map(rational, p["axis"]))) == 0                       # P ⊥ R


def test_symmetric_home_pose_does_not_decide(build, rigid_motion):
    data = build(symmetric_3rps(), reference_point=(0, 0, 4))
    report = run(data)
    # at the symmetric pose the parasitic translations vanish at the centre …
    at = report["at_configuration"]["platform"]
    assert at["type"] == "1T2R" and at["derived"] == 0
    # … but full cycle they are there
    assert report["platform"]["type"] == "1T2R"
    assert report["platform"]["derived"] == 2
    assert report["dof"] == 3 and report["xi"] == [6, 6]
    _check_consistency(report)
    moved = run(rigid_motion(data, (1, 2, 3), (4, 5, 6)))
    for key in FRAME_FREE_KEYS:
        assert moved[key] == report[key], key


# -- degenerate and rigid structures ------------------------------------------------------


def test_four_parallel_r_report_their_lost_freedom(build, rigid_motion):
    """A 4th parallel R adds nothing to the output: F = Σf = 4, dim 3, one self-motion."""
    data = build(serial_parallel_r(4, 9), reference_point=(1, 2, 3))
    report = run(data)
    assert report["dof"] == 4
    assert report["platform"]["dim"] == 3 and report["platform"]["type"] == "2T1R"
    assert report["idle_motions"] == 1
    assert report["branches"][0]["redundant"] == 1
    assert len(report["actuation"]["joints"]) == 4 and report["actuation"]["valid"]
    _check_consistency(report)
    moved = run(rigid_motion(data, (3, 0, 1), (1, 1, 1)))
    for key in FRAME_FREE_KEYS:
        assert moved[key] == report[key], key


def test_three_coplanar_p_span_a_plane(build):
    report = run(build([[P((1, 0, 0)), P((0, 1, 0)), P((2, -3, 0))]]))
    assert report["dof"] == 3 and report["idle_motions"] == 1
    assert report["platform"]["dim"] == 2 and report["platform"]["type"] == "2T0R"
    assert report["platform"]["poc"] == "[t^2(∥◇(P1,P2)); r^0]"
    assert report["branches"][0]["redundant"] == 1


def test_degenerate_branch_in_a_parallel_mechanism_gives_an_idle_motion(build):
    """Sarrus with a 4th parallel R in one leg: the platform still 1T0R, one idle motion."""
    legs = sarrus(3)
    rng = random.Random(33)
    legs[0].append(R(legs[0][0]["axis"], _rng_vector(rng, nonzero=False)))
    report = run(build(legs, reference_point=(1, 2, 3)))
    assert report["platform"]["type"] == "1T0R" and report["platform"]["dim"] == 1
    assert report["dof"] == 2 and report["idle_motions"] == 1
    assert [b["redundant"] for b in report["branches"]] == [1, 0]


def bar(a, b):
    return [R((0, 0, 1), a), R((0, 0, 1), b)]


def test_planar_truss_is_rigid(build):
    """A platform held by three R∥R bars whose lines do not meet in one point."""
    report = run(build([bar((0, 0, 0), (1, 3, 0)), bar((5, 0, 0), (4, 3, 0)),
                        bar((2, -1, 0), (2, 4, 0))], reference_point=(2, 3, 0)))
    assert report["dof"] == 0
    assert report["platform"]["dim"] == 0 and report["platform"]["type"] == "0T0R"
    assert report["idle_motions"] == 0
    assert report["actuation"]["joints"] == []
    _check_consistency(report)


def test_shaky_truss_reports_no_platform_motion(build):
    """Regression: three bars whose lines meet in one point are rigid but move to first order.

    The analyser finds no finite motion and reports dof 0; the platform and the
    actuation must then say the same (no motion, nothing to actuate).
    """
    report = run(build([bar((0, 0, 0), (1, "3/2", 0)), bar((4, 0, 0), (3, "3/2", 0)),
                        bar((2, -2, 0), (2, 1, 0))], reference_point=(2, 2, 0)))
    assert report["at_configuration"]["dof"] == 1          # first-order mobility at the pose
    assert report["dof"] == 0
    assert report["platform"]["dim"] == 0
    assert report["idle_motions"] == 0
    assert report["actuation"]["joints"] == []


def test_four_bar_linkage_moves(build):
    report = run(build([bar((0, 0, 0), (1, 3, 0)), bar((5, 0, 0), (4, 3, 0))],
                       reference_point=(2, 3, 0)))
    assert report["dof"] == 1 and report["xi"] == [3]
    assert report["over_constraints"] == 3
    assert report["platform"]["type"] == "0T1R"
    _check_consistency(report)


# -- actuation and coupling degree --------------------------------------------------------


def _actuate(data, joint_index, branches=None):
    data = copy.deepcopy(data)
    for k, branch in enumerate(data["branches"]):
        if branches is None or k in branches:
            branch["joints"][joint_index]["actuated"] = True
    return data


@pytest.mark.parametrize("name, joint, kappa, delta", [
    ("delta-RRPaR.json", 0, 1, [1, -1]),
    ("3-UPU-translational.json", 1, 2, None),
    ("3-RPS.json", 1, 2, None),
    ("6-UPS.json", 1, 4, None),
])
def test_valid_actuation_and_coupling_degree(load_example, name, joint, kappa, delta):
    report = run(_actuate(load_example(name), joint))
    assert report["actuation"]["valid"] and report["actuation"]["source"] == "file"
    assert len(report["actuation"]["joints"]) == report["dof"]
    coupling = report["coupling"]
    assert coupling["kappa"] == kappa
    assert sum(coupling["delta"]) == 0
    assert sum(abs(d) for d in coupling["delta"]) == 2 * kappa
    if delta is not None:
        assert coupling["delta"] == delta
    assert sorted(coupling["ordering"]) == sorted(b["name"] for b in report["branches"])


def test_delta_parallelograms_are_not_a_valid_actuation(load_example):
    report = run(_actuate(load_example("delta-RRPaR.json"), 2))
    assert report["actuation"]["joints"] == ["Pa13", "Pa23", "Pa33"]
    assert report["actuation"]["valid"] is False
    assert report["coupling"] is None


def test_too_few_actuators_are_not_valid(load_example):
    report = run(_actuate(load_example("3-RPS.json"), 1, branches={0, 1}))
    assert report["actuation"]["valid"] is False
    assert "F = 1" in report["actuation"]["reason"]


def test_chosen_actuation_is_valid_for_every_example(file_report, example_name):
    report = file_report(example_name)
    actuation = report["actuation"]
    assert actuation["source"].startswith("chosen") and actuation["valid"]
    assert len(actuation["joints"]) == report["dof"]


# -- float-written files -----------------------------------------------------------------


def test_float_written_near_relation_is_read_as_the_nearby_exact_chain(build):
    """Three parallel axes written from floats, one off by 1e-13: read as R∥R∥R, and said so."""
    import math
    off = math.pi * 1e-13                     # as a float computation leaves it: 16 digits
    report = run(build([[R((0, 0, 1), (0, 0, 0)), R((0.0, off, 1.0), (math.sqrt(2), 0.3, 0.0)),
                         R((0, 0, 1), (2.3, math.sqrt(0.5), 0))]], reference_point=(5, 1, 2)))
    tolerance = report["tolerance"]
    assert tolerance["float_written_numbers"] > 0 and not tolerance["exact_reading_agrees"]
    assert tolerance["reading"].startswith("within tolerance")
    assert tolerance["exact"]["platform"]["type"] == "2T3R" or \
        tolerance["exact"]["platform"]["dim"] == 3
    assert report["at_configuration"]["platform"]["type"] == "2T1R"
    assert report["platform"]["type"] == "2T1R"          # the full cycle reads the same chain
    assert any("tolerance" in note for note in tolerance["relations"])


def test_exact_rationals_agreeing_with_the_tolerance_say_so(build):
    report = run(build([[R((0, 0, 1), (0, 0, 0)), R((0, 0, 1), (1, 0, 0))]],
                       reference_point=(3, 1, 0)))
    assert report["tolerance"]["exact_reading_agrees"] is True
    assert report["tolerance"]["reading"] == "exact"
