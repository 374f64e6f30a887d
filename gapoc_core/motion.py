"""Finite motion: moving a mechanism away from the pose in its file.

POC sets are non-instantaneous, so the numbers that count are those at a
generic pose reached by finite motion.  Two ways there:

* A serial chain (one branch) is moved **exactly**: every joint turns by a
  rational rotation (a Cayley transform, ``R = I + 2(K + K²)/(1 + |w|²)``)
  or slides by a rational amount, so the pose reached has rational
  coordinates and its POC is read with exact ranks.  An H joint turns by a
  rational rotation and advances by a rational approximation of
  pitch × angle: the pose is generic either way.
* A parallel mechanism must keep its loops closed, which in general needs
  irrational poses: it is moved numerically, a step along a random
  direction of its instantaneous motion (the null space of the loop-closure
  Jacobian) followed by Newton correction, several times.  Ranks at the
  pose reached are read with :data:`gapoc.floating.RANK_TOLERANCE`.

Coordinates for the numerical path are brought to unit scale: the origin at
o′ and lengths divided by the size of the mechanism, so rotations and
translations weigh alike.

Examples
--------
>>> from gapoc.mechanism import Joint, Branch, branch_pairs
>>> chain = Branch("chain", (Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
...                          Joint("R", "R2", axis=(0, 0, 1), point=(1, 0, 0))))
>>> pairs, o = move_serial_exactly(branch_pairs(chain), (2, 0, 0), seed=1)
>>> pairs[0].point == (0, 0, 0) and pairs[1].point != (1, 0, 0)
True
"""

from __future__ import annotations

import random
import threading
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from .errors import MotionError
from .exact import add, dot, scale, sub
from .floating import RANK_TOLERANCE, null_space_rows
from .loop_kinematics import (JointLayout, JointMotions, axis_matrices, cross_rows,
                              joint_layout, joint_motions, joint_twists, loop_jacobian,
                              loop_residual)
from .small_linalg import least_squares

__all__ = [
    "cross_rows",
    "cayley_rotation",
    "move_serial_exactly",
    "FloatPose",
    "float_pose",
    "pose_twists",
    "pose_joints",
    "closure_residual",
    "closure_jacobian",
    "close_loops",
    "project_onto_closure",
    "move_parallel",
    "MOTION_SEED",
    "FARTHEST",
]

#: the seed of every random motion: the same input gives the same answer
MOTION_SEED = 20261213

_NEWTON_TOLERANCE = 1e-12
_NEWTON_ITERATIONS = 60
#: singular values of the closure Jacobian below this share are cut from the
#: Gauss–Newton steps of :func:`project_onto_closure`
_STEP_SHARE = 1e-10
#: a walk's step of length h starts on the closed set, so the closed pose nearest
#: the stepped point lies within h of it and within 2h of the start (triangle
#: inequality): a Newton correction that travels farther has jumped away
#: (along a direction its steps divided by a vanishing singular value), not
#: followed the motion, and is not taken
FARTHEST = 2.0


# --------------------------------------------------------------------------
# exact motion of a serial chain


def cayley_rotation(w):
    """The exact rational rotation ``(I − K)⁻¹(I + K)`` about ``w`` (rows).

    It turns by ``2·atan(|w|)`` about ``w``.

    >>> cayley_rotation((0, 0, 1))[0]
    (Fraction(0, 1), Fraction(-1, 1), Fraction(0, 1))
    """
    w = tuple(Fraction(x) for x in w)
    k = ((0, -w[2], w[1]), (w[2], 0, -w[0]), (-w[1], w[0], 0))
    k2 = tuple(tuple(sum(k[i][m] * k[m][j] for m in range(3)) for j in range(3))
               for i in range(3))
    factor = Fraction(2) / (1 + dot(w, w))
    return tuple(tuple(Fraction(int(i == j)) + factor * (k[i][j] + k2[i][j]) for j in range(3))
                 for i in range(3))


def _rotate(matrix, v):
    return tuple(sum(matrix[i][j] * v[j] for j in range(3)) for i in range(3))


