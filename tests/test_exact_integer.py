"""The integer path of the exact linear algebra against the plain Fraction one.

:func:`gapoc.exact.rref` and :class:`gapoc.subspace.Subspace` eliminate on
Python ints (:mod:`gapoc.integer_linalg`); the Gauss–Jordan elimination on
Fractions they replaced is kept as ``gapoc.exact._rref_fraction``.  Both
must give the same RREF, the same pivots, the same null-space basis and the
same subspaces, entry for entry and of the same type, on random rational
matrices: rank-deficient ones, entries of thirty digits, zero rows, wide
and tall shapes.
"""

from __future__ import annotations

import random
from fractions import Fraction
from math import gcd

import pytest

from gapoc import integer_linalg, modular_rank
from gapoc.exact import _rref_fraction, integer_rank, null_space, rank, rref
from gapoc.subspace import Subspace


def _entry(rng, big):
    if big and rng.random() < 0.5:
        return Fraction(rng.randint(-10**30, 10**30), rng.randint(1, 10**12))
    if rng.random() < 0.3:
        return rng.randint(-5, 5)
    return Fraction(rng.randint(-9, 9), rng.randint(1, 6))


def _matrix(rng, rows, cols, rank_bound=None, big=False):
    """A random rational matrix; with ``rank_bound`` a product of two factors."""
    if rank_bound is None:
        matrix = [[_entry(rng, big) for _ in range(cols)] for _ in range(rows)]
    else:
        left = [[_entry(rng, big) for _ in range(rank_bound)] for _ in range(rows)]
        right = [[_entry(rng, big) for _ in range(cols)] for _ in range(rank_bound)]
        matrix = [[sum((left[i][k] * right[k][j] for k in range(rank_bound)), Fraction(0))
                   for j in range(cols)] for i in range(rows)]
    for i in range(rows):  # zero rows and zero columns now and then
        if rng.random() < 0.15:
            matrix[i] = [0] * cols
    if cols > 1 and rng.random() < 0.2:
        dead = rng.randrange(cols)
        for row in matrix:
            row[dead] = 0
    return matrix


def _cases(count=300, seed=9):
    rng = random.Random(seed)
    cases = []
    for index in range(count):
        rows, cols = rng.randint(1, 9), rng.randint(1, 9)
        bound = None if index % 4 == 0 else rng.randint(0, min(rows, cols))
        cases.append(_matrix(rng, rows, cols, bound, big=index % 5 == 0))
    cases += [[[0, 0, 0]], [[0], [0]], [[Fraction(1, 10**40), 1]], [[3, 6], [-1, -2]],
              [[0, 0, -7, 0, 0, 1]], [[-2, 4], [0, 0], [1, -2]]]
    return cases


CASES = _cases()


def _reference_null_space(rows, ncols):
    reduced, pivots = _rref_fraction(rows, ncols)
    basis = []
    for f in (c for c in range(ncols) if c not in pivots):
        x = [Fraction(0)] * ncols
        x[f] = Fraction(1)
        for row, p in zip(reduced, pivots):
            x[p] = -row[f]
        basis.append(tuple(x))
    return tuple(basis)


@pytest.mark.parametrize("matrix", CASES)
def test_rref_is_the_fraction_rref(matrix):
    reduced, pivots = rref(matrix)
    expected_rows, expected_pivots = _rref_fraction(matrix)
    assert pivots == expected_pivots and reduced == expected_rows
    assert all(type(x) is Fraction for row in reduced for x in row)


@pytest.mark.parametrize("matrix", CASES)
def test_rank_and_null_space_are_the_fraction_ones(matrix):
    ncols = len(matrix[0])
    expected = len(_rref_fraction(matrix)[0])
    assert rank(matrix) == expected
    basis = null_space(matrix)
    assert basis == _reference_null_space(matrix, ncols)
    assert all(type(x) is Fraction for row in basis for x in row)
    scaled = [integer_linalg.integer_row(row) for row in matrix]
    assert integer_rank(scaled) == integer_linalg.rank(scaled) == expected


