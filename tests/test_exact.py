"""Exact rational linear algebra (gapoc.exact) against sympy, and its laws."""

from __future__ import annotations

import random
from fractions import Fraction
from math import gcd

import pytest
import sympy

from gapoc.exact import (add, cross, dot, is_zero, null_space, primitive, rank, rational, rref,
                         scale, sub, vector)


def _random_matrix(rng, rows, cols, target_rank=None, low=-4, high=4):
    """A random integer matrix; with ``target_rank`` a product of two factors (rank ≤ it)."""
    if target_rank is None:
        return [[rng.randint(low, high) for _ in range(cols)] for _ in range(rows)]
    left = [[rng.randint(low, high) for _ in range(target_rank)] for _ in range(rows)]
    right = [[rng.randint(low, high) for _ in range(cols)] for _ in range(target_rank)]
    return [[sum(left[i][k] * right[k][j] for k in range(target_rank)) for j in range(cols)]
            for i in range(rows)]


def _cases(count=60, seed=7):
    rng = random.Random(seed)
    cases = []
    for index in range(count):
        rows, cols = rng.randint(1, 7), rng.randint(1, 7)
        target = None if index % 3 == 0 else rng.randint(0, min(rows, cols))
        cases.append(_random_matrix(rng, rows, cols, target))
    # shapes that catch edge cases: zero matrix, single row, tall and wide
    cases += [[[0, 0, 0]], [[0], [0]], [[1, 2, 3]], [[2], [4], [6]],
              [[1, 2], [2, 4], [3, 6], [0, 0]], [[0, 0, 5, 0, 0, 1]]]
    return cases


CASES = _cases()


def _to_sympy(matrix):
    return sympy.Matrix([[sympy.Rational(x) for x in row] for row in matrix])


def _fractions(sympy_matrix):
    return tuple(tuple(Fraction(int(x.p), int(x.q)) for x in sympy_matrix.row(i))
                 for i in range(sympy_matrix.rows))


@pytest.mark.parametrize("matrix", CASES)
def test_rank_agrees_with_sympy(matrix):
    assert rank(matrix) == _to_sympy(matrix).rank()


@pytest.mark.parametrize("matrix", CASES)
def test_rref_agrees_with_sympy(matrix):
    reduced, pivots = rref(matrix)
    expected, expected_pivots = _to_sympy(matrix).rref()
    assert pivots == tuple(expected_pivots)
    assert reduced == _fractions(expected)[: len(expected_pivots)]
    assert all(isinstance(x, Fraction) for row in reduced for x in row)


@pytest.mark.parametrize("matrix", CASES)
def test_null_space_agrees_with_sympy(matrix):
    ncols = len(matrix[0])
    basis = null_space(matrix)
    expected = _to_sympy(matrix).nullspace()
    assert len(basis) == len(expected) == ncols - rank(matrix)
    for x in basis:
        assert all(dot(row, x) == 0 for row in matrix)
    if basis:
        # the same space: stacking sympy's basis onto ours adds no rank
        ours = [list(x) for x in basis]
        theirs = [[Fraction(int(v.p), int(v.q)) for v in column] for column in expected]
        assert rank(ours) == rank(ours + theirs) == len(basis)


def test_rank_is_exact_where_floats_would_round():
    """Rows that differ by 10⁻³⁰ are independent: no tolerance is applied."""
    tiny = Fraction(1, 10**30)
    assert rank([(1, 1, 1), (1, 1, 1 + tiny)]) == 2
    assert rank([(1, 1, 1), (1, 1, 1)]) == 1


def test_rank_nullity_on_empty_and_zero_input():
    assert rank([]) == 0
    assert len(null_space([], 4)) == 4
    assert len(null_space([(0, 0, 0)])) == 3
    assert rref([(0, 0)]) == ((), ())


@pytest.mark.parametrize("value, expected", [
    ("2/3", Fraction(2, 3)),
    ("-7/21", Fraction(-1, 3)),
    (" 5 ", Fraction(5)),
    ("0.1", Fraction(1, 10)),
    ("1e-3", Fraction(1, 1000)),
    (1.5, Fraction(3, 2)),
    (0.1, Fraction(1, 10)),          # a JSON decimal means what it spells
    (7, Fraction(7)),
    (Fraction(4, 6), Fraction(2, 3)),
])
def test_rational_converts_exactly(value, expected):
    result = rational(value)
    assert result == expected and isinstance(result, Fraction)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), True, False,
                                   "1/0", "abc", "nan", "inf", None, [1], "1/2/3"])
def test_rational_refuses_what_is_not_a_finite_number(value):
    with pytest.raises(ValueError):
        rational(value)


def _random_vectors(seed, count=30):
    rng = random.Random(seed)
    return [tuple(Fraction(rng.randint(-9, 9), rng.randint(1, 5)) for _ in range(3))
            for _ in range(count)]


@pytest.mark.parametrize("a, b", list(zip(_random_vectors(1), _random_vectors(2))))
def test_cross_and_dot_laws(a, b):
    c = cross(a, b)
    assert dot(c, a) == 0 and dot(c, b) == 0
    assert cross(b, a) == scale(-1, c)
    # Lagrange's identity |a × b|² = |a|²|b|² − (a·b)²
    assert dot(c, c) == dot(a, a) * dot(b, b) - dot(a, b) ** 2
    assert add(sub(a, b), b) == a
    assert is_zero(cross(a, scale(Fraction(-3, 7), a)))


@pytest.mark.parametrize("v", _random_vectors(3) + [(0, Fraction(-1, 2), Fraction(1, 3))])
def test_primitive_is_a_coprime_integer_multiple(v):
    p = primitive(v)
    if is_zero(v):
        assert p == (0, 0, 0)
        return
    assert all(isinstance(x, int) for x in p)
    assert is_zero(cross(p, v))                      # same line
    assert next(x for x in p if x) > 0               # positive leading entry
    assert gcd(*p) == 1
    assert primitive(scale(Fraction(-5, 3), v)) == p  # canonical on the line


def test_vector_converts_every_entry():
    assert vector(["1/2", 3, 0.25]) == (Fraction(1, 2), Fraction(3), Fraction(1, 4))


def test_integer_line_is_primitive_on_integer_vectors():
    """:func:`integer_line`, the hot paths' integer version, gives :func:`primitive`'s
    vector for every non-zero integer 3-vector and None for the zero one."""
    from gapoc.exact import integer_line

    rng = random.Random(5)
    for _ in range(2000):
        v = tuple(rng.randint(-6, 6) * rng.choice((1, 1, 7, 2 ** 70)) for _ in range(3))
        assert integer_line(v) == (primitive(v) if any(v) else None)
