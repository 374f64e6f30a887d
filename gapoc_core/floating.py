"""Floating-point subspaces, for poses reached by numerical finite motion.

Loop closure after finite motion is solved numerically, so the poses it
reaches are known to rounding error only.  Ranks there are read from
singular values with the project's one tolerance, :data:`RANK_TOLERANCE`,
on vectors brought to unit scale.  :class:`FloatSubspace` offers the same
methods as :class:`gapoc.subspace.Subspace`, so the POC read-out works on
both; the tests cross-check the two on exact inputs.

Examples
--------
>>> s = FloatSubspace.span([(1, 0, 0), (1, 1e-14, 0), (0, 0, 1)])
>>> s.dim
2
"""

from __future__ import annotations

import numpy as np

from .small_linalg import row_norms, singular_values, svd

__all__ = ["RANK_TOLERANCE", "FloatSubspace", "null_space_rows", "numeric_rank", "singular_gap"]

#: A singular value below this (after scaling every vector to unit length)
#: counts as zero.  The only tolerance gapoc uses for rank decisions.
RANK_TOLERANCE = 1e-8


def _orthonormal_rows(matrix: np.ndarray) -> np.ndarray:
    if matrix.size == 0:
        return np.zeros((0, matrix.shape[1] if matrix.ndim == 2 else 0))
    norms = row_norms(matrix)
    matrix = matrix[norms > 0] / norms[norms > 0, None]
    if matrix.shape[0] == 0:
        return np.zeros((0, matrix.shape[1]))
    _, s, vt = svd(matrix)
    return vt[: int(np.sum(s > RANK_TOLERANCE * max(1.0, s[0])))]


def numeric_rank(matrix) -> int:
    """Rank of a float matrix (rows scaled to unit length) with :data:`RANK_TOLERANCE`."""
    matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
    return _orthonormal_rows(matrix).shape[0]


def null_space_rows(matrix) -> np.ndarray:
    """Orthonormal rows spanning the null space of ``matrix``: the right singular vectors
    past its rank (singular values above :data:`RANK_TOLERANCE` × max(1, σ₁)); every unit
    row when the matrix has no rows.

    >>> null_space_rows(np.array([[1.0, 0.0, 0.0], [0.0, 1e-12, 0.0]])).shape
    (2, 3)
    >>> null_space_rows(np.zeros((0, 2))).tolist()
    [[1.0, 0.0], [0.0, 1.0]]
    """
    if matrix.shape[0] == 0:
        return np.eye(matrix.shape[1])
    _, s, vt = svd(matrix, full_matrices=True)
    return vt[int(np.sum(s > RANK_TOLERANCE * max(1.0, s[0] if s.size else 1.0))):]


def singular_gap(matrix) -> float:
    """Ratio of the smallest kept to the largest dropped singular value.

    A large gap (say above 1e4) means the rank decision is clear; ``inf`` when
    nothing was dropped or nothing kept.
    """
    matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
    norms = row_norms(matrix)
    matrix = matrix[norms > 0] / norms[norms > 0, None]
    if matrix.shape[0] == 0:
        return float("inf")
    s = singular_values(matrix)
    kept = s[s > RANK_TOLERANCE * max(1.0, s[0])]
    dropped = s[s <= RANK_TOLERANCE * max(1.0, s[0])]
    if kept.size == 0 or dropped.size == 0:
        return float("inf")
    return float(kept[-1] / max(dropped[0], 1e-300))