def _compose(first, second):
    """Rigid motions as (R, t); ``first ∘ second`` means apply second, then first."""
    (r1, t1), (r2, t2) = first, second
    r = tuple(tuple(sum(r1[i][m] * r2[m][j] for m in range(3)) for j in range(3))
              for i in range(3))
    return r, add(_rotate(r1, t2), t1)


def _apply(motion, point):
    r, t = motion
    return add(_rotate(r, point), t)


_IDENTITY = (tuple(tuple(Fraction(int(i == j)) for j in range(3)) for i in range(3)),
             (Fraction(0),) * 3)


def _rational_parameter(rng):
    return Fraction(rng.randint(-9, 9) or 5, rng.randint(7, 19))


def _exact_pair_motion(pair, parameter):
    """The rigid motion one pair performs, and the pair as it ends up."""
    if pair.kind == "P":
        return (_IDENTITY[0], scale(parameter, pair.direction)), pair
    if pair.kind == "Pa":
        turn = cayley_rotation(scale(parameter / _norm_hint(pair.direction), pair.direction))
        moved_crank = _rotate(turn, pair.crank)
        return (_IDENTITY[0], sub(moved_crank, pair.crank)), replace(pair, crank=moved_crank)
    turn = cayley_rotation(scale(parameter / _norm_hint(pair.direction), pair.direction))
    shift = sub(pair.point, _rotate(turn, pair.point))
    if pair.kind == "H" and pair.pitch:
        length = float(np.linalg.norm([float(x) for x in pair.direction]))
        angle = 2 * np.arctan(float(parameter) / _norm_hint(pair.direction) * length)
        advance = Fraction(float(pair.pitch) * angle / length).limit_denominator(10**9)
        shift = add(shift, scale(advance, pair.direction))
    return (turn, shift), pair


def _norm_hint(direction):
    """A rational close to |direction|, to keep turning angles moderate."""
    return Fraction(float(np.linalg.norm([float(x) for x in direction]))).limit_denominator(97) \
        or Fraction(1)


def move_serial_exactly(pairs, reference_point, seed: int = MOTION_SEED):
    """Move every pair of a serial chain by a rational amount; exact.

    Returns the pairs at the new pose and the new position of o′.
    """
    rng = random.Random(seed)
    motion = _IDENTITY
    moved = []
    for pair in pairs:
        r, _ = motion
        current = replace(
            pair,
            direction=_rotate(r, pair.direction),
            point=None if pair.point is None else _apply(motion, pair.point),
            crank=None if pair.crank is None else _rotate(r, pair.crank),
        )
        own, current = _exact_pair_motion(current, _rational_parameter(rng))
        moved.append(current)
        motion = _compose(own, motion)
    return tuple(moved), _apply(motion, tuple(Fraction(x) for x in reference_point))


# --------------------------------------------------------------------------
# numerical motion of a parallel mechanism


@dataclass(frozen=True)
class FloatPose:
    """A parallel mechanism in unit-scale float coordinates, o′ at the origin.

    ``home`` holds, per branch, the pairs at the pose of the file as tuples
    ``(kind, direction, point_or_crank, pitch, turn)`` (``turn``: the matrices
    ``K`` and ``K²`` of the axis for the Rodrigues formula, made once; None for
    a P); ``angles`` the joint variables reached (one array per branch, zero
    at the file's pose).
    """

    home: tuple
    angles: tuple
    scale: float


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def float_pose(branches_pairs, reference_point, scale_length: float) -> FloatPose:
    """The float home pose of a mechanism's pairs (per branch)."""
    origin = np.array([float(x) for x in reference_point])
    home = []
    for pairs in branches_pairs:
        entries = []
        for pair in pairs:
            direction = _unit([float(x) for x in pair.direction])
            if pair.kind == "Pa":
                extra = np.array([float(x) for x in pair.crank]) / scale_length
            elif pair.kind == "P":
                extra = None
            else:
                extra = (np.array([float(x) for x in pair.point]) - origin) / scale_length
            turn = None if pair.kind == "P" else axis_matrices(direction)
            entries.append((pair.kind, direction, extra, float(pair.pitch) / scale_length, turn))
        home.append(tuple(entries))
    angles = tuple(np.zeros(len(b)) for b in home)
    return FloatPose(tuple(home), angles, scale_length)


