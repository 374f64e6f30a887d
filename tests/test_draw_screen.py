"""The bare-draw screen of mixed assemblies (:mod:`gapoc.synth.draw_screen`).

Checked against the engine on built generic instances: the draw's ranks give
the engine's DOF and platform dimension on the instance itself; on a fresh
draw of the same assembly whose legs keep their ranks, DOF and dimension are
never below the generic instance's (a special draw only moves more); and
every assembly the screen refuses really has too little motion, on random
leg sets and options of the vocabulary.
"""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

from gapoc.notation import parse_structure
from gapoc.generic_builder import draw_instance
from gapoc.synth.assembly import build_mixed_mechanism
from gapoc.synth.branches import instance_seed
from gapoc.synth.draw_screen import draw_ranks, mobility_short_of
from gapoc.synth.library import build_library
from gapoc.synth.mixed import mixed_assembly_options, mixed_structure_value
from gapoc.synth.patterns import parse_key
from gapoc.synth.search import mechanism_numbers

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401


def _leg_sets(records, a, b, count, seed):
    keys = sorted(k for k, r in records.items() if r.dim and not r.degenerate and r.persistent
                  and r.translations >= a and r.rotations >= b and not r.conditional)
    rng = random.Random(seed)
    return [tuple(rng.sample(keys, 3)) for _ in range(count)]


def _assemblies(target, count, seed):
    """Random (patterns, numbers, option, generic instance) of the mixed vocabulary."""
    a, b = int(target[0]), int(target[2])
    records = build_library(3, jobs=1).records
    for keys in _leg_sets(records, a, b, count, seed):
        patterns = [parse_key(k) for k in keys]
        numbers = [records[k].numbers for k in keys]
        options = mixed_assembly_options(patterns, prismatic=a < 3)
        for option in random.Random(seed).sample(options, min(5, len(options))):
            mechanism = build_mixed_mechanism(patterns, instance_seed("+".join(keys), 3),
                                              numbers, assembly=option)
            if mechanism is not None:
                yield patterns, numbers, option, mechanism


@pytest.mark.parametrize("target", ["2T1R", "1T2R", "0T3R"])
def test_draw_ranks_give_the_engines_numbers_on_the_instance(target, synth_cache):
    checked = 0
    for _, numbers, _, mechanism in _assemblies(target, 8, seed=3):
        ranks, closure, freedoms = draw_ranks(mechanism)
        engine = mechanism_numbers(mechanism)
        assert ranks == [n[0] for n in numbers]
        assert freedoms - closure == engine["dof"]
        assert sum(ranks) - closure == engine["dim"]
        checked += 1
    assert checked >= 10


@pytest.mark.parametrize("target", ["2T1R", "1T2R", "0T3R"])
def test_a_draw_never_moves_less_than_a_generic_instance(target, synth_cache):
    compared = refused = 0
    a, b = int(target[0]), int(target[2])
    for patterns, numbers, option, mechanism in _assemblies(target, 12, seed=11):
        structure = mixed_structure_value(patterns, option)
        engine = mechanism_numbers(mechanism)
        for seed in range(3):
            draw = draw_instance(structure, seed)
            if draw is None:
                continue
            ranks, closure, freedoms = draw_ranks(draw)
            if ranks != [n[0] for n in numbers]:
                continue
            assert freedoms - closure >= engine["dof"], (structure, seed)
            assert sum(ranks) - closure >= engine["dim"], (structure, seed)
            compared += 1
            if mobility_short_of(structure, seed, [n[0] for n in numbers], a + b):
                assert engine["dof"] < a + b or engine["dim"] < a + b, (structure, seed)
                refused += 1
    assert compared >= 20 and refused >= 1


def test_a_leg_short_of_its_rank_proves_nothing():
    rigid = parse_structure("3-{-R-R-R-}")
    assert mobility_short_of(rigid, 1, [3, 3, 3], 3)
    assert not mobility_short_of(rigid, 1, [4, 3, 3], 3)   # the draw's leg 1 has rank 3