class FloatSubspace:
    """A subspace of R^n held as orthonormal rows."""

    __slots__ = ("ambient", "basis")

    def __init__(self, basis: np.ndarray, ambient: int):
        self.basis = basis
        self.ambient = ambient

    @classmethod
    def span(cls, vectors, ambient: int | None = None) -> "FloatSubspace":
        if isinstance(vectors, np.ndarray) and vectors.dtype == float:
            rows = vectors      # float rows already (a pose's twists): the same numbers
        elif isinstance(vectors, list) and vectors and isinstance(vectors[0], np.ndarray):
            rows = np.array(vectors, dtype=float)       # rows of a pose's twists
        else:
            rows = np.array([[float(x) for x in v] for v in vectors], dtype=float)
        if ambient is None:
            if rows.size == 0:
                raise ValueError("the ambient dimension of an empty span must be given")
            ambient = rows.shape[1]
        rows = rows.reshape(-1, ambient)
        return cls(_orthonormal_rows(rows), ambient)

    @classmethod
    def zero(cls, ambient: int) -> "FloatSubspace":
        return cls(np.zeros((0, ambient)), ambient)

    @property
    def dim(self) -> int:
        return self.basis.shape[0]

    def join(self, other: "FloatSubspace") -> "FloatSubspace":
        return FloatSubspace(_orthonormal_rows(np.vstack([self.basis, other.basis])), self.ambient)

    def complement(self) -> "FloatSubspace":
        if self.dim == 0:
            return FloatSubspace(np.eye(self.ambient), self.ambient)
        _, s, vt = svd(self.basis, full_matrices=True)
        return FloatSubspace(vt[self.dim:], self.ambient)

    def meet(self, other: "FloatSubspace") -> "FloatSubspace":
        annihilator = np.vstack([self.complement().basis, other.complement().basis])
        return FloatSubspace(_orthonormal_rows(annihilator), self.ambient).complement()

    def contains(self, v) -> bool:
        v = np.asarray(v, dtype=float)
        return numeric_rank(np.vstack([self.basis, v])) == self.dim

    def contains_each(self, vectors) -> list:
        """``[self.contains(v) for v in vectors]``, the SVDs made in one batch.

        Every matrix is the one :meth:`contains` decomposes (the basis and the
        vector, rows scaled to unit length), so the decisions are its own.

        >>> FloatSubspace.span([(1, 0, 0), (0, 1, 0)]).contains_each([(1, 1, 0), (0, 1, 1)])
        [True, False]
        """
        vectors = np.asarray(vectors, dtype=float).reshape(-1, self.ambient)
        if vectors.shape[0] == 0:
            return []
        if not np.all(row_norms(vectors) > 0):      # a zero vector: as contains says
            return [self.contains(v) for v in vectors]
        stacked = np.concatenate(
            [np.broadcast_to(self.basis, (vectors.shape[0],) + self.basis.shape),
             vectors[:, None, :]], axis=1)
        norms = np.sqrt(np.add.reduce(stacked * stacked, axis=2))
        values = svd(stacked / norms[:, :, None])[1]
        top = np.maximum(1.0, values[:, 0])
        ranks = np.sum(values > RANK_TOLERANCE * top[:, None], axis=1)
        return [bool(rank == self.dim) for rank in ranks]

    def contains_space(self, other: "FloatSubspace") -> bool:
        return self.join(other).dim == self.dim

    def orthogonal_to(self, v) -> bool:
        v = np.asarray(v, dtype=float)
        norm = np.linalg.norm(v)
        if norm == 0 or self.dim == 0:
            return True
        return bool(np.all(np.abs(self.basis @ (v / norm)) < RANK_TOLERANCE))

    def split(self, indices):
        """``(project(indices), zero_on(indices))`` from one rank decision.

        One SVD of the ``indices`` part decides its rank r; the projection
        has dimension r and the subspace of vectors vanishing there has
        dimension ``dim − r`` exactly, so the two can never disagree (the
        POC read-out takes rotations and translations from this one split).

        >>> s = FloatSubspace.span([(1, 0, 0, 0), (0, 1, 1e-12, 0), (0, 0, 0, 1)])
        >>> [part.dim for part in s.split((0, 1))]
        [2, 1]
        """
        indices = list(indices)
        others = [i for i in range(self.ambient) if i not in indices]
        if self.dim == 0:
            return FloatSubspace.zero(len(indices)), FloatSubspace.zero(len(others))
        u, s, vt = svd(self.basis[:, indices], full_matrices=True)
        rank = int(np.sum(s > RANK_TOLERANCE))
        projection = FloatSubspace(vt[:rank], len(indices))
        # the combinations of the basis whose ``indices`` part is dropped as zero:
        # orthonormal already (u is orthogonal, the basis orthonormal), kept whole
        rest = (u[:, rank:].T @ self.basis)[:, others]
        if rest.shape[0]:
            rest = np.linalg.qr(rest.T)[0].T
        return projection, FloatSubspace(rest.reshape(-1, len(others)), len(others))

    def project(self, indices) -> "FloatSubspace":
        """The first part of :meth:`split`, from the same SVD (the other part not made)."""
        indices = list(indices)
        if self.dim == 0:
            return FloatSubspace.zero(len(indices))
        _, s, vt = svd(self.basis[:, indices], full_matrices=True)
        return FloatSubspace(vt[: int(np.sum(s > RANK_TOLERANCE))], len(indices))

    def zero_on(self, indices) -> "FloatSubspace":
        return self.split(indices)[1]

    def vectors(self):
        return [tuple(row) for row in self.basis]

    def __repr__(self):
        return f"FloatSubspace(dim={self.dim}, ambient={self.ambient})"
