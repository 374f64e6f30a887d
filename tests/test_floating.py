"""The float path (gapoc.floating) cross-checked against the exact one (gapoc.subspace).

On exact inputs, rank-deficient ones included, :class:`FloatSubspace` must
take the same rank decisions as :class:`Subspace`: the same dims, the same
projections, the same ``zero_on`` kernels, the same containments.
"""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest

from gapoc.exact import rank
from gapoc.floating import RANK_TOLERANCE, FloatSubspace, numeric_rank, singular_gap
from gapoc.subspace import Subspace

N = 6


def _vectors(rng, count, dim):
    base = [tuple(Fraction(rng.randint(-7, 7), rng.randint(1, 6)) for _ in range(N))
            for _ in range(dim)]
    out = list(base)
    while len(out) < count:
        coefficients = [Fraction(rng.randint(-4, 4), rng.randint(1, 3)) for _ in base]
        out.append(tuple(sum((c * v[i] for c, v in zip(coefficients, base)), Fraction(0))
                         for i in range(N)))
    rng.shuffle(out)
    return out


def _sets(seed, count):
    rng = random.Random(seed)
    sets = []
    for _ in range(count):
        k = rng.randint(1, 7)
        sets.append(_vectors(rng, k, rng.randint(1, min(k, N))))
    # structured rank deficiency like joint twists: a rotation part shared by all
    sets.append([(0, 0, 1, 0, -1, 0), (0, 0, 1, -2, 0, 0), (0, 0, 1, 1, 1, 0), (0, 0, 1, 3, 3, 0)])
    sets.append([(0, 0, 0, 1, 0, 0), (0, 0, 0, 0, 1, 0), (0, 0, 0, 1, 1, 0)])
    return sets


SETS = _sets(21, 40)
PAIRS = list(zip(SETS[::2], SETS[1::2]))
INDEX_SETS = ((0, 1, 2), (3, 4, 5), (0, 4), (5,))


def _same_space(exact: Subspace, approximate: FloatSubspace):
    """Same dimension, and every exact basis vector lies in the float space."""
    assert approximate.dim == exact.dim
    for v in exact.basis:
        assert approximate.contains([float(x) for x in v])


@pytest.mark.parametrize("vectors", SETS)
def test_span_dims_and_ranks_agree(vectors):
    exact = Subspace.span(vectors)
    approximate = FloatSubspace.span(vectors)
    _same_space(exact, approximate)
    assert numeric_rank(np.array(vectors, dtype=float)) == rank(vectors)
    # the float basis is orthonormal
    basis = approximate.basis
    assert np.allclose(basis @ basis.T, np.eye(approximate.dim))


@pytest.mark.parametrize("vectors", SETS)
def test_projections_and_kernels_agree(vectors):
    exact = Subspace.span(vectors)
    approximate = FloatSubspace.span(vectors)
    for indices in INDEX_SETS:
        _same_space(exact.project(indices), approximate.project(indices))
        _same_space(exact.zero_on(indices), approximate.zero_on(indices))


@pytest.mark.parametrize("a, b", PAIRS)
def test_join_and_meet_agree(a, b):
    ea, eb = Subspace.span(a), Subspace.span(b)
    fa, fb = FloatSubspace.span(a), FloatSubspace.span(b)
    _same_space(ea.join(eb), fa.join(fb))
    _same_space(ea.meet(eb), fa.meet(fb))
    _same_space(ea.complement(), fa.complement())
    assert fa.contains_space(fa.meet(fb)) and fb.contains_space(fa.meet(fb))


@pytest.mark.parametrize("a, b", PAIRS)
def test_containment_and_orthogonality_agree(a, b):
    ea, fa = Subspace.span(a), FloatSubspace.span(a)
    for v in b + a:
        assert fa.contains([float(x) for x in v]) == ea.contains(v)
    for v in ea.complement().basis + tuple(b):
        assert fa.orthogonal_to([float(x) for x in v]) == ea.orthogonal_to(v)