#: the layouts of the latest homes (:func:`_layout`): a walk asks for one home many times
_LAYOUTS = {}
_LAYOUTS_KEPT = 16
_LAYOUTS_LOCK = threading.Lock()     # a dask worker may walk in several threads


def _layout(home) -> JointLayout:
    """The joint arrays of a pose's ``home``, laid out once per home."""
    with _LAYOUTS_LOCK:
        kept = _LAYOUTS.get(id(home))
        if kept is not None and kept[0] is home:
            return kept[1]
    layout = joint_layout(home)
    with _LAYOUTS_LOCK:
        if len(_LAYOUTS) >= _LAYOUTS_KEPT:
            _LAYOUTS.pop(next(iter(_LAYOUTS)))
        _LAYOUTS[id(home)] = (home, layout)      # the home is kept too: its id stays its own
    return layout


#: the joint motions of the latest poses closed by Newton (:func:`close_loops` found them
#: there), which the walk, the twists and the Jacobian of that pose ask for next
_STATES = {}
_STATES_KEPT = 16


def _remember(pose, state):
    for array in state:         # shared from now on: read only
        array.flags.writeable = False
    with _LAYOUTS_LOCK:
        if len(_STATES) >= _STATES_KEPT:
            _STATES.pop(next(iter(_STATES)))
        _STATES[id(pose)] = (pose, state)       # the pose is kept too: its id stays its own


def _motions(pose):
    """``(layout, joint motions)`` of ``pose`` at its angles."""
    layout = _layout(pose.home)
    with _LAYOUTS_LOCK:
        kept = _STATES.get(id(pose))
    if kept is not None and kept[0] is pose:
        return layout, kept[1]
    return layout, joint_motions(layout, np.concatenate(pose.angles))


def pose_joints(pose: FloatPose) -> JointMotions:
    """Every joint's current direction and place (R or H point, Pa crank) and every
    branch's platform motion, as arrays (:class:`gapoc.loop_kinematics.JointMotions`;
    joints in the order of the flat joint vector)."""
    return _motions(pose)[1]


def pose_twists(pose: FloatPose):
    """Per branch: the twist rows at the current pose, measured at the moved o′.

    Also returns, per branch, the current pair geometry ``(kind, direction,
    point_or_crank, pitch)`` and the platform motion ``(R, t)``.
    """
    layout, state = _motions(pose)
    twists = joint_twists(layout, state)
    out = []
    for b, (start, stop) in enumerate(zip(layout.offsets, layout.offsets[1:])):
        current = [(kind, state.direction[i], None if kind == "P" else state.place[i],
                    float(layout.pitch[i]) if kind in ("R", "H") else 0.0)
                   for i, kind in zip(range(start, stop), layout.kinds[start:stop])]
        out.append((twists[start:stop], current, (state.rotation[b], state.translation[b])))
    return out


def closure_residual(pose: FloatPose) -> np.ndarray:
    """Stacked loop errors ``(log(R₁Rᵦᵀ), t₁ − tᵦ)`` for every branch b ≥ 2."""
    return loop_residual(_motions(pose)[1])


def closure_jacobian(pose: FloatPose) -> np.ndarray:
    """The Jacobian of :func:`closure_residual` in the joint variables."""
    return loop_jacobian(*_motions(pose))


def _with_angles(pose, flat):
    sizes = [len(a) for a in pose.angles]
    split = np.split(np.asarray(flat, dtype=float), np.cumsum(sizes)[:-1])
    return replace(pose, angles=tuple(split))


