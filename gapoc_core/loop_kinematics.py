"""Loop-closure kinematics of a parallel mechanism in floats, every branch at once.

The walks of :mod:`gapoc.motion` ask, at every Newton step, where each joint
axis has moved and where each branch puts the platform.  A pose's joints are
laid out once (:func:`joint_layout`) as flat arrays in the order of the flat
joint vector (branch after branch); :func:`joint_motions` then moves every
joint of every branch in one pass: the Rodrigues turns of all joints in one
product, and one batched product per position along the legs (the motion of
a joint depends on the joints before it in its own branch only).  The
arithmetic is the per-joint formula's: a joint's own motion ``(R, t)``
composed after the motion of the joints before it.

Examples
--------
Two RR legs of a planar loop, o′ at the origin.  Joint values are measured
from the home pose, where every branch leaves the platform in place; turning
the first joint of the second leg alone (its axis 2 from o′) opens the loop by
that turn and the move of o′ it makes:

>>> z = np.array([0.0, 0.0, 1.0])
>>> leg = lambda x: (("R", z, np.array([x, 0.0, 0.0]), 0.0),
...                  ("R", z, np.array([x + 1.0, 1.0, 0.0]), 0.0))
>>> layout = joint_layout((leg(0.0), leg(2.0)))
>>> float(np.linalg.norm(loop_residual(joint_motions(layout, np.zeros(4)))))
0.0
>>> state = joint_motions(layout, [0.0, 0.0, 0.1, 0.0])
>>> loop_residual(state).round(6).tolist()
[0.0, 0.0, -0.1, -0.009992, 0.199667, 0.0]
>>> loop_jacobian(layout, state).shape
(6, 4)
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

__all__ = ["JointLayout", "JointMotions", "axis_matrices", "joint_layout", "joint_motions",
           "joint_twists", "loop_residual", "loop_jacobian", "rotation_logs", "cross_rows"]

_EYE3 = np.eye(3)
_EYE3.flags.writeable = False     # shared: every use makes a new array


def axis_matrices(axis):
    """``(K, K²)`` of a unit axis: the Rodrigues rotation by θ is ``I + sin θ K + (1 − cos θ) K²``."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return k, k @ k


class JointLayout(NamedTuple):
    """A pose's joints as arrays, laid out once.

    Per joint, in the order of the flat joint vector (branch after branch):
    ``kinds`` (the joint letters), ``rotating`` (R or H: the joint turns the links
    after it), ``crank`` (Pa: the joint translates along a turning crank),
    ``pitch``, ``branch`` (its branch) and ``offsets`` (where each branch's joints
    start).  For the motion pass, per slot of a ``(branches, longest leg)`` grid
    flattened row by row (a shorter leg padded with joints that do nothing):
    ``slots`` (the slot of each joint), ``direction``, ``extra`` (the point of an R
    or H axis, a Pa crank, zero for a P) at the home pose, ``k`` and ``kk`` (the
    matrices K and K² of the axis, zero for a P), ``sign`` and ``linear`` (the
    joint's own translation is ``sign·(extra − R·extra) + linear·θ·direction``),
    ``turns_links`` (R or H, shaped to pick whole matrices), ``cranked`` (Pa, shaped
    to pick rows), ``shift`` (1.0 where a slot's place is moved by the translation
    before it: R or H) and ``shape``; ``start``: the identity rotation of every branch;
    ``padded``: whether some slot holds no joint (legs of different lengths).
    """

    kinds: tuple
    rotating: np.ndarray
    crank: np.ndarray
    pitch: np.ndarray
    branch: np.ndarray
    offsets: tuple
    slots: np.ndarray
    direction: np.ndarray
    extra: np.ndarray
    k: np.ndarray
    kk: np.ndarray
    sign: np.ndarray
    linear: np.ndarray
    turns_links: np.ndarray
    cranked: np.ndarray
    shift: np.ndarray
    shape: tuple
    start: np.ndarray
    padded: bool


class JointMotions(NamedTuple):
    """The joints at one set of joint values: per joint its direction and its place
    (the point of an R or H axis, the turned crank of a Pa, unused for a P); per branch
    the platform motion ``(rotation, translation)``."""

    direction: np.ndarray
    place: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray


