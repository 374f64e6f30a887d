"""The symbolic derivation (gapoc.derivation) against the exact numeric engine.

Two independent ways to the same subspaces: the sympy products with o′ = (x, y, z),
substituted at a point, and the exact rational twists, joins and meets at that point.
"""

from fractions import Fraction
from functools import lru_cache, reduce
from pathlib import Path

import pytest
import sympy

from gapoc.analysis import analyze
from gapoc.blade import blade_vectors, join, meet, vector_blade, outer_all
from gapoc.derivation import SYMBOLS, derive, format_derivation, substitute
from gapoc.errors import MechanismError
from gapoc.mechanism import Branch, Joint, Mechanism, branch_pairs, twist
from gapoc.mechanism_file import exact_json_number, load_mechanism
from gapoc.subspace import Subspace

EXAMPLES = Path(__file__).resolve().parents[2] / "shared" / "examples"
EXAMPLE_FILES = sorted(EXAMPLES.glob("*.json")) if EXAMPLES.is_dir() else []
POC_KEYS = ("dim", "rotations", "translations", "translation_span", "derived", "type", "poc")
F = Fraction


def _examples():
    if not EXAMPLE_FILES:
        return [pytest.param(None, marks=pytest.mark.skip(reason=f"{EXAMPLES} is absent"))]
    return [pytest.param(path, id=path.stem) for path in EXAMPLE_FILES]


@lru_cache(maxsize=None)
def _derived_example(path):
    mechanism = load_mechanism(path)
    return mechanism, derive(mechanism)


def _space(blade, point):
    """The exact subspace a symbolic blade represents at ``point``."""
    return Subspace.span(blade_vectors(substitute(blade, point)), 6)


def _twists(mechanism, point):
    return [[twist(p, point) for p in branch_pairs(b)] for b in mechanism.branches]


def _branch_steps(derivation, b):
    start = derivation.branch_results[b - 1] + 1 if b else 0
    return derivation.steps[start:derivation.branch_results[b] + 1]


def _shuffle_steps(derivation):
    return [s for s in derivation.steps if s.kind == "shuffle"]


def _poc(poc):
    return {k: v for k, v in poc.as_dict().items() if k in POC_KEYS}


def _check_against_engine(mechanism, derivation, point):
    """Every step of ``derivation`` agrees with the exact engine at ``point``."""
    twists = _twists(mechanism, point)
    spaces = [Subspace.span(t, 6) for t in twists]
    report = analyze(mechanism, point)["at_configuration"]
    for b, branch_twists in enumerate(twists):
        steps = _branch_steps(derivation, b)
        assert len(steps) == len(branch_twists)
        for k, step in enumerate(steps):
            numeric, kept = join(branch_twists[:k + 1])
            labels = [p.label for p in branch_pairs(mechanism.branches[b])]
            assert substitute(step.blade, point) == numeric, step.label
            assert step.label.split("∧") == [labels[i] for i in kept]
            assert step.dropped == (() if k in kept else (labels[k],))
        final = steps[-1]
        assert _space(final.blade, point) == spaces[b]
        assert _poc(final.at_reference) == {k: report["branches"][b][k] for k in POC_KEYS}
    shuffles = _shuffle_steps(derivation)
    assert len(shuffles) == len(spaces) - 1
    assert [s.join_dim for s in shuffles] == report["xi"]
    for j, step in enumerate(shuffles):
        assert _space(step.blade, point) == reduce(Subspace.meet, spaces[:j + 2]), step.label
    platform = reduce(Subspace.meet, spaces)
    assert _space(derivation.platform.blade, point) == platform
    assert _poc(derivation.platform.at_reference) == {k: report["platform"][k] for k in POC_KEYS}


# --- built mechanisms ----------------------------------------------------------

def R(name, axis, point):
    return Joint("R", name, axis=axis, point=point)


def _chain(name, *joints):
    return Mechanism(name, (Branch("chain", tuple(joints)),))


FOUR_PARALLEL_R_AND_H = _chain(
    "4R∥ + H", R("R1", (0, 0, 1), (0, 0, 0)), R("R2", (0, 0, 1), (1, 0, 0)),
    R("R3", (0, 0, 1), (0, 2, 0)), R("R4", (0, 0, 1), (3, 1, 0)),
    Joint("H", "H5", axis=(1, 1, 0), point=(0, 0, 1), pitch=F(2)))
