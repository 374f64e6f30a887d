"""Generic instances of branch patterns, and the persistence of their relations.

:func:`build_branch` gives a branch with small exact integer geometry that
honours every relation of its pattern and, checked exactly, no other
relation of the vocabulary (the notation's builder and check).
:func:`relations_after_motion` moves the branch by exact finite motion of its
own joints and says which relations survive.

Examples
--------
>>> import random
>>> from gapoc.axis_pattern import AxisPattern
>>> rrr = AxisPattern(("R", "R", "R"), (0, 0, 0), frozenset(), (), ())
>>> branch = build_branch(rrr, random.Random(1))
>>> [j.type for j in branch.joints], len({j.axis for j in branch.joints})
(['R', 'R', 'R'], 1)
>>> relations_after_motion(rrr, branch)["parallel"]
True
"""

from __future__ import annotations

import random
from dataclasses import replace
from fractions import Fraction
from itertools import combinations

from gapoc.exact import cross, dot, is_zero, sub
from gapoc.mechanism import Branch, branch_pairs
from gapoc.motion import move_serial_exactly

__all__ = ["build_branch", "relations_hold", "relations_after_motion",
           "relations_after_float_motion", "relations_broken_by_float_motion",
           "relations_broken_each"]


def build_branch(pattern, rng: random.Random, *, branch_number: int | None = None,
                 name: str = "chain") -> Branch | None:
    """A generic instance of ``pattern`` as a :class:`~gapoc.mechanism.Branch`.

    The notation's one builder (:func:`gapoc.generic_builder.build_mechanism`)
    on the pattern's branch (:meth:`~gapoc.axis_pattern.AxisPattern.as_branch`),
    seeded from ``rng``: every relation of the pattern holds and, checked
    exactly by :func:`gapoc.genericity.unstated_relations`, no other relation
    of the vocabulary, unless every draw shows it (the pattern forces it).
    Joints are named ``R1, P2, …`` (``R21, P22, …`` with ``branch_number`` 2).
    Returns None when no generic instance can be drawn.
    """
    from gapoc.errors import NotationError
    from gapoc.generic_builder import build_mechanism
    from gapoc.structure import Structure

    seed = rng.getrandbits(63)
    try:
        built = build_mechanism(Structure((pattern.as_branch(),)), seed=seed).branches[0]
    except NotationError:
        return None
    joints = built.joints
    if branch_number is not None:
        joints = tuple(replace(j, name=f"{j.type}{branch_number}{k}")
                       for k, j in enumerate(joints, start=1))
    return Branch(name, joints)


def _lines_meet(a, b):
    (_, s1, p1), (_, s2, p2) = a, b
    if p1 is None or p2 is None:
        return False
    if is_zero(cross(s1, s2)):
        return is_zero(cross(sub(p2, p1), s1))
    return dot(sub(p2, p1), cross(s1, s2)) == 0


def _common_point(lines):
    """Whether the lines (at least two, not all parallel) pass through one point."""
    first = lines[0]
    for other in lines[1:]:
        if not _lines_meet(first, other):
            return False
    if len(lines) < 3:
        return True
    # the meeting point of the first two must be on every other line
    (_, s1, p1), (_, s2, p2) = lines[0], lines[1]
    n = cross(s1, s2)
    t = Fraction(dot(cross(sub(p2, p1), s2), n), dot(n, n))
    centre = tuple(p + t * s for p, s in zip(p1, s1))
    return all(is_zero(cross(sub(centre, p), s)) for _, s, p in lines[2:])