def test_rank_tolerance_is_the_one_threshold():
    """Below RANK_TOLERANCE (on unit vectors) a direction is dependent; well above, not."""
    near = FloatSubspace.span([(1, 0, 0), (1, RANK_TOLERANCE / 100, 0)])
    far = FloatSubspace.span([(1, 0, 0), (1, RANK_TOLERANCE * 100, 0)])
    assert near.dim == 1 and far.dim == 2
    # scale does not matter: vectors are brought to unit length first
    assert FloatSubspace.span([(1e-9, 0, 0), (0, 1e9, 0)]).dim == 2


def test_singular_gap_separates_clear_from_unclear_decisions():
    assert singular_gap([(1, 0, 0), (0, 1, 0)]) == float("inf")
    assert singular_gap([(1, 2, 3), (2, 4, 6)]) > 1e8          # exact dependence
    assert singular_gap([(1, 0, 0), (1, 1e-9, 0)]) > 1e8        # 1e-9 ≪ tolerance: clear
    # one direction kept at ~1e-7 and one dropped at ~1e-9: a decision near the threshold
    assert singular_gap([(1, 0, 0), (1, 1e-7, 0), (1, 0, 1e-9)]) < 1e4


def test_empty_and_whole_spaces():
    zero = FloatSubspace.zero(N)
    whole = FloatSubspace.span(np.eye(N))
    assert zero.dim == 0 and whole.dim == N
    assert zero.complement().dim == N and whole.complement().dim == 0
    assert whole.meet(whole).dim == N and zero.join(zero).dim == 0
    assert FloatSubspace.span([], 4).dim == 0
    assert zero.project((0, 1)).dim == 0
    with pytest.raises(ValueError):
        FloatSubspace.span([])


@pytest.mark.parametrize("seed", range(40))
def test_split_decides_projection_and_kernel_from_one_rank(seed):
    """Near the tolerance the two parts still add up: dim = dim(project) + dim(zero_on)."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 6))
    basis = rng.standard_normal((k, 6))
    # rotation parts nearly dependent, at sizes around the tolerance
    basis[:, :3] = np.outer(rng.standard_normal(k), rng.standard_normal(3)) + \
        rng.standard_normal((k, 3)) * 10.0 ** rng.uniform(-11, -6)
    space = FloatSubspace.span(basis)
    projection, kernel = space.split((0, 1, 2))
    assert projection.dim + kernel.dim == space.dim
    assert np.array_equal(space.project((0, 1, 2)).basis, projection.basis)
    assert space.zero_on((0, 1, 2)).dim == kernel.dim
    # every kept kernel vector really is a vector of the space, zero on the part
    for row in kernel.basis:
        assert space.contains(np.concatenate([np.zeros(3), row]))


def test_contains_each_decides_as_contains_does():
    """The batched containment test of the POC read-out against the one-by-one test,
    on spaces of every dimension and vectors inside, near and outside them."""
    rng = np.random.default_rng(11)
    for trial in range(60):
        ambient = 3 if trial % 2 else 6
        dim = trial % (ambient + 1)
        basis = rng.normal(size=(dim, ambient))
        space = FloatSubspace.span(basis, ambient)
        inside = rng.normal(size=(3, dim)) @ basis if dim else np.zeros((0, ambient))
        vectors = list(inside) + list(rng.normal(size=(3, ambient)))
        vectors += [v + 1e-9 * rng.normal(size=ambient) for v in inside]
        vectors += [v + 1e-6 * rng.normal(size=ambient) for v in inside]
        assert space.contains_each(vectors) == [space.contains(v) for v in vectors]
    assert FloatSubspace.span([(1, 0, 0)]).contains_each([]) == []
    assert FloatSubspace.span([(1, 0, 0)]).contains_each([(0, 0, 0), (2, 0, 0)]) == [True, True]
