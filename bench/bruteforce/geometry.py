"""Exact geometry of the brute force: leg types, generic instances, measured relations.

Written apart from the synthesiser (it imports nothing of ``gapoc``).  A joint
is a plain tuple ``(kind, direction, point)``: ``kind`` is ``"R"`` or ``"P"``,
``direction`` an integer 3-vector, ``point`` an integer 3-vector (``None`` for
a P).  A leg is a tuple of joints from the base; a mechanism a tuple of legs.

The vocabulary (issue 8): direction classes (parallel groups) of a leg's axes,
right angles between any two classes, groups of concurrent R axes; an assembly
with every class parallel, perpendicular or general to one common direction
``d``, and one group (or one R) of every leg through one common centre ``o``.

Relations are *atoms* on joint positions, measured exactly on an instance:

* ``("par", i, j)``  axes i and j parallel (i < j);
* ``("perp", i, j)`` axes i and j perpendicular;
* ``("meet", i, j)`` R axes i and j intersect (not parallel);
* ``("coax", i, j)`` R axes i and j on one line;
* ``("pard", i)``    axis i parallel to one direction in every leg;
* ``("perpd", i)``   axis i perpendicular to one direction in every leg (implied by pard);
* ``("o", i)``       R axis i of every leg through one common point.

Examples
--------
>>> leg = (("P", (1, 0, 0), None), ("P", (0, 1, 0), None), ("R", (0, 0, 1), (1, 2, 0)))
>>> sorted(leg_atoms(leg))
[('perp', 0, 1), ('perp', 0, 2), ('perp', 1, 2)]
>>> t = LegType(("P", "R"), (0, 1), frozenset({(0, 1)}), ())
>>> sorted(stated_atoms(t, Assembly(1, frozenset({0}), frozenset())))
[('pard', 1), ('perp', 0, 1), ('perpd', 0), ('perpd', 1)]
"""

from __future__ import annotations

import itertools
import math
import random
from fractions import Fraction
from typing import NamedTuple

__all__ = ["LegType", "Assembly", "leg_types", "assemblies", "stated_atoms", "draw_mechanism",
           "leg_atoms", "mechanism_atoms", "OutsideVocabulary", "set_partitions",
           "common_directions"]

#: range of the random integer coordinates of a generic instance
COORDINATE_RANGE = 30


class OutsideVocabulary(ValueError):
    """A mechanism whose relations the vocabulary cannot state (two common directions...)."""


class LegType(NamedTuple):
    """``word`` of R/P; ``classes[i]`` the direction class of joint i (numbered by first
    appearance); ``perps`` pairs (a, b), a < b, of perpendicular classes; ``groups`` tuples
    of R positions through one point (two or more each)."""

    word: tuple
    classes: tuple
    perps: frozenset
    groups: tuple


class Assembly(NamedTuple):
    """``par_d``: the class parallel to d (or None); ``perp_d``: classes perpendicular to d;
    ``centre``: the R positions of every leg through the common point o."""

    par_d: int | None
    perp_d: frozenset
    centre: frozenset


# ---------------------------------------------------------------- exact vectors
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def is_zero(a):
    return a[0] == 0 and a[1] == 0 and a[2] == 0


def parallel(a, b):
    return is_zero(cross(a, b))