@pytest.mark.parametrize("matrix", CASES[::3])
def test_integer_echelon_is_primitive_and_reduced(matrix):
    rows, pivots = integer_linalg.echelon([integer_linalg.integer_row(r) for r in matrix],
                                          len(matrix[0]))
    for row, p in zip(rows, pivots):
        assert row[p] > 0 and all(x == 0 for x in row[:p])
        assert sum(1 for q in pivots if row[q]) == 1
        assert gcd(*row) == 1
    assert integer_linalg.fraction_rows(rows, pivots) == _rref_fraction(matrix)[0]


# -- Subspace against the Fraction definitions it had ----------------------------------------

def _span(vectors, n):
    """The old ``Subspace.span``: the Fraction RREF of the vectors."""
    return _rref_fraction(vectors, n)[0] if vectors else ()


def _complement(basis, n):
    if not basis:
        return tuple(tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n))
    return _span(_reference_null_space(basis, n), n)


def _meet(a, b, n):
    annihilator = _complement(a, n) + _complement(b, n)
    if not annihilator:
        return _complement((), n)
    return _span(_reference_null_space(annihilator, n), n)


def _zero_on(basis, n, indices):
    conditions = [[Fraction(int(i == j)) for j in range(n)] for i in indices]
    restricted = _meet(basis, _span(_reference_null_space(conditions, n), n), n)
    others = [i for i in range(n) if i not in indices]
    return _span([tuple(row[i] for i in others) for row in restricted], len(others))


def _space_pairs(count=80, seed=5, n=6):
    rng = random.Random(seed)
    out = []
    for index in range(count):
        shared = _matrix(rng, rng.randint(0, 3), n, big=index % 7 == 0)
        a = shared + _matrix(rng, rng.randint(1, 4), n, rng.randint(0, 3))
        b = shared + _matrix(rng, rng.randint(1, 4), n, rng.randint(0, 3))
        rng.shuffle(a)
        out.append((a, b))
    return out


PAIRS = _space_pairs()


@pytest.mark.parametrize("a, b", PAIRS)
def test_subspace_operations_are_the_fraction_ones(a, b):
    n = 6
    sa, sb = Subspace.span(a, n), Subspace.span(b, n)
    assert sa.basis == _span(a, n) and sb.basis == _span(b, n)
    assert sa.join(sb).basis == _span(_span(a, n) + _span(b, n), n)
    assert sa.complement().basis == _complement(_span(a, n), n)
    assert sa.meet(sb).basis == _meet(_span(a, n), _span(b, n), n)
    for indices in ((0, 1, 2), (3, 4, 5), (5, 1), (2,)):
        assert sa.project(indices).basis == \
            _span([tuple(row[i] for i in indices) for row in _span(a, n)], len(indices))
        assert sa.zero_on(indices).basis == _zero_on(_span(a, n), n, indices)
        assert sa.split(indices) == (sa.project(indices), sa.zero_on(indices))
    for v in b:
        assert sa.contains(v) == (len(_span(_span(a, n) + (tuple(v),), n)) == sa.dim)
        assert sa.orthogonal_to(v) == all(sum(x * y for x, y in zip(row, v)) == 0
                                          for row in _span(a, n))
    assert sa.contains_space(sb) == (sa.join(sb).dim == sa.dim)
    # the basis types and the hash are those of the Fraction basis
    assert all(type(x) is Fraction for row in sa.meet(sb).basis for x in row)
    assert hash(sa) == hash((n, _span(a, n)))
    assert Subspace(sa.basis, n) == sa


def test_a_trusted_basis_keeps_its_rref():
    basis = ((Fraction(1), Fraction(0), Fraction(1, 3)), (Fraction(0), Fraction(1), Fraction(-2)))
    space = Subspace(basis, 3)
    assert space.basis == basis and space.dim == 2
    assert Subspace.whole(3).basis == tuple(tuple(Fraction(int(i == j)) for j in range(3))
                                            for i in range(3))
    assert Subspace.zero(3).basis == () and Subspace.whole(0).dim == 0


