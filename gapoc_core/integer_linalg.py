"""Exact linear algebra over Q computed on Python ints: the fast path of :mod:`gapoc.exact`.

A rational row is scaled to an integer row (by the lcm of its denominators),
which changes neither its row space nor any rank.  Elimination is
fraction-free (Bareiss): a row is replaced by ``(a·row − b·pivot_row) / d``
with ``d`` the previous pivot, a division that is always exact, so every
number met is a minor of the input and stays within Hadamard's bound.  No :class:`~fractions.Fraction` is made on the way; the one division per
entry that a reduced row echelon form over Q needs is left to
:func:`fraction_rows`, at the end, where a caller wants Fractions.

The canonical form is the *primitive reduced echelon form*: the rows of the
reduced row echelon form (RREF) of the row space, each scaled to coprime
integers with a positive pivot.  It is unique for a row space and a column
order (as the RREF is), so two integer algorithms that reach it reach the
same rows.

Examples
--------
>>> rows, pivots = echelon([(2, 4, 6), (1, 2, 4), (3, 6, 9)], 3)
>>> rows, pivots
(((1, 2, 0), (0, 0, 1)), (0, 2))
>>> fraction_rows(*echelon([(3, 1, 0), (0, 2, 1)], 3))
((Fraction(1, 1), Fraction(0, 1), Fraction(-1, 6)), (Fraction(0, 1), Fraction(1, 1), Fraction(1, 2)))
>>> rank([(1, 2, 3), (2, 4, 6), (0, 1, 1)])
2
>>> null_space(*echelon([(1, 1, 0)], 3), 3)
((-1, 1, 0), (0, 0, 1))
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd, lcm

__all__ = [
    "integer_row",
    "echelon",
    "rank",
    "fraction_rows",
    "null_space",
    "reduce_vector",
    "join",
    "meet",
    "split",
]


def integer_row(row, convert=Fraction) -> list[int]:
    """The rational ``row`` times the lcm of its denominators, as a list of ints.

    Ints and Fractions are read directly; anything else goes through
    ``convert`` first (:class:`~fractions.Fraction` by default, so a float is
    taken at its exact binary value; :func:`gapoc.exact.rational` reads it
    through its decimal text).

    >>> integer_row((Fraction(1, 2), -1, Fraction(2, 3)))
    [3, -6, 4]
    >>> integer_row((4, 6))
    [4, 6]
    """
    numerators, denominators = [], []
    fractional = False
    for x in row:
        if type(x) is not int:
            if type(x) is not Fraction:
                x = convert(x)
            if type(x) is not int:
                numerators.append(x.numerator)
                denominators.append(x.denominator)
                fractional = fractional or x.denominator != 1
                continue
        numerators.append(x)
        denominators.append(1)
    if not fractional:
        return numerators
    scale = lcm(*denominators)
    return [n * (scale // d) for n, d in zip(numerators, denominators)]


def _primitive(row: list[int]) -> list[int]:
    g = gcd(*row)
    return [x // g for x in row] if g > 1 else row


def _combine(row: list[int], pivot_row: list[int], column: int) -> list[int]:
    """``row`` with its ``column`` entry cleared by the pivot row, made primitive."""
    a, b = pivot_row[column], row[column]
    g = gcd(a, b)
    if g != 1:
        a, b = a // g, b // g
    return _primitive([a * x - b * y for x, y in zip(row, pivot_row)])


def _eliminate(matrix: list[list[int]], ncols: int, reduce_above: bool):
    """Fraction-free (Bareiss) elimination in place; returns the pivot columns.

    At each pivot ``a`` (the previous one ``d``) every other row becomes
    ``(a·row − b·pivot_row) / d``, ``b`` its entry in the pivot column; the
    division is exact, every entry being a minor of the input (Bareiss 1968;
    for the Gauss–Jordan form, where rows above the pivot are updated as well,
    Nakos, Turner and Williams 1997).  Pivot rows end up first.  With
    ``reduce_above`` every pivot column is cleared in every other row, and
    all pivots equal the last one: the rows are that determinant times the
    RREF.  Otherwise only the rows below are touched (a row echelon form).
    """
    n = len(matrix)
    pivots: list[int] = []
    r, previous = 0, 1
    for c in range(ncols):
        if r == n:
            break
        p = next((i for i in range(r, n) if matrix[i][c]), None)
        if p is None:
            continue
        pivot_row = matrix[p]
        matrix[p] = matrix[r]
        matrix[r] = pivot_row
        a = pivot_row[c]
        for i in range(0 if reduce_above else r + 1, n):
            if i == r:
                continue
            row = matrix[i]
            b = row[c]
            if b:
                matrix[i] = [(a * x - b * y) // previous for x, y in zip(row, pivot_row)]
            elif a != previous:
                matrix[i] = [a * x // previous for x in row]
        previous = a
        pivots.append(c)
        r += 1
    return pivots


def _canonical(row, pivot: int) -> tuple[int, ...]:
    """``row`` divided by the gcd of its entries, its ``pivot`` entry made positive."""
    g = gcd(*row)
    if row[pivot] < 0:
        g = -g
    return tuple(x // g for x in row) if g != 1 else tuple(row)


def echelon(rows, ncols: int):
    """The primitive reduced echelon form of integer ``rows`` with ``ncols`` columns.

    Returns ``(rows, pivot_columns)`` as tuples; zero rows are dropped, so
    the number of rows is the rank.  Row ``i`` divided by its entry in
    column ``pivot_columns[i]`` is row ``i`` of the RREF over Q.

    >>> echelon([(0, 0), (0, 3)], 2)
    (((0, 1),), (1,))
    >>> echelon([], 4)
    ((), ())
    """
    matrix = [list(row) for row in rows if any(row)]
    pivots = _eliminate(matrix, ncols, reduce_above=True)
    return tuple(_canonical(row, p) for row, p in zip(matrix, pivots)), tuple(pivots)


def rank(rows) -> int:
    """The rank of integer ``rows`` (forward elimination only).

    >>> rank([(2, 4, 6), (1, 2, 3), (0, 0, 5)])
    2
    """
    matrix = [list(row) for row in rows if any(row)]
    if not matrix:
        return 0
    return len(_eliminate(matrix, len(matrix[0]), reduce_above=False))


def fraction_rows(rows, pivots):
    """The RREF over Q, as Fractions, of a primitive reduced echelon form.

    >>> fraction_rows(((2, 0, 3),), (0,))
    ((Fraction(1, 1), Fraction(0, 1), Fraction(3, 2)),)
    """
    out = []
    for row, p in zip(rows, pivots):
        lead = row[p]
        out.append(tuple(Fraction(x, lead) for x in row))
    return tuple(out)


def null_space(rows, pivots, ncols: int):
    """A basis of ``{x : rows · x = 0}`` from a primitive reduced echelon form.

    One primitive integer vector per free column ``f``, positive at ``f``
    and zero at the other free columns: the vector of :func:`gapoc.exact.null_space`
    scaled to coprime integers.

    >>> null_space(((2, 0, 3), (0, 1, 1)), (0, 1), 3)
    ((-3, -2, 2),)
    >>> null_space((), (), 2)
    ((1, 0), (0, 1))
    """
    pivot_set = set(pivots)
    basis = []
    for f in range(ncols):
        if f in pivot_set:
            continue
        scale = lcm(*(row[p] for row, p in zip(rows, pivots) if row[f])) if rows else 1
        x = [0] * ncols
        x[f] = scale
        for row, p in zip(rows, pivots):
            if row[f]:
                x[p] = -row[f] * (scale // row[p])
        basis.append(tuple(_primitive(x)))
    return tuple(basis)


def reduce_vector(vector, rows, pivots) -> list[int]:
    """The integer ``vector`` with every pivot column cleared by ``rows``.

    Zero exactly when ``vector`` lies in the row space of the primitive
    reduced echelon form ``(rows, pivots)``.

    >>> reduce_vector([2, 4, 7], ((1, 2, 0), (0, 0, 1)), (0, 2))
    [0, 0, 0]
    >>> reduce_vector([1, 0, 0], ((1, 2, 0),), (0,))
    [0, -1, 0]
    """
    v = list(vector)
    for row, p in zip(rows, pivots):
        if v[p]:
            v = _combine(v, row, p)
    return v


def join(first, second, ncols: int):
    """The primitive reduced echelon form of the sum of two row spaces.

    >>> join(((1, 0, 0),), ((1, 1, 0),), 3)
    (((1, 0, 0), (0, 1, 0)), (0, 1))
    """
    return echelon(tuple(first) + tuple(second), ncols)


def _complement_rows(rows, pivots, ncols: int):
    return null_space(rows, pivots, ncols)


def meet(first, second, ncols: int):
    """The primitive reduced echelon form of the intersection of two row spaces.

    Each argument is a primitive reduced echelon form ``(rows, pivots)``.
    The intersection is the null space of the union of the two annihilators.

    >>> a = echelon([(1, 0, 0), (0, 1, 0)], 3)
    >>> b = echelon([(0, 1, 0), (0, 0, 1)], 3)
    >>> meet(a, b, 3)
    (((0, 1, 0),), (1,))
    """
    annihilator = _complement_rows(*first, ncols) + _complement_rows(*second, ncols)
    reduced = echelon(annihilator, ncols)
    return echelon(null_space(*reduced, ncols), ncols)


def split(rows, ncols: int, indices):
    """The projection onto ``indices`` and the part vanishing there, from one reduction.

    ``rows`` span a subspace S of Q^ncols.  Returns two primitive reduced
    echelon forms: of the image of S under the projection onto the
    coordinates ``indices`` (in that order), and of ``{x ∈ S : x_i = 0 for
    i in indices}`` in the other coordinates (in increasing order).  The
    rows are reduced once with the ``indices`` columns first: the rows whose
    pivot lies there project to an echelon basis of the image, the others
    vanish on ``indices`` and are a basis of the second space.

    >>> split([(1, 0, 1), (0, 1, 1)], 3, (2,))
    ((((1,),), (0,)), (((1, -1),), (0,)))
    """
    indices = tuple(indices)
    chosen = set(indices)
    others = tuple(i for i in range(ncols) if i not in chosen)
    order = indices + others
    permuted, pivots = echelon([[row[i] for i in order] for row in rows], len(order))
    width = len(indices)
    head = [(row, p) for row, p in zip(permuted, pivots) if p < width]
    image = tuple(tuple(_primitive(list(row[:width]))) for row, _ in head)
    rest = tuple(row[width:] for row, p in zip(permuted, pivots) if p >= width)
    return (image, tuple(p for _, p in head)), \
        (rest, tuple(p - width for p in pivots if p >= width))
