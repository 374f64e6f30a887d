"""Naming synthesised rows after the catalogue (``gapoc.synth.naming``): a row is named
when the catalogue mechanism is an instance of it — same joints, every relation and
assembly condition holding, same number of legs and platform type."""

from __future__ import annotations

import pytest

from gapoc import catalogue
from gapoc.synth.assembly import AssemblyChoice
from gapoc.synth.naming import is_instance_of, known_name
from gapoc.synth.patterns import parse_key

RPS = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")            # R-P-S, the S as a concurrent group
R_PARALLEL_P_S = parse_key("R.P.R.R.R|0.0.1.2.3||2-3-4|")   # R∥P-S
GENERAL = AssemblyChoice(((0, "general"),), ((0, "general"),))
R_NORMAL = AssemblyChoice(((0, "normal"),), ((0, "general"),))
R_PARALLEL = AssemblyChoice(((0, "parallel"),), ((0, "general"),))


def test_the_lee_shah_3_rps_is_named():
    assert known_name([RPS] * 3, R_NORMAL, "1T2R") == "3-RPS"


def test_a_family_with_fewer_conditions_contains_the_named_mechanism():
    # the catalogue's 3-RPS (R axes in one plane) satisfies a row with no assembly condition
    assert known_name([RPS] * 3, GENERAL, "1T2R") == "3-RPS"


def test_a_condition_the_named_mechanism_breaks_names_nothing():
    # the 3-RPS's R axes are not parallel, nor is its R parallel to its P
    assert known_name([RPS] * 3, R_PARALLEL, "1T2R") == ""
    assert known_name([R_PARALLEL_P_S] * 3, R_NORMAL, "1T2R") == ""


@pytest.mark.parametrize("legs, kind", [(2, "1T2R"), (3, "3T0R")])
def test_leg_count_and_platform_type_must_match(legs, kind):
    assert known_name([RPS] * legs, R_NORMAL, kind) == ""


def test_joint_order_must_match():
    s_then_p_then_r = parse_key("R.R.R.P.R|0.1.2.3.4|0-1-2||")
    assert not is_instance_of([s_then_p_then_r] * 3, GENERAL, catalogue.load_named("3-RPS"))


@pytest.mark.parametrize("name", ["3-RPS", "3-PRS", "delta"])
def test_a_named_mechanism_is_an_instance_of_the_row_that_names_it(name):
    mechanism = catalogue.load_named(name)
    assert len(mechanism.branches) == 3
    if name == "3-RPS":
        assert is_instance_of([RPS] * 3, R_NORMAL, mechanism)
    else:
        # a leg of other joints is never an instance of the R-P-S row
        assert not is_instance_of([RPS] * 3, GENERAL, mechanism)