def rank(vectors) -> int:
    """Exact rank of a list of rational vectors (Gaussian elimination).

    >>> rank([(1, 0, 0), (2, 0, 0), (0, 1, 1)])
    2
    """
    rows = []
    for v in vectors:
        if all(type(x) is int for x in v):
            rows.append(list(v))
            continue
        v = [Fraction(x) for x in v]
        scale = math.lcm(*(x.denominator for x in v))
        rows.append([int(x * scale) for x in v])
    r = 0
    width = len(rows[0]) if rows else 0
    for c in range(width):          # fraction-free elimination on integers
        pivot = next((i for i in range(r, len(rows)) if rows[i][c] != 0), None)
        if pivot is None:
            continue
        rows[r], rows[pivot] = rows[pivot], rows[r]
        p = rows[r]
        for i in range(r + 1, len(rows)):
            f = rows[i][c]
            if f:
                row = [x * p[c] - f * y for x, y in zip(rows[i], p)]
                g = math.gcd(*row)
                rows[i] = [x // g for x in row] if g > 1 else row
        r += 1
    return r


def solve_affine(equations):
    """Dimension of the solution set of exact linear equations ``(coefficients, rhs)``:
    -1 when empty, else the dimension.

    >>> solve_affine([((1, 0, 0), 1), ((0, 1, 0), 2)])
    1
    >>> solve_affine([((1, 0, 0), 1), ((1, 0, 0), 2)])
    -1
    """
    a = rank([c for c, _ in equations])
    b = rank([tuple(c) + (r,) for c, r in equations])
    return -1 if b > a else 3 - a


def _line_equations(point, direction):
    """x on the line through ``point`` along ``direction``: (x − p) × s = 0, three rows."""
    s, p = direction, point
    # (x × s) = p × s, written row by row
    rows = (((0, s[2], -s[1]), ), ((-s[2], 0, s[0]),), ((s[1], -s[0], 0),))
    ps = cross(p, s)
    return [(rows[k][0], ps[k]) for k in range(3)]


# ---------------------------------------------------------------- enumeration
def set_partitions(items):
    """Every partition of ``items`` into blocks, as tuples of tuples (order kept).

    >>> len(list(set_partitions((0, 1, 2, 3))))
    15
    """
    items = tuple(items)
    if not items:
        yield ()
        return
    first, rest = items[0], items[1:]
    for part in set_partitions(rest):
        yield ((first,),) + part
        for k in range(len(part)):
            yield part[:k] + ((first,) + part[k],) + part[k + 1:]


def _class_labels(blocks, n):
    """Class of every position, classes numbered by their first position."""
    labels = [0] * n
    for c, block in enumerate(sorted(blocks, key=min)):
        for i in block:
            labels[i] = c
    return tuple(labels)


def leg_types(max_joints: int, min_joints: int = 1):
    """Every leg type of the vocabulary with ``min_joints``..``max_joints`` R/P joints.

    >>> sum(1 for t in leg_types(2))   # R, P; RR 5, RP 3, PR 3, PP 3
    16
    """
    for k in range(min_joints, max_joints + 1):
        for word in itertools.product("RP", repeat=k):
            for blocks in set_partitions(range(k)):
                classes = _class_labels(blocks, k)
                m = max(classes) + 1
                pairs = list(itertools.combinations(range(m), 2))
                r_positions = [i for i in range(k) if word[i] == "R"]
                group_options = [g for g in set_partitions(r_positions)
                                 if all(len({classes[i] for i in b}) == len(b) for b in g)]
                for chosen in itertools.product((False, True), repeat=len(pairs)):
                    perps = frozenset(p for p, c in zip(pairs, chosen) if c)
                    for g in group_options:
                        yield LegType(word, classes, perps,
                                      tuple(b for b in g if len(b) >= 2))


def assemblies(leg: LegType):
    """Every assembly of a leg type: d-relations of its classes and a centre.

    The d-relations follow the stated leg (a class ∥ d makes exactly the classes ⊥ it
    ⊥ d); other implications are left to the instance check.

    >>> t = LegType(("R", "R"), (0, 0), frozenset(), ())
    >>> len(list(assemblies(t)))       # (general, ⊥d, ∥d) × (no centre, R1 at o, R2 at o)
    9
    """
    m = max(leg.classes) + 1
    options = [(None, frozenset(s)) for r in range(m + 1)
               for s in itertools.combinations(range(m), r)]
    for c in range(m):
        options.append((c, frozenset(b for a, b in leg.perps if a == c) |
                        frozenset(a for a, b in leg.perps if b == c)))
    grouped = {i for g in leg.groups for i in g}
    centres = [frozenset()] + [frozenset(g) for g in leg.groups] + \
        [frozenset({i}) for i, x in enumerate(leg.word) if x == "R" and i not in grouped]
    for par_d, perp_d in options:
        for centre in centres:
            yield Assembly(par_d, perp_d, centre)


def stated_atoms(leg: LegType, assembly: Assembly) -> frozenset:
    """The atoms a leg type and an assembly state."""
    k = len(leg.word)
    out = set()
    for i, j in itertools.combinations(range(k), 2):
        a, b = leg.classes[i], leg.classes[j]
        if a == b:
            out.add(("par", i, j))
        elif (min(a, b), max(a, b)) in leg.perps:
            out.add(("perp", i, j))
    for g in leg.groups:
        for i, j in itertools.combinations(sorted(g), 2):
            out.add(("meet", i, j))
    for i in range(k):
        if leg.classes[i] == assembly.par_d:
            out.update({("pard", i), ("perpd", i)})
        if leg.classes[i] in assembly.perp_d:
            out.add(("perpd", i))
        if i in assembly.centre:
            out.add(("o", i))
    return frozenset(out)


# ---------------------------------------------------------------- instances
def _rand_vec(rng):
    while True:
        v = tuple(rng.randint(-COORDINATE_RANGE, COORDINATE_RANGE) for _ in range(3))
        if not is_zero(v):
            return v


def _orthogonal_to(constraints, rng):
    """A random integer vector ⊥ every constraint vector, or None when only 0 is."""
    basis = []
    for c in constraints:
        if rank(basis + [c]) > len(basis):
            basis.append(c)
    if len(basis) == 0:
        return _rand_vec(rng)
    if len(basis) == 1:
        a = cross(basis[0], _rand_vec(rng))
        b = cross(basis[0], a)
        while True:
            x, y = rng.randint(-COORDINATE_RANGE, COORDINATE_RANGE), \
                rng.randint(-COORDINATE_RANGE, COORDINATE_RANGE)
            v = tuple(x * p + y * q for p, q in zip(a, b))
            if not is_zero(v):
                return v
    if len(basis) == 2:
        return cross(basis[0], basis[1])
    return None


def _draw_leg(leg: LegType, assembly: Assembly, d, o, rng):
    m = max(leg.classes) + 1
    order = sorted(range(m), key=lambda c: (c != assembly.par_d, c))
    directions = {}
    for c in order:
        if c == assembly.par_d:
            directions[c] = d
            continue
        constraints = [directions[x] for x in directions
                       if (min(c, x), max(c, x)) in leg.perps]
        if c in assembly.perp_d:
            constraints.append(d)
        v = _orthogonal_to(constraints, rng)
        if v is None:
            return None
        directions[c] = v
    points = {}
    for g in leg.groups:
        p = o if set(g) & assembly.centre else _rand_vec(rng)
        for i in g:
            points[i] = p
    joints = []
    for i, kind in enumerate(leg.word):
        if kind == "P":
            joints.append(("P", directions[leg.classes[i]], None))
        else:
            p = points.get(i) or (o if i in assembly.centre else _rand_vec(rng))
            joints.append(("R", directions[leg.classes[i]], p))
    return tuple(joints)


def draw_mechanism(leg: LegType, assembly: Assembly, n_legs: int, seed: int):
    """A generic exact instance: every leg drawn afresh, honouring the stated relations.

    Returns None when the stated relations cannot be drawn (a class forced to the zero
    vector).  Whether the instance has no other relation is :func:`mechanism_atoms`'s to say.

    >>> t = LegType(("R", "R", "R"), (0, 0, 0), frozenset(), ())
    >>> m = draw_mechanism(t, Assembly(0, frozenset(), frozenset()), 3, seed=1)
    >>> sorted(mechanism_atoms(m))[:3]
    [('par', 0, 1), ('par', 0, 2), ('par', 1, 2)]
    """
    rng = random.Random(seed)
    d, o = _rand_vec(rng), _rand_vec(rng)
    legs = []
    for _ in range(n_legs):
        one = _draw_leg(leg, assembly, d, o, rng)
        if one is None:
            return None
        legs.append(one)
    return tuple(legs)


# ---------------------------------------------------------------- measured relations
def leg_atoms(leg) -> frozenset:
    """The in-leg atoms (par, perp, meet, coax) that hold on one leg."""
    out = set()
    for i, j in itertools.combinations(range(len(leg)), 2):
        (ki, si, pi), (kj, sj, pj) = leg[i], leg[j]
        if parallel(si, sj):
            if ki == kj == "R" and parallel(sub(pj, pi), si):
                out.add(("coax", i, j))
            out.add(("par", i, j))
        else:
            if dot(si, sj) == 0:
                out.add(("perp", i, j))
            if ki == kj == "R" and dot(sub(pj, pi), cross(si, sj)) == 0:
                out.add(("meet", i, j))
    return frozenset(out)


def common_directions(mechanism) -> int:
    """How many common directions the cross-leg atoms need (the vocabulary has one).

    >>> leg = (("R", (0, 0, 1), (0, 0, 0)), ("P", (1, 0, 0), None))
    >>> common_directions((leg, leg, leg))
    2
    """
    directions = []
    for i in range(len(mechanism[0])):
        dirs = [leg[i][1] for leg in mechanism]
        r = rank(dirs)
        if r == 1:
            directions.append(dirs[0])
        elif r == 2:
            a = dirs[0]
            directions.append(cross(a, next(v for v in dirs if not parallel(v, a))))
    distinct = []
    for d in directions:
        if not any(parallel(d, e) for e in distinct):
            distinct.append(d)
    return len(distinct)


def mechanism_atoms(mechanism) -> frozenset:
    """The atoms that hold on a symmetric mechanism (every leg the same word).

    The in-leg atoms are those of every leg (a relation of one leg only is not one of the
    type); ``pard`` i: axes i of all legs parallel; ``perpd`` i: they have a common
    perpendicular (so ``pard`` implies ``perpd``); ``o`` i: R axes i through one point.
    Raises :class:`OutsideVocabulary` when legs differ in word or in-leg atoms, or
    when the R axes through common points need more than one centre.
    """
    words = {tuple(j[0] for j in leg) for leg in mechanism}
    if len(words) != 1:
        raise OutsideVocabulary("legs of different words")
    per_leg = [leg_atoms(leg) for leg in mechanism]
    if any(a != per_leg[0] for a in per_leg):
        raise OutsideVocabulary("legs with different in-leg relations")
    out = set(per_leg[0])
    k = len(mechanism[0])
    for i in range(k):
        r = rank([leg[i][1] for leg in mechanism])
        if r == 1:
            out.add(("pard", i))
        if r <= 2:
            out.add(("perpd", i))
    equations = []
    for i in range(k):
        if mechanism[0][i][0] != "R":
            continue
        eqs = [e for leg in mechanism for e in _line_equations(leg[i][2], leg[i][1])]
        if solve_affine(eqs) >= 0:
            out.add(("o", i))
            equations.extend(eqs)
    if equations and solve_affine(equations) < 0:
        raise OutsideVocabulary("two common centres")
    return frozenset(out)