def test_span_reads_floats_and_strings_as_rational_does():
    """``span`` converts through :func:`gapoc.exact.rational` (0.1 is one tenth), ``rref``
    through :class:`~fractions.Fraction` (0.1 at its binary value), as before."""
    space = Subspace.span([(0.1, "1/3", 1)])
    assert space.basis == ((Fraction(1), Fraction(10, 3), Fraction(10)),)
    assert rref([(0.5, 1)]) == _rref_fraction([(0.5, 1)])
    with pytest.raises(ValueError):
        Subspace.span([(True, 0)])
    with pytest.raises(ValueError):
        Subspace.span([(1, 0), (1, 0, 0)])
    with pytest.raises(ValueError):
        Subspace.span([], None)
    with pytest.raises(ValueError):
        Subspace.span([(1, 0)]).contains((1, 0, 0))


# -- ranks modulo primes, certified by Hadamard's bound --------------------------------------

def _integer_batch(rng, count, m, n, low=-60, high=60):
    out = []
    for index in range(count):
        bound = rng.randint(0, min(m, n))
        if index % 3 == 0:
            out.append([[rng.randint(low, high) for _ in range(n)] for _ in range(m)])
            continue
        left = [[rng.randint(-4, 4) for _ in range(bound)] for _ in range(m)]
        right = [[rng.randint(-9, 9) for _ in range(n)] for _ in range(bound)]
        out.append([[sum(left[i][k] * right[k][j] for k in range(bound)) for j in range(n)]
                    for i in range(m)])
    return out


@pytest.mark.parametrize("m, n", [(5, 6), (6, 6), (7, 6), (3, 3), (1, 4), (4, 1)])
def test_batch_rank_is_the_exact_rank(m, n):
    batch = _integer_batch(random.Random(m * 10 + n), 120, m, n)
    assert modular_rank.batch_rank(batch) == tuple(integer_rank(x) for x in batch)


def test_batch_rank_sees_a_rank_that_drops_modulo_a_prime():
    """Every nonzero minor divisible by the first prime: the second one certifies."""
    p, q = modular_rank.PRIMES[:2]
    assert modular_rank.batch_rank([[(p, 0, 0), (0, p, 0), (0, 0, 1)]]) == (3,)
    assert modular_rank.batch_rank([[(p * q, 0), (0, 1)], [(p, 2 * p), (1, 2)]]) == (2, 1)
    # large entries ask for more primes and still give the exact rank
    rng = random.Random(3)
    big = [[[rng.randint(-2**60, 2**60) for _ in range(6)] for _ in range(5)] for _ in range(20)]
    big.append([row[:] for row in big[0][:4]] + [[2 * x for x in big[0][0]]])
    assert modular_rank.batch_rank(big) == tuple(integer_rank(x) for x in big)
    assert len(modular_rank.primes_for_bound(modular_rank._hadamard_bound(2**60, 5, 6))) > 2


@pytest.mark.parametrize("matrices", [[[[Fraction(1, 2)]]], [[[0.5]]], [[[2**70]]],
                                      [[[True]]], [[1, 2]]])
def test_batch_rank_refuses_what_it_cannot_certify(matrices):
    with pytest.raises(ValueError):
        modular_rank.batch_rank(matrices)


def test_integer_twist_is_the_fraction_twist_made_integer():
    """The ints-only joint vectors (:func:`gapoc.mechanism.integer_twist`) are the rows
    :func:`~gapoc.integer_linalg.integer_row` makes of the Fraction twists, on whole and
    on rational geometry, every joint type, at whole and rational reference points."""
    from gapoc.generic_builder import build_mechanism
    from gapoc.mechanism import Joint, branch_pairs, integer_twist, pairs_of, twist

    checked = 0
    for text in ("3-{-R-P-R-}", "3-{-P-Pa-U-}", "2-{-C-S-}", "2-{-H-R∥R-}", "3-{-R-R-R-R-}"):
        mechanism = build_mechanism(text, seed=3)
        for point in ((5, -2, 7), (Fraction(1, 3), 0, 2)):
            for branch in mechanism.branches:
                for pair in branch_pairs(branch):
                    assert integer_twist(pair, point) == integer_linalg.integer_row(twist(pair, point))
                    checked += 1
    rational = pairs_of(Joint("R", "R1", axis=(Fraction(1, 2), 0, 1), point=(0, Fraction(2, 3), 1)))
    assert integer_twist(rational[0], (1, 1, 1)) == \
        integer_linalg.integer_row(twist(rational[0], (1, 1, 1)))
    assert checked > 50