UPS_LEG = _chain(
    "UPS", Joint("U", "U1", axes=((1, 0, 0), (0, 1, 1)), point=(1, 2, 0)),
    Joint("P", "P2", axis=(1, 1, 3)), Joint("S", "S3", point=(2, 0, 3)))
PPP_C = _chain(
    "P-P-C", Joint("P", "P1", axis=(1, 0, 0)), Joint("P", "P2", axis=(1, 1, 0)),
    Joint("C", "C3", axis=(0, 1, 2), point=(1, 1, 1)))


def _sarrus_leg(i, direction):
    return Branch(f"leg {i}", tuple(R(f"R{i}{k}", direction, p) for k, p in
                                    enumerate([(0, 0, 0), (1, 2, 0), (2, 0, 1)], 1)))


SARRUS = Mechanism("Sarrus", (_sarrus_leg(1, (1, 0, 0)), _sarrus_leg(2, (0, 1, 1))))
RIGID = Mechanism("R against P", (Branch("a", (R("R11", (0, 0, 1), (0, 0, 0)),)),
                                  Branch("b", (Joint("P", "P21", axis=(1, 0, 0)),))))


def _delta_leg(i, s, base, crank_axis, crank):
    return Branch(f"leg {i}", (
        R(f"R{i}1", s, base), R(f"R{i}2", s, (base[0] + 1, base[1] + 2, base[2] - 1)),
        Joint("Pa", f"Pa{i}3", axis=crank_axis, crank=crank),
        R(f"R{i}4", s, (base[0] - 3, base[1] + 1, base[2] + 4))))


DELTA = Mechanism("Delta", (
    _delta_leg(1, (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 0, 2)),
    _delta_leg(2, (0, 1, 0), (0, 2, 0), (1, 0, 1), (1, 3, -1)),
    _delta_leg(3, (1, 1, 0), (-2, 1, 0), (1, -1, 2), (3, 1, -1))))

BUILT = [FOUR_PARALLEL_R_AND_H, UPS_LEG, PPP_C, SARRUS, RIGID, DELTA]
POINTS = [(0, 0, 0), (F(1, 3), -2, 5), (1, 0, 0), (2, 0, 1)]


# --- tests ----------------------------------------------------------------------------

@pytest.mark.parametrize("path", _examples())
def test_example_agrees_with_exact_engine_at_its_reference_point(path):
    mechanism, derivation = _derived_example(path)
    assert derivation.reference_point == mechanism.reference_point
    _check_against_engine(mechanism, derivation, mechanism.reference_point)


@pytest.mark.parametrize("path", _examples())
def test_example_shuffle_products_are_the_engine_meet_up_to_a_scalar(path):
    mechanism, derivation = _derived_example(path)
    point = mechanism.reference_point
    blades = [join(t)[0] for t in _twists(mechanism, point)]
    expected = blades[0]
    for step, blade in zip(_shuffle_steps(derivation), blades[1:]):
        expected = meet(expected, blade)
        got = substitute(step.blade, point)
        assert set(got) == set(expected), step.label
        ratios = {got[m] / expected[m] for m in got}
        assert len(ratios) == 1, step.label


@pytest.mark.parametrize("path", _examples())
def test_example_generic_poc_is_the_engine_at_the_generic_point(path):
    mechanism, derivation = _derived_example(path)
    report = analyze(mechanism, derivation.generic_point)["at_configuration"]
    assert _poc(derivation.platform.generic) == {k: report["platform"][k] for k in POC_KEYS}
    for b, index in enumerate(derivation.branch_results):
        expected = {k: report["branches"][b][k] for k in POC_KEYS}
        assert _poc(derivation.steps[index].generic) == expected


@pytest.mark.parametrize("mechanism", BUILT, ids=[m.name for m in BUILT])
@pytest.mark.parametrize("point", POINTS, ids=str)
def test_built_mechanism_agrees_with_exact_engine(mechanism, point):
    point = tuple(F(c) for c in point)
    _check_against_engine(mechanism, derive(mechanism, point), point)


