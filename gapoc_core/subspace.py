"""Linear subspaces as exact reduced bases: the fast exact path of the engine.

A :class:`Subspace` of Q^n is stored as the rows of its reduced row echelon
form, which is canonical: two subspaces are equal exactly when their bases
are.  Union of motion sets is the sum (:meth:`Subspace.join`), intersection
is :meth:`Subspace.meet`; both agree with the outer and shuffle products of
:mod:`gapoc.blade` (the tests compare them on random inputs).

Examples
--------
>>> a = Subspace.span([(1, 0, 0), (0, 1, 0)])
>>> b = Subspace.span([(0, 1, 0), (0, 0, 1)])
>>> a.meet(b).basis
((Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)),)
>>> a.join(b).dim
3
>>> a.project((0,)).dim, a.zero_on((0,)).dim
(1, 1)
"""

from __future__ import annotations

import math

from . import integer_linalg as _il
from .exact import rational

__all__ = ["Subspace"]


def _integer_vector(v, ambient: int) -> list[int]:
    """``v`` as exact rationals (see :func:`gapoc.exact.rational`), scaled to integers."""
    row = _il.integer_row(v, rational)
    if len(row) != ambient:
        raise ValueError(f"every vector must have {ambient} coordinates")
    return row


class Subspace:
    """A subspace of Q^n held as an exact reduced row echelon basis.

    Internally the rows are kept as the primitive reduced echelon form of
    :mod:`gapoc.integer_linalg` (each RREF row scaled to coprime integers),
    so that no operation makes a Fraction; :attr:`basis` gives the RREF
    over Q, as Fractions, on request.

    >>> s = Subspace.span([(2, 4, 0), (0, 0, 3)])
    >>> s.basis
    ((Fraction(1, 1), Fraction(2, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(0, 1), Fraction(1, 1)))
    >>> s == Subspace(s.basis, 3)
    True
    """

    __slots__ = ("ambient", "_rows", "_pivots")

    def __init__(self, basis, ambient: int):
        """Trusted constructor: ``basis`` must already be in reduced form.

        Use :meth:`span` for anything else.
        """
        rows = tuple(tuple(_il.integer_row(b)) for b in basis)
        self._rows, self._pivots = _il.echelon(rows, ambient) if rows else ((), ())
        self.ambient = ambient

    @classmethod
    def _from_echelon(cls, reduced, ambient: int) -> "Subspace":
        """Trusted fast path: ``reduced`` is ``(rows, pivots)`` of :func:`gapoc.integer_linalg.echelon`."""
        space = object.__new__(cls)
        space._rows, space._pivots = reduced
        space.ambient = ambient
        return space

    @classmethod
    def span(cls, vectors, ambient: int | None = None) -> "Subspace":
        """The span of ``vectors`` (any iterable of rational vectors)."""
        rows = [_il.integer_row(v, rational) for v in vectors]
        if ambient is None:
            if not rows:
                raise ValueError("the ambient dimension of an empty span must be given")
            ambient = len(rows[0])
        if any(len(r) != ambient for r in rows):
            raise ValueError(f"every vector must have {ambient} coordinates")
        return cls._from_echelon(_il.echelon(rows, ambient), ambient)

    @classmethod
    def zero(cls, ambient: int) -> "Subspace":
        return cls._from_echelon(((), ()), ambient)

    @classmethod
    def whole(cls, ambient: int) -> "Subspace":
        rows = tuple(tuple(int(i == j) for j in range(ambient)) for i in range(ambient))
        return cls._from_echelon((rows, tuple(range(ambient))), ambient)

    @property
    def basis(self):
        """The reduced row echelon basis over Q: a tuple of tuples of Fractions."""
        return _il.fraction_rows(self._rows, self._pivots)

    def integer_basis(self):
        """:attr:`basis` times one positive integer (the least that clears every
        denominator): integer rows spanning the same space, with the same ratios.

        >>> Subspace.span([(2, 0, 3), (0, 1, 1)]).integer_basis()
        ((2, 0, 3), (0, 2, 2))
        >>> Subspace.span([(2, 0, 3), (0, 3, 1)]).integer_basis()
        ((6, 0, 9), (0, 6, 2))
        """
        leads = [row[p] for row, p in zip(self._rows, self._pivots)]
        scale = math.lcm(*leads) if leads else 1
        return tuple(tuple(x * (scale // lead) for x in row)
                     for row, lead in zip(self._rows, leads))

    @property
    def dim(self) -> int:
        return len(self._rows)

    def join(self, other: "Subspace") -> "Subspace":
        """The sum ``self + other`` (POC union)."""
        self._check(other)
        return Subspace._from_echelon(_il.join(self._rows, other._rows, self.ambient),
                                      self.ambient)

    def complement(self) -> "Subspace":
        """The orthogonal complement (annihilator) in Q^n."""
        n = self.ambient
        return Subspace._from_echelon(
            _il.echelon(_il.null_space(self._rows, self._pivots, n), n), n)

    def meet(self, other: "Subspace") -> "Subspace":
        """The intersection ``self ∩ other`` (POC intersection)."""
        self._check(other)
        return Subspace._from_echelon(
            _il.meet((self._rows, self._pivots), (other._rows, other._pivots), self.ambient),
            self.ambient)

    def contains(self, v) -> bool:
        """Whether the vector ``v`` lies in the subspace."""
        v = _integer_vector(v, self.ambient)
        return not any(_il.reduce_vector(v, self._rows, self._pivots))

    def contains_space(self, other: "Subspace") -> bool:
        self._check(other)
        return not any(any(_il.reduce_vector(row, self._rows, self._pivots))
                       for row in other._rows)

    def orthogonal_to(self, v) -> bool:
        """Whether ``v`` is orthogonal to every vector of the subspace."""
        v = _il.integer_row(v, rational)
        return all(sum(a * b for a, b in zip(row, v)) == 0 for row in self._rows)

    def project(self, indices) -> "Subspace":
        """The image of the projection onto the coordinates ``indices``."""
        indices = tuple(indices)
        rows = [[row[i] for i in indices] for row in self._rows]
        return Subspace._from_echelon(_il.echelon(rows, len(indices)), len(indices))

    def zero_on(self, indices) -> "Subspace":
        """The vectors whose ``indices`` coordinates vanish, in the other coordinates."""
        return self.split(indices)[1]

    def split(self, indices):
        """``(project(indices), zero_on(indices))`` from one reduction.

        The same pair as the two methods (and as
        :meth:`gapoc.floating.FloatSubspace.split`), from one elimination
        with the ``indices`` columns first.

        >>> s = Subspace.span([(1, 0, 1), (0, 1, 1)])
        >>> [part.dim for part in s.split((2,))], s.split((2,))[1] == s.zero_on((2,))
        ([1, 1], True)
        """
        indices = tuple(indices)
        width = len(indices)
        image, rest = _il.split(self._rows, self.ambient, indices)
        others = self.ambient - len(set(indices))
        return Subspace._from_echelon(image, width), Subspace._from_echelon(rest, others)

    def vectors(self):
        """The basis vectors (a tuple of tuples of Fractions)."""
        return self.basis

    def _check(self, other):
        if not isinstance(other, Subspace) or other.ambient != self.ambient:
            raise TypeError("both operands must be exact subspaces of the same space")

    def __eq__(self, other):
        return isinstance(other, Subspace) and other.ambient == self.ambient \
            and other._rows == self._rows

    def __hash__(self):
        # the hash of the Fraction basis, as before the integer rows
        return hash((self.ambient, self.basis))

    def __repr__(self):
        return f"Subspace(dim={self.dim}, ambient={self.ambient})"
