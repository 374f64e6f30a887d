"""Yang's counting formulas (``gapoc.rules.dof``), the actuation criterion
(``gapoc.rules.actuation``) and the coupling degree (``gapoc.rules.coupling``), tested
directly: theorems on random exact subspaces, published values, and brute force."""

from __future__ import annotations

import random
from itertools import combinations, permutations

import pytest

from gapoc.floating import FloatSubspace
from gapoc.subspace import Subspace
from gapoc.rules.actuation import (base_first_order, check_actuation, choose_actuation,
                                   locked_dof)
from gapoc.rules.coupling import coupling_degree, soc_deltas
from gapoc.rules.dof import dof, idle_motions, loop_dimensions, over_constraints, platform_space

E = [tuple(int(i == k) for k in range(6)) for i in range(6)]
T = E[3:]                     # the three translations
DELTA_LEGS = [Subspace.span(T + [(1, 0, 0, 0, 1, 2)]), Subspace.span(T + [(0, 1, 0, 3, 0, 1)]),
              Subspace.span(T + [(1, 1, 0, 0, 0, 5)])]


def _random_space(rng, dim):
    vectors = [tuple(rng.randint(-3, 3) for _ in range(6)) for _ in range(dim)]
    return Subspace.span(vectors, 6)


def _random_spaces(seed, count):
    rng = random.Random(seed)
    return [_random_space(rng, rng.randint(2, 6)) for _ in range(count)]


# --- DOF -------------------------------------------------------------------

def test_delta_numbers():
    assert loop_dimensions(DELTA_LEGS) == [5, 4]
    assert dof([4, 4, 4], DELTA_LEGS) == 3
    assert over_constraints([5, 4]) == 3
    assert platform_space(DELTA_LEGS).dim == 3
    assert idle_motions(3, platform_space(DELTA_LEGS).dim) == 0


def test_six_legs_of_full_motion_are_a_stewart_count():
    legs = [Subspace.span(E, 6)] * 6
    assert loop_dimensions(legs) == [6] * 5
    assert dof([6] * 6, legs) == 6 and over_constraints([6] * 5) == 0


def test_serial_chain_has_no_loop():
    chain = [Subspace.span([E[2], (0, 0, 1, 0, -1, 0)], 6)]
    assert loop_dimensions(chain) == []
    assert dof([2], chain) == 2 and over_constraints([]) == 0


@pytest.mark.parametrize("seed", range(12))
def test_sum_of_loop_dimensions_does_not_depend_on_the_order(seed):
    # Σ ξ_Lj = Σ dim M_i − dim ∩ M_i, whatever the order of the branches
    spaces = _random_spaces(seed, 4)
    expected = sum(s.dim for s in spaces) - platform_space(spaces).dim
    for order in permutations(range(4)):
        assert sum(loop_dimensions([spaces[i] for i in order])) == expected


@pytest.mark.parametrize("seed", range(6))
def test_platform_space_is_commutative_and_contained(seed):
    spaces = _random_spaces(100 + seed, 3)
    platform = platform_space(spaces)
    for order in permutations(range(3)):
        assert platform_space([spaces[i] for i in order]) == platform
    for space in spaces:
        assert space.meet(platform) == platform


@pytest.mark.parametrize("seed", range(6))
def test_float_and_exact_subspaces_give_the_same_numbers(seed):
    rng = random.Random(200 + seed)
    twists = [[tuple(rng.randint(-4, 4) for _ in range(6)) for _ in range(rng.randint(2, 5))]
              for _ in range(3)]
    exact = [Subspace.span(t, 6) for t in twists]
    approximate = [FloatSubspace.span(t, 6) for t in twists]
    assert loop_dimensions(exact) == loop_dimensions(approximate)
    assert platform_space(exact).dim == platform_space(approximate).dim


# --- actuation -----------------------------------------------------------

PLANAR_3R = [[(0, 0, 1, 0, 0, 0), (0, 0, 1, 0, -1, 0), (0, 0, 1, 0, -2, 0)]]


def _delta_twists():
    # three legs: a rotation axis and the three translations each (4 pairs per leg)
    return [[(1, 0, 0, 0, 1, 2)] + T, [(0, 1, 0, 3, 0, 1)] + T, [(1, 1, 0, 0, 0, 5)] + T]


def test_chosen_actuation_is_valid_and_base_first():
    twists = _delta_twists()
    chosen = choose_actuation(twists, Subspace.span)
    assert chosen is not None and len(chosen) == locked_dof(twists, Subspace.span) == 3
    assert check_actuation(twists, Subspace.span, chosen) == (True, "locking them leaves F = 0")
    order = base_first_order(twists)
    assert order[:3] == ((0, 0), (1, 0), (2, 0))


def test_every_valid_actuation_has_f_pairs():
    # the valid actuations are the bases of a matroid: all have F elements, and a set of F
    # pairs is valid exactly when locking it leaves F = 0
    twists = _delta_twists()
    mobility = locked_dof(twists, Subspace.span)
    pairs = base_first_order(twists)
    valid = [c for c in combinations(pairs, mobility)
             if check_actuation(twists, Subspace.span, c)[0]]
    assert valid
    for chosen in valid:
        assert locked_dof(twists, Subspace.span, chosen) == 0
    for a, b in combinations(valid[:12], 2):      # basis exchange
        for x in set(a) - set(b):
            rest = [p for p in a if p != x]
            assert any(locked_dof(twists, Subspace.span, rest + [y]) == 0
                       for y in set(b) - set(a))