@pytest.mark.parametrize("mechanism", BUILT, ids=[m.name for m in BUILT])
def test_symbolic_blades_do_not_depend_on_the_reference_point_given(mechanism):
    first, second = derive(mechanism, (0, 0, 0)), derive(mechanism, (5, F(-1, 2), 3))
    assert [s.blade for s in first.steps] == [s.blade for s in second.steps]
    assert [s.generic for s in first.steps] == [s.generic for s in second.steps]


@pytest.mark.parametrize("mechanism", BUILT, ids=[m.name for m in BUILT])
def test_generic_reading_bounds_every_special_reading(mechanism):
    # moving o′ changes only the velocity part: dim, r and independent t never change,
    # and a special o′ can only lower the translation span
    for point in POINTS:
        for step in derive(mechanism, point).steps:
            g, a = step.generic, step.at_reference
            assert (g.dim, g.rotations, g.translations) == (a.dim, a.rotations, a.translations)
            assert a.translation_span <= g.translation_span


def test_reference_point_on_an_axis_loses_the_derived_translation_only_there():
    d = derive(_chain("R", R("R1", (0, 0, 1), (1, 2, 0))), (1, 2, 7))
    assert d.platform.generic.derived == 1 and d.platform.at_reference.derived == 0
    assert d.platform.generic.text == "[t^1(derived); r^1(∥R1)]"
    assert d.platform.at_reference.text == "[t^0; r^1(∥R1)]"


def test_dependent_factor_is_dropped_and_named():
    d = derive(FOUR_PARALLEL_R_AND_H, (0, 0, 0))
    assert [s.label for s in d.steps] == ["R1", "R1∧R2", "R1∧R2∧R3", "R1∧R2∧R3",
                                          "R1∧R2∧R3∧H5"]
    assert [s.dropped for s in d.steps] == [(), (), (), ("R4",), ()]
    assert d.steps[3].blade == d.steps[2].blade
    assert d.platform.generic.type == "2T2R"
    assert "R1∧R2∧R3∧R4 = 0: R4 dropped (dependent)" in format_derivation(d)


def test_three_parallel_r_product_does_not_depend_on_o_prime():
    # R∥R∥R = s ∧ (two translations ⊥ s): every coefficient is a constant
    d = derive(SARRUS, (0, 0, 0))
    for index in d.branch_results:
        blade = d.steps[index].blade
        assert all(expr.free_symbols == set() for expr in blade.values())
        assert d.steps[index].generic.text in ("[t^2(⊥R11); r^1(∥R11)]",
                                               "[t^2(⊥R21); r^1(∥R21)]")
    assert d.platform.generic.type == "1T0R"
    assert d.platform.generic.text == "[t^1(⊥◇(R11,R21)); r^0]"


def test_rigid_platform_is_a_scalar_blade():
    d = derive(RIGID, (0, 0, 0))
    assert set(d.platform.blade) == {0}
    assert (d.platform.generic.dim, d.platform.generic.type) == (0, "0T0R")


def test_coefficients_are_factored_polynomials_in_x_y_z():
    for step in derive(DELTA, (0, 0, 0)).steps:
        for expr in step.blade.values():
            assert expr.free_symbols <= set(SYMBOLS)
            assert sympy.Poly(expr, *SYMBOLS).domain in (sympy.ZZ, sympy.QQ)
            assert sympy.factor(expr) == expr


@pytest.mark.parametrize("mechanism", BUILT, ids=[m.name for m in BUILT])
def test_joint_vectors_are_the_engine_twists(mechanism):
    d = derive(mechanism, (0, 0, 0))
    pairs = [p for b in mechanism.branches for p in branch_pairs(b)]
    assert [j.label for j in d.joint_vectors] == [p.label for p in pairs]
    point = (F(2, 3), -1, 4)
    for vector, pair in zip(d.joint_vectors, pairs):
        blade = {1 << i: c for i, c in enumerate(vector.vector)}
        assert substitute(blade, point) == vector_blade(twist(pair, point))


def _rotate(v):
    # an exact rotation: (3/5, 4/5) about z, then (5/13, 12/13) about x
    x, y, z = (F(c) for c in v)
    x, y = F(3, 5) * x - F(4, 5) * y, F(4, 5) * x + F(3, 5) * y
    y, z = F(5, 13) * y - F(12, 13) * z, F(12, 13) * y + F(5, 13) * z
    return (x, y, z)


