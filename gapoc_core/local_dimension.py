"""The local dimension of the constraint variety at a pose reached by finite motion.

A parallel mechanism's joint values ``q`` move on the variety ``V = {q :
closure_residual(q) = 0}``.  Counting (Yang's formula, the null space of the
closure Jacobian ``J``) gives the **first-order** mobility ``m = n − rank J``:
the dimension of the Zariski tangent space.  The **finite** mobility is the
local dimension ``d`` of ``V`` itself.  The two differ at a *constraint
singularity*, where ``J`` loses rank although no finite motion follows
(``d < m``); when the loss persists along the motion no generic pose can
cure it, and counting alone answers wrongly.

:func:`local_dimension` decides ``d``:

* When ``J`` has full row rank the implicit function theorem gives ``V`` as
  a manifold of dimension ``m``: nothing to sample.
* Otherwise (over-constrained loops) ``V`` is **sampled**, after the local
  dimension test of numerical algebraic geometry (Bates, Hauenstein,
  Peterson, Sommese): ``m + 2`` random directions of the first-order
  motion, each taken to a small distance ``ε`` and projected back onto
  ``V`` by Gauss–Newton (:func:`gapoc.motion.project_onto_closure`), at two
  scales ``ε``, from the pose brought onto ``V`` first (where Gauss–Newton
  stalled short of it, by Newton on the deflated system below: see
  ``_onto_variety``).  Divided by ``ε`` the displacements keep a singular value
  of order one along every direction that ``V`` really has, while
  directions that exist only to first order are pulled back (they fall to
  the level of the projection's accuracy) and curvature gives singular
  values proportional to ``ε``.  ``d`` counts the singular values that
  keep their size from one scale to the next.  A projection that lands
  farther than :data:`gapoc.motion.FARTHEST` × ``ε`` from the pose has
  jumped (Gauss–Newton divided by a vanishing singular value) and is tried
  again with the rank tolerance cut from its steps, or left out.
* Where ``d < m`` the tangent space of ``V`` is computed exactly enough for
  the POC read-out by one step of isosingular deflation (Hauenstein and
  Wampler): a tangent ``t`` must keep the rank of ``J``, so with ``W`` the
  left and ``Z`` the right null space of ``J``, ``Wᵀ (D_t J) Z = 0``, a
  linear condition on ``t ∈ span Z``.  Its solution space must have the
  sampled dimension ``d``; if not, the answer is marked unclear.

References
----------
D. J. Bates, J. D. Hauenstein, C. Peterson, A. J. Sommese, "A numerical
local dimension test for points on the solution set of a system of
polynomial equations", SIAM J. Numer. Anal. 47 (2009) 3608–3623.
J. D. Hauenstein, C. W. Wampler, "Isosingular sets and deflation", Found.
Comput. Math. 13 (2013) 371–403.

Examples
--------
A planar four-bar is over-constrained as a spatial loop (six equations,
four joints, rank three): the sampled variety has dimension one.

>>> from gapoc.mechanism import Joint, Branch, branch_pairs
>>> from gapoc.motion import float_pose
>>> z = (0, 0, 1)
>>> legs = [Branch("a", (Joint("R", "A", axis=z, point=(0, 0, 0)),
...                      Joint("R", "B", axis=z, point=(1, 2, 0)))),
...         Branch("b", (Joint("R", "D", axis=z, point=(4, 0, 0)),
...                      Joint("R", "C", axis=z, point=(3, 3, 0))))]
>>> pose = float_pose([branch_pairs(b) for b in legs], (2, 5, 0), 5.0)
>>> found = local_dimension(pose)
>>> found.first_order, found.dimension, found.method, found.clear
(1, 1, 'sampled', True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .floating import RANK_TOLERANCE
from .motion import (FARTHEST, MOTION_SEED, FloatPose, closure_jacobian, closure_residual,
                     project_onto_closure)
from .small_linalg import least_squares, singular_values, svd

__all__ = ["SCALES", "SINGULAR_SHARE", "LocalDimension", "local_dimension", "jacobian_rank"]

#: the two distances (unit-scale joint values) at which the variety is sampled
SCALES = (1e-2, 1e-3)
#: a singular value that keeps at least this share of its size from the larger
#: scale to the smaller one, and at most its inverse, scales like ε (a real
#: direction, share 1); curvature keeps only ε_small / ε_large = 0.1 of it, a
#: pulled-back direction even less, and a projection that stops at a fixed
#: distance off the variety (a residual just below ``_CLOSED``) gains
#: ε_large / ε_small = 10: the same factor the other way
_KEPT_SHARE = 0.5
#: the share below which, or above whose inverse, a singular value clearly does
#: not keep its size
_LOST_SHARE = 0.25
#: below this fraction of the largest, a sampled singular value is projection noise
_NOISE = 1e-3
#: samples beyond the first-order dimension
_EXTRA = 2
#: a projected sample counts when its loop residual is below this
_CLOSED = 1e-10
#: finite-difference step for the directional derivatives of ``J``
_STEP = 1e-5
#: Near a constraint singularity Newton converges only linearly and a pose is
#: known to about the square root of the residual it reached; a singular value of
#: ``J`` below this share of the largest is then not a reliable rank: the
#: variety is sampled instead.  Derived from the one rank tolerance.
SINGULAR_SHARE = float(np.sqrt(RANK_TOLERANCE))


@dataclass(frozen=True)
class LocalDimension:
    """The first-order and the finite mobility of a closed pose, and how they were found.

    ``tangent`` holds orthonormal rows spanning the tangent space of the
    variety in joint space (``dimension`` rows) at ``pose``, the closed pose
    the answer belongs to (the given one refined onto the variety);
    ``shares`` the ratios of the
    sampled singular values from the larger to the smaller scale (empty
    when nothing was sampled); ``clear`` is False when a ratio fell between
    the two shares or the deflated tangent space disagreed with the count.
    """

    first_order: int
    dimension: int
    tangent: np.ndarray
    method: str
    clear: bool
    shares: tuple = ()
    pose: FloatPose | None = None

    @property
    def constraint_singular(self) -> bool:
        return self.dimension < self.first_order


def jacobian_rank(jacobian: np.ndarray, share: float = RANK_TOLERANCE):
    """``(rank, s, u, vt)`` of a closure Jacobian: singular values above ``share`` × max(1, σ₁)."""
    u, s, vt = svd(jacobian, full_matrices=True)
    rank = int(np.sum(s > share * max(1.0, s[0] if s.size else 1.0)))
    return rank, s, u, vt


def _project(pose, start, point, scale):
    """The projection of ``point`` (``scale`` from ``start``) onto the variety, or None.

    The closed point nearest ``point`` lies within ``FARTHEST × scale`` of
    ``start``; a projection that lands farther has jumped (its steps divided
    by a vanishing singular value) and is tried again with the singular
    values below the rank tolerance cut from its steps.
    """
    for share in (None, RANK_TOLERANCE):
        flat, residual = project_onto_closure(pose, point) if share is None else \
            project_onto_closure(pose, point, share=share)
        if residual < _CLOSED and np.linalg.norm(flat - start) <= FARTHEST * scale:
            return flat
    return None


def _sample(pose, start, directions, scale):
    """Displacements / scale of the directions projected back onto the variety."""
    rows, closed = [], 0
    for direction in directions:
        flat = _project(pose, start, start + scale * direction, scale)
        if flat is not None:
            rows.append((flat - start) / scale)
            closed += 1
    return np.array(rows).reshape(-1, start.size), closed


def _count(large, small):
    """The dimension both scales show, the shares, and whether the count is clear.

    A direction counts where its share lies between :data:`_KEPT_SHARE` and its
    inverse; the count is clear where every other share lies outside
    :data:`_LOST_SHARE` and its inverse (or its value is noise).
    """
    s_large = singular_values(large)
    s_small = singular_values(small)
    top = max(s_small[0] if s_small.size else 0.0, 1e-300)
    size = min(s_large.size, s_small.size)
    shares = tuple(float(s_small[k] / max(s_large[k], 1e-300)) for k in range(size))
    kept = [s_small[k] > _NOISE * top and _KEPT_SHARE <= shares[k] <= 1 / _KEPT_SHARE
            for k in range(size)]
    dimension = int(sum(kept))
    clear = all(kept[k] or not _LOST_SHARE < shares[k] < 1 / _LOST_SHARE
                or s_small[k] <= _NOISE * top
                for k in range(size)) and kept == sorted(kept, reverse=True)
    return dimension, shares, clear


def _jacobian_at(pose, flat):
    return closure_jacobian(_at(pose, flat))


def _schur(jacobian, frame):
    """The Schur complement of ``J`` in the fixed frame: zero iff rank J = ρ nearby."""
    x, y, w, z = frame
    pivot = x.T @ jacobian @ y
    return (w.T @ jacobian @ z - w.T @ jacobian @ y @ np.linalg.solve(pivot, x.T @ jacobian @ z))


def _deflated_system(pose, flat, frame):
    """Residual and Jacobian of ``[closure; Schur complement]`` (isosingular deflation)."""
    residual = closure_residual(_at(pose, flat))
    jacobian = _jacobian_at(pose, flat)
    extra = _schur(jacobian, frame).ravel()
    columns = []
    for k in range(flat.size):
        step = np.zeros_like(flat)
        step[k] = _STEP
        plus = _schur(_jacobian_at(pose, flat + step), frame).ravel()
        minus = _schur(_jacobian_at(pose, flat - step), frame).ravel()
        columns.append((plus - minus) / (2 * _STEP))
    return (np.concatenate([residual, extra]),
            np.vstack([jacobian, np.array(columns).T]))


def _frame(rank, u, vt):
    """The fixed frame of :func:`_schur` from the SVD of ``J`` and its rank."""
    return (u[:, :rank], vt[:rank].T, u[:, rank:], vt[rank:].T)


def _deflated_newton(pose, flat, frame):
    """Newton on the deflated system from ``flat``: its best iterate and residual norm.

    The deflated system has a simple solution where the closure alone has a
    multiple one, so Newton converges quadratically again.
    """
    best, best_norm = flat, float("inf")
    for _ in range(8):
        values, jacobian = _deflated_system(pose, flat, frame)
        norm = float(np.linalg.norm(values))
        if norm < best_norm:
            best, best_norm = flat, norm
        if norm < 1e-14 or norm > 10 * best_norm:
            break
        # the tangent directions have (finite-difference) zero singular values: cut them
        step = least_squares(jacobian, -values, RANK_TOLERANCE)
        flat = flat + step
    return best, best_norm


def _deflate(pose, flat, rank, u, vt):
    """A pose on the variety to rounding (:func:`_deflated_newton`), and its tangent.

    The deflated Jacobian's null space is the tangent space of the variety.
    """
    frame = _frame(rank, u, vt)
    flat, _ = _deflated_newton(pose, flat, frame)
    values, jacobian = _deflated_system(pose, flat, frame)
    kept, _, _, null = jacobian_rank(jacobian, SINGULAR_SHARE)
    return _at(pose, flat), null[kept:], float(np.linalg.norm(values))


def _onto_variety(pose, start):
    """The pose refined onto the variety before it is counted and sampled.

    Returns the pose, its joint values and ``(rank, s, u, vt)`` of its closure
    Jacobian read at :data:`SINGULAR_SHARE`.  Gauss–Newton on the closure
    alone (:func:`project_onto_closure`) converges only linearly where the
    rank drop persists along the variety: it stalls a distance δ off it with
    a residual r of order δ² (1e-13 for δ of some 1e-7), and the singular
    values that vanish on the variety stay of order δ, near the rank
    tolerance, so that the first-order count (read at the rank tolerance)
    and the samples (taken along the null space at :data:`SINGULAR_SHARE`)
    see different ranks.  Where every singular value dropped at
    :data:`SINGULAR_SHARE` is within what the pose resolves (below √r, see
    there) and one lies above the rank tolerance, Newton on the deflated
    system brings the pose onto the variety; its pose is taken where it
    closes that system to :data:`_CLOSED`.  A singular value above √r is
    the pose's own (a pose near a singularity, closed to rounding): the
    deflation would pull the pose onto the singularity, and is not tried.
    """
    start, residual = project_onto_closure(pose, start)
    pose = _at(pose, start)
    rank, s, u, vt = jacobian_rank(closure_jacobian(pose), SINGULAR_SHARE)
    top, dropped = max(1.0, s[0]), s[rank:]
    unresolved = np.any(dropped > RANK_TOLERANCE * top)
    if not unresolved or np.any(dropped > np.sqrt(residual) * top):
        return pose, start, (rank, s, u, vt)
    refined, closed = _deflated_newton(pose, start, _frame(rank, u, vt))
    if closed > _CLOSED:
        return pose, start, (rank, s, u, vt)
    pose = _at(pose, refined)
    return pose, refined, jacobian_rank(closure_jacobian(pose), SINGULAR_SHARE)


def _at(pose, flat):
    sizes = [len(a) for a in pose.angles]
    split = np.split(np.asarray(flat, dtype=float), np.cumsum(sizes)[:-1])
    return FloatPose(pose.home, tuple(split), pose.scale)


def local_dimension(pose: FloatPose, *, scales=SCALES, seed: int = MOTION_SEED,
                    jacobian=None) -> LocalDimension:
    """First-order and finite mobility at a closed pose (see the module text).

    ``jacobian`` may pass the closure Jacobian at ``pose`` when the caller
    has it already.
    """
    if jacobian is None:
        jacobian = closure_jacobian(pose)
    start = np.concatenate(pose.angles)
    n = start.size
    if jacobian.size == 0:
        return LocalDimension(n, n, np.eye(n), "no loop", True, (), pose)
    rank, s, u, vt = jacobian_rank(jacobian)
    firm = int(np.sum(s > SINGULAR_SHARE * max(1.0, s[0])))
    if firm == jacobian.shape[0] or n == rank:
        # full row rank with a clear margin: the implicit function theorem
        return LocalDimension(n - rank, n - rank, vt[rank:], "full-rank closure Jacobian",
                              True, (), pose)
    pose, start, (rank, s, u, vt) = _onto_variety(pose, start)
    first_order = n - rank
    kernel = vt[rank:]
    rng = np.random.default_rng(seed)
    weights = rng.standard_normal((first_order + _EXTRA, first_order))
    directions = weights @ kernel
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    large, _ = _sample(pose, start, directions, scales[0])
    small, closed = _sample(pose, start, directions, scales[1])
    if closed < first_order + 1 or large.shape[0] < first_order + 1:
        # too few samples could be brought back: nothing certain to report
        return LocalDimension(first_order, first_order, kernel, "sampled", False, (), pose)
    dimension, shares, clear = _count(large, small)
    if dimension == first_order:
        return LocalDimension(first_order, dimension, kernel, "sampled", clear, shares, pose)
    refined, tangent, residual = _deflate(pose, start, rank, u, vt)
    if tangent.shape[0] != dimension or residual > _CLOSED:
        # the deflated space disagrees with the count: read the sampled directions
        _, _, sample_vt = svd(small)
        return LocalDimension(first_order, dimension, sample_vt[:dimension],
                              "sampled (tangent from the samples)", False, shares, pose)
    return LocalDimension(first_order, dimension, tangent, "sampled, deflated tangent",
                          clear, shares, refined)