def joint_layout(home) -> JointLayout:
    """The arrays of ``home``: per branch, entries ``(kind, direction,
    point_or_crank, pitch[, turn])`` (the entries of :class:`gapoc.motion.FloatPose`;
    ``turn``, the axis's ``(K, K²)`` of :func:`axis_matrices`, is made here when an entry
    has none)."""
    entries = [e for branch in home for e in branch]
    kinds = tuple(e[0] for e in entries)
    rotating = np.array([kind in ("R", "H") for kind in kinds], dtype=bool)
    crank = np.array([kind == "Pa" for kind in kinds], dtype=bool)
    pitch = np.array([float(e[3]) for e in entries])
    branch = np.array([b for b, leg in enumerate(home) for _ in leg], dtype=int)
    offsets = tuple(int(x) for x in np.cumsum([0] + [len(leg) for leg in home]))
    longest = max((len(leg) for leg in home), default=0)
    slots = np.array([b * longest + j for b, leg in enumerate(home) for j in range(len(leg))],
                     dtype=int)
    size = len(home) * longest
    direction, extra = np.zeros((size, 3)), np.zeros((size, 3))
    k, kk = np.zeros((size, 3, 3)), np.zeros((size, 3, 3))
    sign, linear = np.zeros(size), np.zeros(size)
    for slot, entry in zip(slots, entries):
        kind, d = entry[0], np.asarray(entry[1], dtype=float)
        direction[slot] = d
        linear[slot] = 1.0 if kind == "P" else float(entry[3]) if kind == "H" else 0.0
        if kind == "P":
            continue
        extra[slot] = entry[2]
        sign[slot] = -1.0 if kind == "Pa" else 1.0
        k[slot], kk[slot] = entry[4] if len(entry) > 4 and entry[4] is not None \
            else axis_matrices(d)
    turns_links, cranked = np.zeros(size, dtype=bool), np.zeros(size, dtype=bool)
    turns_links[slots], cranked[slots] = rotating, crank
    shift = turns_links.reshape(len(home), longest, 1).astype(float)
    start = np.broadcast_to(_EYE3, (len(home), 3, 3))
    return JointLayout(kinds, rotating, crank, pitch, branch, offsets, slots, direction, extra,
                       k, kk, sign, linear, turns_links[:, None, None], cranked[:, None], shift,
                       (len(home), longest), start, len(slots) < size)


def joint_motions(layout: JointLayout, flat) -> JointMotions:
    """Every joint and every branch's platform motion at the joint values ``flat``.

    Each slot carries three vectors through the motion of the joints before it:
    its direction, its point (R, H) or turned crank (Pa) and its own translation;
    one product per position along the legs moves those of every branch there,
    and one more composes each branch's rotation with the slot's own.  Every
    product is the per-joint formula's own (matrix by vector, matrix by matrix),
    so the numbers are its numbers to the last bit.
    """
    count, longest = layout.shape
    if layout.padded:
        angle = np.zeros(count * longest)
        angle[layout.slots] = flat
    else:
        angle = np.asarray(flat, dtype=float)
    turns = _EYE3 + np.sin(angle)[:, None, None] * layout.k + \
        (1 - np.cos(angle))[:, None, None] * layout.kk
    turned = (turns @ layout.extra[:, :, None])[:, :, 0]
    vectors = np.empty((count * longest, 3, 3, 1))
    vectors[:, 0, :, 0] = layout.direction
    vectors[:, 1, :, 0] = np.where(layout.cranked, turned, layout.extra)
    vectors[:, 2, :, 0] = layout.sign[:, None] * (layout.extra - turned) + \
        (layout.linear * angle)[:, None] * layout.direction
    vectors = vectors.reshape(count, longest, 3, 3, 1)
    own = np.where(layout.turns_links, turns, _EYE3).reshape(count, longest, 3, 3)
    shift, rotation = layout.shift, layout.start
    translation = np.zeros((count, 3))
    direction, place = np.empty((count, longest, 3)), np.empty((count, longest, 3))
    for j in range(longest):
        moved = rotation[:, None] @ vectors[:, j]
        direction[:, j] = moved[:, 0, :, 0]
        place[:, j] = moved[:, 1, :, 0] + shift[:, j] * translation
        translation = moved[:, 2, :, 0] + translation
        rotation = rotation @ own[:, j]
    direction, place = direction.reshape(-1, 3), place.reshape(-1, 3)
    if layout.padded:
        direction, place = direction[layout.slots], place[layout.slots]
    return JointMotions(direction, place, rotation, translation)


