"""Generic instances of branch patterns, and the persistence of their relations.

:func:`build_branch` gives a branch with small exact integer geometry that
honours every relation of its pattern (and any assembly condition passed
in) and, checked exactly, no other relation of the vocabulary.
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
from fractions import Fraction
from itertools import combinations

from gapoc.axis_pattern import elements
from gapoc.exact import cross, dot, is_zero, primitive, sub
from gapoc.mechanism import Branch, Joint, branch_pairs
from gapoc.motion import move_serial_exactly

from .patterns import triples_with_common_normal, direction_order

__all__ = ["build_branch", "relations_hold", "relations_after_motion",
           "relations_after_float_motion", "relations_broken_by_float_motion",
           "random_direction"]

_ATTEMPTS = 40


def random_direction(rng: random.Random, normal_to=()) -> tuple | None:
    """A random small integer direction perpendicular to every vector in ``normal_to``."""
    normal_to = [primitive(v) for v in normal_to]
    independent = []
    for v in normal_to:
        if not independent or not is_zero(cross(independent[0], v)) and len(independent) < 2:
            if len(independent) == 1 and is_zero(cross(independent[0], v)):
                continue
            independent.append(v)
        elif len(independent) == 2 and dot(cross(*independent), v) != 0:
            return None
    if len(independent) == 2:
        return primitive(cross(*independent))
    while True:
        v = tuple(rng.randint(-5, 5) for _ in range(3))
        if independent:
            v = cross(independent[0], v)  # ⊥ the constraint, with small entries
        if not is_zero(v):
            return primitive(v)


def _random_point(rng):
    return tuple(rng.randint(-6, 6) for _ in range(3))


def _assign_directions(pattern, rng, directions, normal_to):
    order = direction_order(max(pattern.classes) + 1, frozenset(pattern.perpendicular)) \
        or tuple(range(max(pattern.classes) + 1))
    classes = sorted(set(pattern.classes), key=lambda c: (c not in directions, order.index(c)))
    assigned = {}
    for c in classes:
        if c in directions:
            assigned[c] = primitive(directions[c])
            continue
        constraints = [assigned[b if a == c else a] for a, b in pattern.perpendicular
                       if c in (a, b) and (b if a == c else a) in assigned]
        if c in normal_to:
            constraints.append(normal_to[c])
        d = random_direction(rng, constraints)
        if d is None:
            return None
        assigned[c] = d
    return assigned


def build_branch(pattern, rng: random.Random, *, branch_number: int | None = None,
                 directions=None, normal_to=None, centres=None,
                 name: str = "chain") -> Branch | None:
    """A generic instance of ``pattern`` as a :class:`~gapoc.mechanism.Branch`.

    ``directions`` fixes the direction of some classes, ``normal_to`` makes
    some classes perpendicular to given vectors, ``centres`` fixes the point
    of some concurrent groups (by index): the assembly conditions.  Returns
    None when the conditions cannot be met together.
    """
    directions, normal_to, centres = directions or {}, normal_to or {}, centres or {}
    for _ in range(_ATTEMPTS):
        assigned = _assign_directions(pattern, rng, directions, normal_to)
        if assigned is None:
            return None
        points = [_random_point(rng) for _ in pattern.kinds]
        for index, group in enumerate(pattern.concurrent):
            centre = centres.get(index) or _random_point(rng)
            for axis in group:
                points[axis] = tuple(centre)
        for a, b in pattern.coaxial:
            points[b] = points[a]
        branch = _make_branch(pattern, assigned, points, rng, branch_number, name)
        strict = not (directions or normal_to)
        if relations_hold(pattern, branch, exact_only=True) and _pa_generic(pattern, branch,
                                                                            assigned) and \
                _positions_generic(pattern, branch) and \
                (not strict or _no_accidental_directions(pattern, assigned)):
            return branch
    return None


def _positions_generic(pattern, branch) -> bool:
    """No accidental relation among positions that would lower a rank.

    Two parallel R/H axes must not lie on one line, and the translation a
    pair of them generates (``s × (q − p)``) must be parallel to no other
    such translation, no P direction and no Pa translation; a Pa crank must
    be parallel to no axis.  (Found by comparing the engine with Yang's
    union rules on every enumerated branch: ``R∥Pa∥H∥R`` drawn with R1 and R4
    on one line, or with the Pa translation ∥ the R1–R4 offset, loses a
    translation.)
    """
    pairs = branch_pairs(branch)
    located = [(i, p) for i, p in enumerate(pairs)
               if pattern.kinds[i] in ("R", "H") and p.point is not None]
    offsets = []
    for (i, p), (j, q) in combinations(located, 2):
        if pattern.classes[i] != pattern.classes[j]:
            continue
        offset = cross(p.direction, sub(q.point, p.point))
        if is_zero(offset):
            return False
        offsets.append(offset)
    moving = [p.direction for i, p in enumerate(pairs) if pattern.kinds[i] == "P"]
    moving += [cross(j.axis, j.crank) for j in branch.joints if j.type == "Pa"]
    for k, offset in enumerate(offsets):
        if any(is_zero(cross(offset, other)) for other in offsets[:k] + moving):
            return False
    cranks = [j.crank for j in branch.joints if j.type == "Pa"]
    return not any(is_zero(cross(c, p.direction)) for c in cranks for p in pairs)


def _no_accidental_directions(pattern, assigned):
    """No unstated right angle between any two classes, no three coplanar classes
    unless a stated right angle puts them in one plane (all three ⊥ one class).

    (Adjacent axes and parallels are checked by :func:`relations_hold`; this
    covers axes at a distance.  Assembly conditions can force such
    relations, so it is applied to free instances only.)
    """
    classes = sorted(assigned)
    for i, a in enumerate(classes):
        for b in classes[i + 1:]:
            if dot(assigned[a], assigned[b]) == 0 and (a, b) not in pattern.perpendicular:
                return False
    explained = triples_with_common_normal(max(classes) + 1, pattern.perpendicular)
    for triple in combinations(classes, 3):
        a, b, c = (assigned[i] for i in triple)
        if dot(cross(a, b), c) == 0 and triple not in explained:
            return False
    return True


def _pa_generic(pattern, branch, assigned):
    """A Pa's translation (pivot × crank) is parallel to no axis and no other translation.

    (Coplanarity is not refused: Pa translations with parallel pivots are
    coplanar by construction.)
    """
    translations = [cross(j.axis, j.crank) for j in branch.joints if j.type == "Pa"]
    axes = list(assigned.values())
    if any(is_zero(cross(t, v)) for i, t in enumerate(translations)
           for v in axes + translations[:i]):
        return False
    # coplanar with two other translations, unless all three are ⊥ the same pivot by
    # construction (Pa pivots of one class, or a P stated ⊥ that class)
    pivot_classes = [c for k, c in zip(pattern.kinds, pattern.classes) if k == "Pa"]
    others = [(assigned[c], ("P", c)) for k, c in zip(pattern.kinds, pattern.classes) if k == "P"]
    others += [(t, ("Pa", c)) for t, c in zip(translations, pivot_classes)]
    for t, c in zip(translations, pivot_classes):
        def forced(tag):
            kind, cls = tag
            return cls == c if kind == "Pa" else tuple(sorted((cls, c))) in pattern.perpendicular
        rest = [o for o in others if o[0] is not t]
        for i in range(len(rest)):
            for j in range(i + 1, len(rest)):
                if forced(rest[i][1]) and forced(rest[j][1]):
                    continue
                if dot(cross(rest[i][0], rest[j][0]), t) == 0:
                    return False
    return True


def _joint_name(letter, branch_number, index):
    return f"{letter}{branch_number}{index}" if branch_number is not None else f"{letter}{index}"


def _make_branch(pattern, assigned, points, rng, branch_number, name):
    joints, pitches = [], set()
    for letter, axes in elements(pattern):
        label = _joint_name(letter, branch_number, len(joints) + 1)
        first = axes[0]
        direction = assigned[pattern.classes[first]]
        if letter == "C":
            joints.append(Joint("C", label, axis=direction, point=points[first]))
        elif letter == "U":
            joints.append(Joint("U", label, point=points[first],
                                axes=(direction, assigned[pattern.classes[axes[1]]])))
        elif letter == "S":
            joints.append(Joint("S", label, point=points[first]))
        elif letter == "P":
            joints.append(Joint("P", label, axis=direction))
        elif letter == "Pa":
            crank = random_direction(rng, [direction])
            length = rng.randint(1, 3)  # one factor: the crank stays ⊥ the pivots
            crank = tuple(length * x for x in crank)
            joints.append(Joint("Pa", label, axis=direction, crank=crank))
        elif letter == "H":
            pitch = Fraction(rng.randint(1, 9), rng.randint(1, 4))
            while pitch in pitches:  # equal pitches on parallel H lose a translation
                pitch = Fraction(rng.randint(1, 9), rng.randint(1, 4))
            pitches.add(pitch)
            joints.append(Joint("H", label, axis=direction, point=points[first], pitch=pitch))
        else:
            joints.append(Joint("R", label, axis=direction, point=points[first]))
    return Branch(name, tuple(joints))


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
    import numpy as np

    from gapoc.floating import RANK_TOLERANCE
    from gapoc.motion import FloatPose, float_pose, pose_twists

    pairs = branch_pairs(branch)
    size = 1.0 + max((max(abs(float(x)) for x in p.point) for p in pairs if p.point is not None),
                     default=0.0)
    home = float_pose([pairs], (0, 0, 0), size)
    members = {}
    for i, c in enumerate(pattern.classes):
        members.setdefault(c, []).append(i)
    broken = set()
    for seed in seeds:
        rng = np.random.default_rng(seed)
        angles = rng.uniform(0.3, 1.2, len(pairs)) * rng.choice((-1, 1), len(pairs))
        angles[list(locked)] = 0.0
        current = pose_twists(FloatPose(home.home, (angles,), home.scale))[0][1]
        directions = np.array([d for _, d, _, _ in current])
        directions /= np.linalg.norm(directions, axis=1)[:, None]
        for c, axes in members.items():
            if len(axes) > 1:
                crossed = np.cross(directions[axes[1:]], directions[axes[0]])
                if np.max(np.abs(crossed)) > RANK_TOLERANCE:
                    broken.add(("parallel", c))
        for a, b in sorted(pattern.perpendicular):
            products = directions[members[a]] @ directions[members[b]].T
            if np.max(np.abs(products)) > RANK_TOLERANCE:
                broken.add(("perpendicular", (a, b)))
        for index, group in enumerate(pattern.concurrent):
            p1, p2 = current[group[0]][2], current[group[1]][2]
            s1, s2 = directions[group[0]], directions[group[1]]
            n = np.cross(s1, s2)
            centre = p1 + (np.cross(p2 - p1, s2) @ n) / (n @ n) * s1
            offsets = centre - np.array([current[a][2] for a in group])
            if np.max(np.abs(np.cross(offsets, directions[list(group)]))) > RANK_TOLERANCE:
                broken.add(("concurrent", index))
    return frozenset(broken)
