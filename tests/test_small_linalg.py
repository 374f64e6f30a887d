"""The direct LAPACK calls of :mod:`gapoc.small_linalg` give numpy's numbers to the last bit."""

from __future__ import annotations

import numpy as np
import pytest

from gapoc import small_linalg
from gapoc.small_linalg import least_squares, row_norms, singular_values, svd

SHAPES = [(1, 1), (1, 6), (3, 3), (4, 6), (6, 4), (6, 6), (12, 15), (18, 14)]


def _matrices(seed=0, rank_deficient=False):
    rng = np.random.default_rng(seed)
    for rows, columns in SHAPES:
        matrix = rng.normal(size=(rows, columns))
        if rank_deficient and min(rows, columns) > 1:
            matrix[-1] = matrix[0] * 0.5 + matrix[1] * 1e-12     # a dependent row
        yield matrix


@pytest.mark.parametrize("rank_deficient", [False, True])
@pytest.mark.parametrize("full", [False, True])
def test_svd_is_numpys_to_the_last_bit(full, rank_deficient):
    for matrix in _matrices(1, rank_deficient):
        mine = svd(matrix, full_matrices=full)
        theirs = np.linalg.svd(matrix, full_matrices=full)
        for a, b in zip(mine, theirs):
            assert np.array_equal(a, b)
        assert np.array_equal(singular_values(matrix), np.linalg.svd(matrix, compute_uv=False))


@pytest.mark.parametrize("rcond", [None, 1e-8, 1e-3])
def test_least_squares_is_numpys_to_the_last_bit(rcond):
    rng = np.random.default_rng(2)
    for matrix in _matrices(3, rank_deficient=True):
        rhs = rng.normal(size=matrix.shape[0])
        assert np.array_equal(least_squares(matrix, rhs, rcond),
                              np.linalg.lstsq(matrix, rhs, rcond=rcond)[0])


def test_row_norms_are_numpys_to_the_last_bit():
    for matrix in _matrices(4):
        assert np.array_equal(row_norms(matrix), np.linalg.norm(matrix, axis=1))


def test_bad_input_raises_numpys_error():
    bad = np.array([[np.nan, 1.0], [0.0, 1.0]])
    with pytest.raises(np.linalg.LinAlgError):
        svd(bad)
    with pytest.raises(np.linalg.LinAlgError):
        singular_values(bad)
    with pytest.raises(np.linalg.LinAlgError):
        least_squares(bad, np.ones(2), 1e-8)


def test_empty_and_other_shapes_go_to_numpy():
    empty = np.zeros((0, 6))
    assert svd(empty, full_matrices=True)[2].shape == (6, 6)
    assert singular_values(empty).shape == (0,)


def test_the_direct_path_is_taken_on_numpy_2():
    # the point of the module: numpy 2 has the gufuncs (numpy 1 names them otherwise, and
    # np.linalg is used there)
    if int(np.__version__.split(".")[0]) < 2:
        pytest.skip("numpy 1 names its LAPACK gufuncs otherwise: np.linalg is used")
    assert small_linalg._lapack is not None


def test_without_the_gufuncs_numpy_itself_is_used(monkeypatch):
    monkeypatch.setattr(small_linalg, "_lapack", None)
    matrix = np.random.default_rng(6).normal(size=(5, 4))
    for a, b in zip(svd(matrix, full_matrices=True), np.linalg.svd(matrix)):
        assert np.array_equal(a, b)
    assert np.array_equal(singular_values(matrix), np.linalg.svd(matrix, compute_uv=False))
    rhs = np.ones(5)
    assert np.array_equal(least_squares(matrix, rhs, None),
                          np.linalg.lstsq(matrix, rhs, rcond=None)[0])


def test_a_stack_is_decomposed_matrix_by_matrix():
    rng = np.random.default_rng(5)
    stack = rng.normal(size=(7, 4, 6))
    stack[3, -1] = stack[3, 0]
    u, s, vt = svd(stack)
    for k, matrix in enumerate(stack):
        for a, b in zip((u[k], s[k], vt[k]), np.linalg.svd(matrix, full_matrices=False)):
            assert np.array_equal(a, b)
    stack[5, 0, 0] = np.nan
    with pytest.raises(np.linalg.LinAlgError):
        svd(stack)