def cross_rows(a, b):
    """``np.cross(a, b)`` of 3-vectors or rows of them (broadcast), the same products and
    differences, without its overhead (``moveaxis`` on every call).

    >>> rows, b = np.array([[0.3, -1.7, 2.9], [1.0, 2.0, 3.0]]), np.array([1.1, 0.25, -4.0])
    >>> bool(np.array_equal(cross_rows(rows, b), np.cross(rows, b)))
    True
    """
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def joint_twists(layout: JointLayout, state: JointMotions, own: bool = False) -> np.ndarray:
    """The twist of every joint (rows ``(ω, v)``), measured at the moved o′: where branch 1
    puts it, or with ``own`` where the joint's own branch does (the two agree on closed
    loops; the Jacobian of an open one measures each branch at its own)."""
    d, place = state.direction, state.place
    origin = state.translation[layout.branch] if own else state.translation[0]
    # one cross product for both: a Pa's d × crank is (−crank) × d, to the last bit
    crossed = cross_rows(np.where(layout.crank[:, None], -place, place - origin), d)
    rows = np.zeros((len(d), 6))
    rows[:, :3] = np.where(layout.rotating[:, None], d, 0.0)
    rows[:, 3:] = np.where(layout.rotating[:, None], crossed + layout.pitch[:, None] * d,
                           np.where(layout.crank[:, None], crossed, d))
    return rows


def rotation_logs(matrices) -> np.ndarray:
    """The rotation vectors (axis × angle) of a stack of rotation matrices.

    >>> quarter = np.array([[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]])
    >>> bool(np.allclose(rotation_logs(quarter), [[0, 0, np.pi / 2]]))
    True
    """
    entries = np.asarray(matrices).tolist()
    # numpy's arccos, not math.acos: they differ in the last bit, and the walks are numpy's
    angles = np.arccos([min(1.0, max(-1.0, (r[0][0] + r[1][1] + r[2][2] - 1) / 2))
                        for r in entries]).tolist()
    logs = []
    for ((_, r01, r02), (r10, _, r12), (r20, r21, _)), angle in zip(entries, angles):
        skew = (r21 - r12, r02 - r20, r10 - r01)
        if angle < 1e-8:
            logs.append([x / 2 for x in skew])
        else:
            logs.append([x * angle / (2 * math.sin(angle)) for x in skew])
    return np.array(logs).reshape(-1, 3)


def loop_residual(state: JointMotions) -> np.ndarray:
    """Stacked loop errors ``(log(R₁Rᵦᵀ), t₁ − tᵦ)`` for every branch b ≥ 2."""
    rotation, translation = state.rotation, state.translation
    if len(rotation) < 2:
        return np.zeros(0)
    logs = rotation_logs(rotation[0] @ rotation[1:].transpose(0, 2, 1))
    return np.concatenate([logs, translation[0] - translation[1:]], axis=1).ravel()


def loop_jacobian(layout: JointLayout, state: JointMotions) -> np.ndarray:
    """The Jacobian of :func:`loop_residual` in the joint values."""
    offsets = layout.offsets
    twists = joint_twists(layout, state, own=True)
    jacobian = np.zeros((6 * (len(offsets) - 2), offsets[-1]))
    first = twists[offsets[0]:offsets[1]].T
    for b in range(1, len(offsets) - 1):
        rows = slice(6 * (b - 1), 6 * b)
        jacobian[rows, offsets[0]:offsets[1]] = first
        jacobian[rows, offsets[b]:offsets[b + 1]] = -twists[offsets[b]:offsets[b + 1]].T
    return jacobian