def _move(mechanism, shift=(F(1, 2), -3, 2)):
    def point(p):
        return tuple(a + F(b) for a, b in zip(_rotate(p), shift))

    def joint(j):
        return Joint(j.type, j.name,
                     axis=None if j.axis is None else _rotate(j.axis),
                     point=None if j.point is None else point(j.point),
                     axes=None if j.axes is None else tuple(_rotate(a) for a in j.axes),
                     pitch=j.pitch, crank=None if j.crank is None else _rotate(j.crank),
                     actuated=j.actuated)

    branches = tuple(Branch(b.name, tuple(joint(j) for j in b.joints))
                     for b in mechanism.branches)
    reference = None if mechanism.reference_point is None else point(mechanism.reference_point)
    return Mechanism(mechanism.name, branches, reference), point


@pytest.mark.parametrize("mechanism", [SARRUS, DELTA, FOUR_PARALLEL_R_AND_H, UPS_LEG],
                         ids=lambda m: m.name)
def test_readings_are_invariant_under_a_rigid_motion_of_the_frame(mechanism):
    o = (F(1, 3), 2, -1)
    moved, point = _move(mechanism)
    before, after = derive(mechanism, o), derive(moved, point(o))
    assert [s.label for s in before.steps] == [s.label for s in after.steps]
    # an S joint's pairs are the base-frame x, y, z axes: only its whole product is invariant
    has_s = any(j.type == "S" for b in mechanism.branches for j in b.joints)
    kept = [i for i, s in enumerate(before.steps) if not has_s or s.kind == "shuffle"
            or i in before.branch_results]
    for a, b in ((before.steps[i], after.steps[i]) for i in kept):
        assert _poc(a.generic) == _poc(b.generic), a.label
        assert _poc(a.at_reference) == _poc(b.at_reference), a.label


def test_text_names_every_step_and_says_it_is_instantaneous():
    d = derive(DELTA, (1, 1, 1))
    text = format_derivation(d)
    lines = text.splitlines()
    assert "instantaneous" in lines[0] and "configuration given in the file" in lines[0]
    assert "o′ = (x, y, z) symbolic" in lines[1]
    for j in d.joint_vectors:
        assert f"  {j.label} = {j.text}" in lines
    for step in d.steps:
        assert step.label in text
    assert "relative to J = M1∧" in text and "relative to J = (M1∨M2)∧" in text
    assert any(line.startswith("  (M1∨M2)∨M3 = ") for line in lines)
    assert lines[-2] == "POC of the platform at generic o′: [t^3; r^0]  3T0R"
    assert lines[-1] == "POC of the platform at o′ = (1, 1, 1): [t^3; r^0]  3T0R"


def test_chosen_reference_point_is_the_analysers():
    m = Mechanism("2R", (Branch("chain", (R("R1", (0, 0, 1), (0, 0, 0)),
                                          R("R2", (0, 0, 1), (1, 0, 0)))),))
    d = derive(m)
    report = analyze(m)
    assert d.reference_point_chosen and report["reference_point_chosen"]
    assert [exact_json_number(c) for c in d.reference_point] == report["reference_point"]
    assert "(chosen)" in format_derivation(d).splitlines()[1]


@pytest.mark.parametrize("bad", [(1, 2), ("a", 0, 0), (1, 2, float("nan")), 5])
def test_bad_reference_point_is_refused(bad):
    with pytest.raises(MechanismError, match="reference point"):
        derive(SARRUS, bad)


def test_non_mechanism_is_refused():
    with pytest.raises(MechanismError, match="Mechanism"):
        derive("R-R-R")


def test_outer_product_of_all_kept_factors_is_the_branch_blade():
    # the kept factors of the text, multiplied again numerically, give the blade
    d = derive(UPS_LEG, (0, 0, 0))
    point = (F(3), F(-1, 4), 2)
    pairs = {p.label: p for p in branch_pairs(UPS_LEG.branches[0])}
    factors = [vector_blade(twist(pairs[label], point)) for label in d.platform.label.split("∧")]
    assert substitute(d.platform.blade, point) == outer_all(factors)
    assert d.platform.generic.type == "3T3R"