def close_loops(pose: FloatPose, share=None) -> FloatPose:
    """Newton correction (minimum-norm least-squares steps) onto closed loops.

    ``share``: singular values of the closure Jacobian below this share of
    the largest are not stepped along (``None``: only those at rounding
    level, numpy's default).  Where the Jacobian loses rank on the closed set
    (a constraint singularity) Newton converges only linearly and the
    default steps divide by vanishing singular values; :func:`move_parallel`
    then retries with the rank tolerance.
    """
    flat = np.concatenate(pose.angles)
    layout = _layout(pose.home)
    for _ in range(_NEWTON_ITERATIONS):
        state = joint_motions(layout, flat)
        residual = loop_residual(state)
        if np.linalg.norm(residual) < _NEWTON_TOLERANCE:
            closed = _with_angles(pose, flat)
            _remember(closed, state)    # its angles joined again are ``flat``: the same state
            return closed
        step = least_squares(loop_jacobian(layout, state), -residual, share)
        flat = flat + step
        if not np.all(np.isfinite(flat)):
            break
    raise MotionError("Newton correction did not close the loops")


def project_onto_closure(pose: FloatPose, flat, tolerance: float = 1e-15,
                         iterations: int = 100, share: float = _STEP_SHARE):
    """Gauss–Newton (minimum-norm steps) from the joint values ``flat`` onto closed loops.

    Unlike :func:`close_loops` it never raises: it stops when the residual
    is below ``tolerance`` or has stopped shrinking (at a constraint
    singularity the convergence is only linear), and returns
    ``(flat, residual_norm)`` for the caller to judge.
    """
    flat = np.asarray(flat, dtype=float).copy()
    layout = _layout(pose.home)
    best, stalled = float("inf"), 0
    for _ in range(iterations):
        state = joint_motions(layout, flat)
        residual = loop_residual(state)
        norm = float(np.linalg.norm(residual))
        if norm < tolerance:
            return flat, norm
        stalled = stalled + 1 if norm > 0.9 * best else 0
        if stalled >= 3 or not np.isfinite(norm):
            break
        best = min(best, norm)
        # directions with singular values below this share are not stepped along:
        # near a rank drop they would send the step far off
        step = least_squares(loop_jacobian(layout, state), -residual, share)
        flat = flat + step
    current = loop_residual(joint_motions(layout, flat))
    return flat, float(np.linalg.norm(current))


def _follow(pose, start, size, direction):
    """The closed pose a walk's step of ``size`` along ``direction`` reaches, or None.

    Newton's correction must stay within :data:`FARTHEST` × ``size`` of the
    start; if the plain correction fails or jumps farther, it is tried again
    with the singular values below the rank tolerance cut from its steps.
    """
    for share in (None, RANK_TOLERANCE):
        try:
            candidate = close_loops(_with_angles(pose, start + size * direction), share)
        except MotionError:
            continue
        if np.linalg.norm(np.concatenate(candidate.angles) - start) <= FARTHEST * size:
            return candidate
    return None


def move_parallel(pose: FloatPose, steps: int = 4, step_size: float = 0.35,
                  seed: int = MOTION_SEED):
    """Walk a closed parallel mechanism along random directions of its motion.

    Returns ``(pose, moved)``: ``moved`` is False when no direction of the
    instantaneous motion could be followed by finite motion (a rigid
    structure, or one mobile only to first order).  A step is followed when
    its closed pose lies at least a tenth of the step and at most
    :data:`FARTHEST` steps from the start; otherwise a new direction is
    drawn and the step halved.
    """
    rng = np.random.default_rng(seed)
    moved = False
    for _ in range(steps):
        tangent = null_space_rows(closure_jacobian(pose))
        if tangent.shape[0] == 0:
            break
        start = np.concatenate(pose.angles)
        advanced = False
        size = step_size
        for _attempt in range(6):
            direction = rng.standard_normal(tangent.shape[0]) @ tangent
            direction /= np.linalg.norm(direction)
            candidate = _follow(pose, start, size, direction)
            if candidate is None:
                size /= 2
                continue
            travelled = np.linalg.norm(np.concatenate(candidate.angles) - start)
            if travelled > 0.1 * size:
                pose, advanced = candidate, True
                break
            size /= 2
        if not advanced:
            break
        moved = True
    return pose, moved