def _check(pattern, lines, exact_only, skip=frozenset()):
    """Which relations of the pattern hold, and whether any other does."""
    n = pattern.size
    parallel_ok, perpendicular_ok, concurrent_ok = True, True, True
    for i in range(n):
        for j in range(i + 1, n):
            same = pattern.classes[i] == pattern.classes[j]
            if same != is_zero(cross(lines[i][1], lines[j][1])):
                if same:
                    parallel_ok = False
                elif exact_only:
                    return None
    for a, b in combinations(range(n), 2):
        ca, cb = pattern.classes[a], pattern.classes[b]
        if ca == cb or (a, b) in skip:
            continue
        wanted = tuple(sorted((ca, cb))) in pattern.perpendicular
        if wanted != (dot(lines[a][1], lines[b][1]) == 0):
            if wanted:
                perpendicular_ok = False
            elif exact_only:
                return None
    grouped = set()
    for group in pattern.concurrent:
        grouped.update(zip(group, group[1:]))
        if not _common_point([lines[i] for i in group]):
            concurrent_ok = False
    if exact_only:
        for a in range(n - 1):
            if (a, a + 1) in grouped or (a, a + 1) in pattern.coaxial:
                continue
            if lines[a][0] in ("R", "H") and lines[a + 1][0] in ("R", "H") \
                    and _lines_meet(lines[a], lines[a + 1]):
                return None
    return {"parallel": parallel_ok, "perpendicular": perpendicular_ok,
            "concurrent": concurrent_ok}


def _lines_of(branch, pairs=None):
    """Per one-freedom axis, in pattern order: (kind, direction, point or None)."""
    pairs = branch_pairs(branch) if pairs is None else pairs
    return [(p.kind, p.direction, p.point) for p in pairs]


def _inside_s(branch):
    """Axis pairs with an axis of an S joint (its axes are fixed by convention, and the
    axes of an S carry no other relation)."""
    axes, order = set(), 0
    for joint in branch.joints:
        if joint.type == "S":
            axes.update(range(order, order + 3))
        order += joint.freedom
    return {(a, b) for a in range(order) for b in range(a + 1, order) if a in axes or b in axes}


def relations_hold(pattern, branch: Branch, exact_only: bool = False, pairs=None):
    """Check the pattern's relations on a branch (optionally at moved ``pairs``).

    With ``exact_only``, returns False also when a relation holds that the
    pattern does not ask for (the instance is not generic).
    """
    lines = _lines_of(branch, pairs)
    result = _check(pattern, lines, exact_only, _inside_s(branch))
    if exact_only:
        return result is not None and all(result.values())
    return result


def relations_after_motion(pattern, branch: Branch, seeds=(1, 2)) -> dict:
    """Which relation kinds survive exact finite motion of the branch's own joints."""
    pairs = branch_pairs(branch)
    survived = {"parallel": True, "perpendicular": True, "concurrent": True}
    for seed in seeds:
        moved, _ = move_serial_exactly(pairs, (0, 0, 0), seed=seed)
        result = relations_hold(pattern, branch, pairs=moved)
        for key in survived:
            survived[key] = survived[key] and result[key]
    return survived


def relations_after_float_motion(pattern, branch: Branch, seeds=(1, 2)) -> dict:
    """The same question as :func:`relations_after_motion`, answered in floats.

    Faster; relations are judged with :data:`gapoc.floating.RANK_TOLERANCE` on
    unit vectors (points in units of the branch's size).  The tests
    cross-check it against the exact version.
    """
    broken = relations_broken_by_float_motion(pattern, branch, seeds)
    return {kind: not any(b[0] == kind for b in broken)
            for kind in ("parallel", "perpendicular", "concurrent")}


def relations_broken_by_float_motion(pattern, branch: Branch, seeds=(1, 2),
                                     locked=()) -> frozenset:
    """The relations that the branch's own motion breaks, one by one.

    ``("parallel", class)``, ``("perpendicular", (class, class))`` or
    ``("concurrent", group index)``; judged as :func:`relations_after_float_motion`.
    The axes in ``locked`` (pattern indices) stay still: joints that the PM
    may hold inactive.

    >>> import random
    >>> from gapoc.axis_pattern import parse_key
    >>> rrrr = parse_key("R.R.R.R|0.0.1.0|||")            # R∥R-R-R; 4∥1
    >>> branch = build_branch(rrrr, random.Random(1))
    >>> sorted(relations_broken_by_float_motion(rrrr, branch))
    [('parallel', 0)]
    >>> sorted(relations_broken_by_float_motion(rrrr, branch, locked=(2,)))
    []
    """
    return relations_broken_each(pattern, branch, [locked], seeds)[0]


