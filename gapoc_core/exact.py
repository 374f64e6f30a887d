"""Exact rational linear algebra on plain tuples of :class:`fractions.Fraction`.

Every decision gapoc takes about rank, parallelism or intersection is taken
here, from the pivots of an exact reduced row echelon form.  The elimination
runs on Python ints (:mod:`gapoc.integer_linalg`: each rational row scaled
to an integer row, fraction-free steps); Fractions appear only in the
answers.

Examples
--------
>>> from fractions import Fraction as F
>>> rank([(1, 2, 3), (2, 4, 6), (0, 1, 1)])
2
>>> [primitive(v) for v in null_space([(1, 1, 0)])]
[(1, -1, 0), (0, 0, 1)]
>>> rational("2/3"), rational(1.5), rational("0.1")
(Fraction(2, 3), Fraction(3, 2), Fraction(1, 10))
"""

from __future__ import annotations

import math
from fractions import Fraction
from numbers import Rational

from .integer_linalg import echelon, fraction_rows, integer_row
from .integer_linalg import rank as _integer_rank

__all__ = [
    "rational",
    "vector",
    "rref",
    "rank",
    "null_space",
    "cross",
    "dot",
    "sub",
    "add",
    "scale",
    "is_zero",
    "primitive",
    "integer_line",
    "integer_rank",
]


def rational(value) -> Fraction:
    """Return ``value`` as an exact :class:`~fractions.Fraction`.

    Integers, fractions, decimal strings and ``"p/q"`` strings are converted
    exactly.  A float is converted through its shortest decimal text, so the
    JSON number ``0.1`` means one tenth.  Booleans, non-finite numbers and
    anything else raise :class:`ValueError`.

    >>> rational("-7/21")
    Fraction(-1, 3)
    >>> rational(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: not a finite number: nan
    """
    if isinstance(value, bool):
        raise ValueError(f"not a number: {value!r}")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, (int, Rational)):
        return Fraction(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"not a finite number: {value!r}")
        return Fraction(repr(value))
    if isinstance(value, str):
        text = value.strip()
        try:
            result = Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"not an exact rational number: {value!r}") from None
        return result
    raise ValueError(f"not a number: {value!r}")


def vector(values) -> tuple[Fraction, ...]:
    """Return ``values`` as a tuple of Fractions."""
    return tuple(rational(v) for v in values)


def rref(rows, ncols: int | None = None):
    """Reduced row echelon form of ``rows`` over the rationals.

    Returns ``(reduced_rows, pivot_columns)``; zero rows are dropped, so the
    number of rows returned is the rank.  The rows are Fractions.  The work
    is done on integers (:func:`gapoc.integer_linalg.echelon`); each entry
    is divided by its row's pivot once, at the end.

    >>> rref([(2, 4), (1, 3)])
    (((Fraction(1, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1))), (0, 1))
    """
    matrix = [integer_row(row) for row in rows]
    if ncols is None:
        ncols = len(matrix[0]) if matrix else 0
    reduced, pivots = echelon(matrix, ncols)
    return fraction_rows(reduced, pivots), pivots


def _rref_fraction(rows, ncols: int | None = None):
    """The Gauss–Jordan elimination over Fractions that :func:`rref` replaces.

    Kept as the reference the integer path is tested against.
    """
    matrix = [list(map(Fraction, row)) for row in rows]
    if ncols is None:
        ncols = len(matrix[0]) if matrix else 0
    pivots: list[int] = []
    r = 0
    for c in range(ncols):
        pivot = next((i for i in range(r, len(matrix)) if matrix[i][c] != 0), None)
        if pivot is None:
            continue
        matrix[r], matrix[pivot] = matrix[pivot], matrix[r]
        lead = matrix[r][c]
        if lead != 1:
            matrix[r] = [x / lead for x in matrix[r]]
        for i in range(len(matrix)):
            if i != r and matrix[i][c] != 0:
                factor = matrix[i][c]
                matrix[i] = [a - factor * b for a, b in zip(matrix[i], matrix[r])]
        pivots.append(c)
        r += 1
        if r == len(matrix):
            break
    return tuple(tuple(row) for row in matrix[:r]), tuple(pivots)


def rank(rows) -> int:
    """The exact rank of a matrix given as rows."""
    matrix = [integer_row(row) for row in rows]
    if not matrix:
        return 0
    return _integer_rank(matrix)


def null_space(rows, ncols: int | None = None):
    """A basis (tuple of row vectors) of ``{x : rows · x = 0}``.

    One vector per non-pivot column ``f`` of the RREF: 1 at ``f``, 0 at the
    other free columns, Fractions.
    """
    matrix = [integer_row(row) for row in rows]
    if ncols is None:
        ncols = len(matrix[0])
    reduced, pivots = echelon(matrix, ncols)
    pivot_set = set(pivots)
    zero, one = Fraction(0), Fraction(1)
    basis = []
    for f in range(ncols):
        if f in pivot_set:
            continue
        x = [zero] * ncols
        x[f] = one
        for row, p in zip(reduced, pivots):
            x[p] = Fraction(-row[f], row[p])
        basis.append(tuple(x))
    return tuple(basis)


def dot(a, b):
    """The dot product; exact for ints and Fractions alike."""
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(k, a):
    return tuple(k * x for x in a)


def is_zero(a) -> bool:
    return all(x == 0 for x in a)


def primitive(a):
    """Scale a rational vector to coprime integers with a positive leading entry.

    >>> primitive((Fraction(1, 2), Fraction(-1, 3), 0))
    (3, -2, 0)
    """
    if all(isinstance(x, int) for x in a):
        ints = list(a)
    else:
        a = [Fraction(x) for x in a]
        denominator = math.lcm(*(x.denominator for x in a))
        ints = [int(x * denominator) for x in a]
    g = math.gcd(*ints)
    if g == 0:
        return tuple(0 for _ in ints)
    if next(i for i in ints if i != 0) < 0:
        g = -g
    return tuple(ints) if g == 1 else tuple(i // g for i in ints)


def integer_line(v):
    """:func:`primitive` of an integer 3-vector, on integers (the search's hot paths):
    one value for every vector parallel to ``v``; None for the zero vector.

    >>> integer_line((0, -4, 6)), integer_line((0, 2, -3)), integer_line((0, 0, 0))
    ((0, 2, -3), (0, 2, -3), None)
    """
    x, y, z = v
    g = math.gcd(x, y, z)
    if g == 0:
        return None
    if (x or y or z) < 0:           # the first entry that is not zero made positive
        g = -g
    return (x // g, y // g, z // g)


def integer_rank(rows) -> int:
    """The exact rank of an integer matrix by fraction-free (Bareiss) elimination.

    The elimination of :func:`rank`, for rows that are integers already
    (each entry is taken through ``int``); the same answer.

    >>> integer_rank([(2, 4, 6), (1, 2, 3), (0, 0, 5)])
    2
    """
    return _integer_rank([list(map(int, row)) for row in rows])
