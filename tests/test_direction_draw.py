"""The direction draw's shortcut against the plain loop it stands for.

``_fitting_vector`` skips the tests of the remaining tries when every vector of
the span fails (:func:`_doomed`); it must give the same vector and leave the
random stream where the plain loop (draw, test, up to ``LOCAL_TRIES`` times)
leaves it, and ``_doomed`` must be true exactly when no vector of the span fits.
``_fits`` tests pairs of drawn directions through normals kept in a
:class:`Drawn`; it must agree with the plain test on every pair (below).
"""

import itertools
import random

import pytest

from gapoc.direction_draw import (DIRECTION_BOUND, LOCAL_TRIES, Drawn, _doomed, _fits,
                                  _fitting_vector, _nonzero_coefficients, cross, normal_basis,
                                  random_vector)

AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -1, 0), (0, 1, 1), (1, 1, 1), (2, 1, 0)]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _plain_fits(key, vector, drawn, neighbours, virtual):
    """The accidental-relation test written out on a dict of drawn directions."""
    if key in virtual:
        return True
    others = [(k, v) for k, v in drawn.items() if k not in virtual and k != key]
    for k, v in others:
        if not any(cross(vector, v)):
            return False
        if _dot(vector, v) == 0 and k not in neighbours[key] and key not in neighbours[k]:
            return False
    for (k1, v1), (k2, v2) in itertools.combinations(others, 2):
        if _dot(vector, cross(v1, v2)) == 0 and \
                not (neighbours[key] & neighbours[k1] & neighbours[k2]):
            return False
    return True


def _plain(key, basis, drawn, neighbours, virtual, rng):
    candidate = None
    for _ in range(LOCAL_TRIES):
        candidate = random_vector(basis, rng, DIRECTION_BOUND)
        if _plain_fits(key, candidate, drawn, neighbours, virtual):
            break
    return candidate


def _cases(count):
    rng = random.Random(7)
    for _ in range(count):
        drawn = {k: rng.choice(AXES) for k in rng.sample("abcd", rng.randint(1, 4))}
        neighbours = {k: set() for k in (*drawn, "x")}
        for k in drawn:
            if rng.random() < 0.4:
                neighbours["x"].add(k)
                neighbours[k].add("x")
        rows = [drawn[k] for k in neighbours["x"]]
        basis = normal_basis(rows)
        if basis:
            yield basis, drawn, neighbours


@pytest.mark.parametrize("case", list(itertools.islice(_cases(400), 300)))
def test_the_shortcut_draws_what_the_loop_draws(case):
    basis, drawn, neighbours = case
    for seed in range(3):
        fast, slow = random.Random(seed), random.Random(seed)
        assert _fitting_vector("x", basis, Drawn.of(drawn, neighbours), fast) == \
            _plain("x", basis, drawn, neighbours, (), slow)
        assert fast.random() == slow.random()          # the stream is where the loop leaves it


def test_doomed_exactly_when_nothing_in_the_span_fits():
    doomed = 0
    for basis, drawn, neighbours in _cases(400):
        spans = [tuple(sum(c * b[i] for c, b in zip(cs, basis)) for i in range(3))
                 for cs in itertools.product(range(-3, 4), repeat=len(basis))]
        fits = any(_plain_fits("x", v, drawn, neighbours, ()) for v in spans if any(v))
        assert _doomed("x", basis, Drawn.of(drawn, neighbours)) == (not fits)
        doomed += not fits
    assert doomed > 20            # the cases reach the shortcut


def test_the_coefficients_are_the_draws_of_randint():
    for count in (1, 2, 3):                      # choice of the range draws what randint draws
        fast, slow = random.Random(count), random.Random(count)
        for _ in range(500):
            expected = None
            while not expected or not any(expected):
                expected = [slow.randint(-DIRECTION_BOUND, DIRECTION_BOUND) for _ in range(count)]
            assert _nonzero_coefficients(count, fast, DIRECTION_BOUND) == expected


def test_fits_agrees_with_the_plain_test():
    rng = random.Random(11)
    refused = 0
    for _ in range(600):
        keys = rng.sample("abcdefg", rng.randint(1, 7))
        drawn = {k: rng.choice(AXES + [(rng.randint(-3, 3), rng.randint(-3, 3), 1)])
                 for k in keys}
        neighbours = {k: set() for k in (*keys, "x")}
        for k1, k2 in itertools.combinations((*keys, "x"), 2):
            if rng.random() < 0.3:
                neighbours[k1].add(k2)
                neighbours[k2].add(k1)
        virtual = {k for k in keys if rng.random() < 0.15}
        state = Drawn.of(drawn, neighbours, virtual)
        for _ in range(5):
            vector = random_vector(normal_basis([]), rng, 3)
            expected = _plain_fits("x", vector, drawn, neighbours, virtual)
            assert _fits("x", vector, state) == expected
            refused += not expected
    assert refused > 100           # the cases reach every kind of refusal


def test_a_random_vector_of_a_space_is_the_plain_combination_of_its_basis():
    """``mixed_rules._random_in`` combines the integer-scaled basis with weights drawn by
    ``choice``: the vector (and the random stream) of the Fraction basis and ``randint``."""
    from gapoc.exact import primitive
    from gapoc.subspace import Subspace
    from gapoc.synth.mixed_rules import _random_in

    def plain(space, rng):
        if space.dim == 0:
            return None
        while True:
            weights = [rng.randint(-20, 20) for _ in range(space.dim)]
            vector = tuple(sum(w * b[k] for w, b in zip(weights, space.basis)) for k in range(3))
            if any(vector):
                return primitive(vector)

    rng = random.Random(12)
    for _ in range(300):
        vectors = [tuple(rng.randint(-4, 4) for _ in range(3)) for _ in range(rng.randint(0, 3))]
        space = Subspace.span(vectors, 3)
        for space in (space, space.complement()):
            seed = rng.random()
            fast, slow = random.Random(seed), random.Random(seed)
            assert _random_in(space, fast) == plain(space, slow)
            assert fast.random() == slow.random()