def relations_broken_each(pattern, branch: Branch, lockings, seeds=(1, 2)) -> list:
    """:func:`relations_broken_by_float_motion` for each tuple of locked axes in
    ``lockings``, every pose (seed and locking) moved in one pass.

    The poses are copies of the leg side by side (one pass of
    :func:`gapoc.loop_kinematics.joint_motions` for all), each with the joint
    values its seed draws and its locked joints at zero, as one call per
    locking would move them; each relation is judged on every pose at once.

    >>> import random
    >>> from gapoc.axis_pattern import parse_key
    >>> rrrr = parse_key("R.R.R.R|0.0.1.0|||")
    >>> [sorted(b) for b in relations_broken_each(rrrr, build_branch(rrrr, random.Random(1)),
    ...                                           [(), (2,)])]
    [[('parallel', 0)], []]
    """
    import numpy as np

    from gapoc.floating import RANK_TOLERANCE
    from gapoc.motion import FloatPose, cross_rows, float_pose, pose_joints

    pairs = branch_pairs(branch)
    size = 1.0 + max((max(abs(float(x)) for x in p.point) for p in pairs if p.point is not None),
                     default=0.0)
    home = float_pose([pairs], (0, 0, 0), size)
    lockings = [tuple(locked) for locked in lockings]
    angles = []                       # seed by seed, a pose for every locking
    for seed in seeds:
        rng = np.random.default_rng(seed)
        drawn = rng.uniform(0.3, 1.2, len(pairs)) * rng.choice((-1, 1), len(pairs))
        for locked in lockings:
            values = drawn.copy()
            values[list(locked)] = 0.0
            angles.append(values)
    count, joints = len(angles), len(pairs)
    moved = pose_joints(FloatPose(home.home * count, tuple(angles), home.scale))
    directions = (moved.direction / np.linalg.norm(moved.direction, axis=1)[:, None]) \
        .reshape(count, joints, 3)
    points = moved.place.reshape(count, joints, 3)
    members = {}
    for i, c in enumerate(pattern.classes):
        members.setdefault(c, []).append(i)
    broken_at = [set() for _ in range(count)]       # pose by pose

    def mark(relation, values):       # values: per pose, the sizes that must all vanish
        for k in np.flatnonzero(np.max(np.abs(values.reshape(count, -1)), axis=1)
                                > RANK_TOLERANCE):
            broken_at[k].add(relation)

    for c, axes in members.items():
        if len(axes) > 1:
            mark(("parallel", c),
                 cross_rows(directions[:, axes[1:]], directions[:, axes[0]][:, None]))
    for a, b in sorted(pattern.perpendicular):
        mark(("perpendicular", (a, b)),
             np.einsum("kij,klj->kil", directions[:, members[a]], directions[:, members[b]]))
    for index, group in enumerate(pattern.concurrent):
        p1, p2 = points[:, group[0]], points[:, group[1]]
        s1, s2 = directions[:, group[0]], directions[:, group[1]]
        n = cross_rows(s1, s2)
        along = np.sum(cross_rows(p2 - p1, s2) * n, axis=1) / np.sum(n * n, axis=1)
        centre = p1 + along[:, None] * s1
        offsets = centre[:, None] - points[:, list(group)]
        mark(("concurrent", index), cross_rows(offsets, directions[:, list(group)]))
    per_locking = [set() for _ in lockings]
    for k, found in enumerate(broken_at):
        per_locking[k % len(lockings)] |= found
    return [frozenset(found) for found in per_locking]