def test_a_draw_that_cannot_be_made_proves_nothing():
    # three mutually ⊥ directions and a fourth ⊥ all three: no direction is left
    impossible = parse_structure("R-R-R-R; 1⊥2, 1⊥3, 2⊥3, 4⊥1, 4⊥2, 4⊥3")
    assert draw_instance(impossible) is None
    assert not mobility_short_of(impossible, 0, [4], 1)


#: two named directions whose relations fix the Pa pivots (⊥ d and ⊥ the R2 ∥ d2: ∥ d × d2)
TWO_NAMES = "3-{-Pa⊥R-R-P-; 4∥2}[2∥d2, 1⊥d, 2@o]"


def test_a_draw_on_another_component_proves_nothing():
    """With d ∥ d2 (a relation nobody stated) the pivots are free in a plane and the
    loops close with rank 10: DOF 2, where a generic instance (d ∦ d2, the pivots
    parallel) has DOF 3, a 2T1R.  Such a raw draw would refuse a good assembly; the
    screen's draws are clean (no unstated relation), so it refuses nothing here (every
    draw shows the forced parallel pivots, which one draw cannot tell from an accident:
    none is clean), and a clean draw would never move less."""
    from gapoc.generic_builder import build_mechanism

    structure = parse_structure(TWO_NAMES)
    engine = mechanism_numbers(build_mechanism(structure, seed=1))
    assert (engine["dof"], engine["dim"]) == (3, 3)
    raw = [draw_ranks(m) for m in (draw_instance(structure, s, clean=False) for s in range(8))
           if m is not None]
    assert any(ranks == [4, 4, 4] and freedoms - closure == 2
               for ranks, closure, freedoms in raw)            # the trap the check avoids
    for seed in range(8):
        draw = draw_instance(structure, seed)
        if draw is not None:
            ranks, closure, freedoms = draw_ranks(draw)
            assert freedoms - closure >= 3 and sum(ranks) - closure >= 3
        assert not mobility_short_of(structure, seed, [4, 4, 4], 3)


@pytest.mark.slow
def test_the_pruned_search_keeps_the_option_of_two_names():
    """The symmetric search of the key with and without its screens accepts the same
    options (before the clean draw, the pruned one lost ``[2∥d2, 1⊥d, 2@o]`` and kept a
    stronger option in its place)."""
    from gapoc.synth.assembly import structure_value
    from gapoc.synth.branches import branch_record
    from gapoc.synth.search import AssemblyTask, evaluate_assemblies

    key = "Pa.R.R.P|0.1.2.1|0-1||"
    task = AssemblyTask(key, 2, 1, 3, False, branch_record(key).numbers)
    pruned = evaluate_assemblies(task)[1]
    assert pruned == evaluate_assemblies(task._replace(prune=False))[1]
    assert TWO_NAMES in [str(structure_value(parse_key(key), 3, o)) for o in pruned]


@pytest.mark.parametrize("target", ["2T1R", "0T3R"])
def test_the_screen_checks_cleanness_only_where_the_ranks_refuse(target, synth_cache):
    """``mobility_short_of`` makes the genericity check only when the draw's ranks would
    refuse (:func:`gapoc.generic_builder.clean_draw_shows`): its verdict is the verdict of
    the clean bare draw ``draw_instance`` read in full, refusals and passes both seen."""
    from gapoc.synth.mixed import mixed_structure_value as structure_of

    verdicts, dimension = set(), int(target[0]) + int(target[2])
    for patterns, numbers, option, _ in _assemblies(target, 8, seed=5):
        structure = structure_of(patterns, option)
        dims = [n[0] for n in numbers]
        for seed in range(3):
            draw, expected = draw_instance(structure, seed), False
            if draw is not None:
                ranks, closure, freedoms = draw_ranks(draw)
                expected = ranks == dims and (freedoms - closure < dimension
                                              or sum(ranks) - closure < dimension)
            assert mobility_short_of(structure, seed, dims, dimension) == expected
            verdicts.add(expected)
    assert verdicts == {True, False}