def test_locking_never_raises_the_dof():
    twists = _delta_twists()
    before = locked_dof(twists, Subspace.span)
    for pair in base_first_order(twists):
        assert locked_dof(twists, Subspace.span, [pair]) <= before


@pytest.mark.parametrize("actuated, words", [
    ([(0, 0)], "leaves F = 2"),
    ([(0, 0), (0, 0)], "listed twice"),
])
def test_invalid_actuations_say_why(actuated, words):
    valid, reason = check_actuation(PLANAR_3R, Subspace.span, actuated)
    assert not valid and words in reason


def test_actuators_that_fight():
    # a rigid triangle of three parallel R axes locked twice over: F = 0 but 1 pair locked
    rigid = [[(0, 0, 1, 0, 0, 0)], [(0, 0, 1, 0, 0, 0)]]
    assert locked_dof(rigid, Subspace.span) == 1
    valid, reason = check_actuation(rigid, Subspace.span, [(0, 0), (1, 0)])
    assert not valid and "fight" in reason


def test_rigid_mechanism_needs_no_actuator():
    rigid = [[E[0]], [E[1]]]
    assert locked_dof(rigid, Subspace.span) == 0
    assert choose_actuation(rigid, Subspace.span) == ()


def _reference_locked_dof(branch_twists, span, locked=()):
    """Yang's DOF with pairs locked, every span and loop made afresh (no memo)."""
    spaces = [span([t for k, t in enumerate(twists) if (b, k) not in set(locked)], 6)
              for b, twists in enumerate(branch_twists)]
    freedoms = [sum(1 for k in range(len(twists)) if (b, k) not in set(locked))
                for b, twists in enumerate(branch_twists)]
    return dof(freedoms, spaces)


@pytest.mark.parametrize("seed", range(6))
def test_the_memo_of_locked_dof_changes_no_count(seed):
    # random float legs (some sharing twists, so that locking matters unevenly); every set
    # of up to three locked pairs, in one memo, against the DOF made afresh
    rng = random.Random(seed)
    shared = [tuple(rng.uniform(-1, 1) for _ in range(6)) for _ in range(3)]
    legs = [[shared[rng.randrange(3)] if rng.random() < 0.4 else
             tuple(rng.uniform(-1, 1) for _ in range(6)) for _ in range(rng.randint(2, 5))]
            for _ in range(rng.randint(2, 4))]
    pairs = base_first_order(legs)
    memo = {}
    for size in range(4):
        for locked in list(combinations(pairs, size))[:40]:
            assert locked_dof(legs, FloatSubspace.span, locked, memo) == \
                _reference_locked_dof(legs, FloatSubspace.span, locked)


# --- coupling degree ---------------------------------------------------------

def _brute_kappa(spaces, freedoms, actuated):
    best = None
    for ordering in permutations(range(len(spaces))):
        deltas = soc_deltas(spaces, freedoms, actuated, ordering)
        cost = sum(abs(d) for d in deltas)
        best = cost if best is None else min(best, cost)
    return best / 2


def test_delta_coupling_degree():
    result = coupling_degree(DELTA_LEGS, [4, 4, 4], [1, 1, 1])
    assert result["kappa"] == 1 and sum(result["delta"]) == 0
    assert result["assur_chains"] == [[0, 1, 2]]


@pytest.mark.parametrize("seed", range(8))
def test_kappa_is_the_minimum_over_every_ordering(seed):
    rng = random.Random(300 + seed)
    spaces = [Subspace.span(T + [tuple(rng.randint(-3, 3) for _ in range(3)) + (0, 0, 0)] +
                            [tuple(rng.randint(-3, 3) for _ in range(6))], 6) for _ in range(3)]
    freedoms = [s.dim for s in spaces]
    actuated = [1, 1, 1]
    result = coupling_degree(spaces, freedoms, actuated)
    assert result["kappa"] == _brute_kappa(spaces, freedoms, actuated)
    assert sum(abs(d) for d in result["delta"]) == 2 * result["kappa"]
    assert sorted(i for chain in result["assur_chains"] for i in chain) == [0, 1, 2]


def test_serial_chain_has_kappa_zero():
    result = coupling_degree([DELTA_LEGS[0]], [4], [4])
    assert result == {"kappa": 0, "ordering": [0], "delta": [], "assur_chains": []}


def test_a_sum_returning_to_zero_closes_an_assur_chain():
    # three legs of full motion, all six pairs of the first one actuated: the loop of the
    # first two legs is determined (Δ1 = 12 − 6 − 6 = 0), and so is the third leg
    # (Δ2 = 6 − 0 − 6 = 0): two Assur kinematic chains, κ = 0
    full = Subspace.span(E, 6)
    result = coupling_degree([full] * 3, [6, 6, 6], [6, 0, 0])
    assert result["delta"] == [0, 0] and result["kappa"] == 0
    assert result["assur_chains"] == [[0, 1], [2]]
