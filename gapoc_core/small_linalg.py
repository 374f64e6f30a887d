"""Singular value decompositions of the small matrices of finite motion, without overhead.

The float side of gapoc (subspaces of R^6 at a moved pose, closure Jacobians
of a few dozen joints) makes hundreds of thousands of SVDs of matrices with
at most a few dozen entries.  ``np.linalg.svd`` spends most of such a call in
its Python wrapper (array conversion, type checks, an error-state context);
the LAPACK routine it ends in is numpy's own gufunc, called here directly, so
the numbers are ``np.linalg.svd``'s to the last bit (the tests compare them
with ``array_equal``).  A result that is not finite (no convergence, or NaN
in the input) is handed to ``np.linalg.svd``, which raises its usual
``LinAlgError``.  Where numpy's private module is missing (another numpy
version), ``np.linalg.svd`` itself is used.

Examples
--------
>>> m = np.array([[3.0, 0.0, 0.0], [0.0, 0.0, 4.0]])
>>> u, s, vt = svd(m)
>>> s.tolist(), vt.shape
([4.0, 3.0], (2, 3))
>>> singular_values(m).tolist()
[4.0, 3.0]
>>> row_norms(m).tolist()
[3.0, 4.0]
"""

from __future__ import annotations

import math

import numpy as np

try:        # numpy's LAPACK gufuncs, what np.linalg.svd calls
    from numpy.linalg import _umath_linalg as _lapack
    _REDUCED, _FULL, _VALUES = _lapack.svd_s, _lapack.svd_f, _lapack.svd
    _LEAST_SQUARES = _lapack.lstsq
except (ImportError, AttributeError):       # pragma: no cover - another numpy layout
    _lapack = None

__all__ = ["svd", "singular_values", "least_squares", "row_norms"]


def _finite(values) -> bool:
    """Whether LAPACK's singular values are numbers (it gives NaN where it failed)."""
    if values.ndim == 1:
        return math.isfinite(values[0]) and math.isfinite(values[-1])
    return bool(np.all(np.isfinite(values[..., 0])) and np.all(np.isfinite(values[..., -1])))


def svd(matrix, full_matrices: bool = False):
    """``np.linalg.svd(matrix, full_matrices=...)`` of a real 2-D array or a stack of
    them (one LAPACK call each, as numpy makes them): ``(u, s, vt)``.

    >>> u, s, vt = svd(np.eye(2), full_matrices=True)
    >>> s.tolist()
    [1.0, 1.0]
    """
    matrix = np.asarray(matrix, dtype=float)
    if _lapack is None or matrix.ndim < 2 or 0 in matrix.shape:
        return np.linalg.svd(matrix, full_matrices=full_matrices)
    with np.errstate(invalid="ignore"):
        u, s, vt = (_FULL if full_matrices else _REDUCED)(matrix, signature="d->ddd")
    if not _finite(s):      # not converged, or NaN given: numpy's own error
        return np.linalg.svd(matrix, full_matrices=full_matrices)
    return u, s, vt


def singular_values(matrix) -> np.ndarray:
    """``np.linalg.svd(matrix, compute_uv=False)`` of a real 2-D array.

    >>> singular_values([[0.0, 2.0], [1.0, 0.0]]).tolist()
    [2.0, 1.0]
    """
    matrix = np.asarray(matrix, dtype=float)
    if _lapack is None or matrix.ndim != 2 or 0 in matrix.shape:
        return np.linalg.svd(matrix, compute_uv=False)
    with np.errstate(invalid="ignore"):
        s = _VALUES(matrix, signature="d->d")
    if not _finite(s):
        return np.linalg.svd(matrix, compute_uv=False)
    return s


def least_squares(matrix, rhs, rcond: float | None) -> np.ndarray:
    """``np.linalg.lstsq(matrix, rhs, rcond=rcond)[0]`` for a real 2-D matrix and a vector
    (``rcond=None``: numpy's default, machine epsilon times the larger side).

    >>> least_squares([[2.0, 0.0], [0.0, 4.0], [0.0, 0.0]], [2.0, 2.0, 1.0], 1e-8).tolist()
    [1.0, 0.5]
    """
    matrix, rhs = np.asarray(matrix, dtype=float), np.asarray(rhs, dtype=float)
    if _lapack is None or matrix.ndim != 2 or rhs.ndim != 1 or 0 in matrix.shape:
        return np.linalg.lstsq(matrix, rhs, rcond=rcond)[0]
    if rcond is None:
        rcond = np.finfo(float).eps * max(matrix.shape)
    with np.errstate(invalid="ignore"):
        x, _, _, s = _LEAST_SQUARES(matrix, rhs[:, None], rcond, signature="ddd->ddid")
    if not _finite(s):
        return np.linalg.lstsq(matrix, rhs, rcond=rcond)[0]
    return x[:, 0].copy()


def row_norms(matrix) -> np.ndarray:
    """``np.linalg.norm(matrix, axis=1)``: the same sum of squares, the same bits.

    >>> row_norms([[1.0, 2.0, 2.0]]).tolist()
    [3.0]
    """
    matrix = np.asarray(matrix, dtype=float)
    return np.sqrt(np.add.reduce(matrix * matrix, axis=1))
