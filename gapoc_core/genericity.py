"""The one genericity check: which relations hold in a built instance, and which are stated.

:func:`relations_holding` measures, exactly on a mechanism's geometry, every
relation of the vocabulary between any two (or three) axes of any branches:
parallel, perpendicular and coplanar directions (the axes, the cranks of Pa
joints and the translations they give), lines that meet or are coaxial, S
centres that coincide or lie on a line, and, where they lower a rank, the
translations of two parallel R/H axes of one branch parallel to another
translation or in the plane of two others.  :func:`unstated_relations` compares that set with a
structure's relations (:func:`gapoc.structure.plan_structure`) and returns
the ones that hold but were not stated and do not follow from the stated
ones by the rules it knows (one group, one ⊥ pair, three directions ⊥ one
direction, one line, one common point, two parallel lines through one common
point are one line).  Whether such a relation is forced
in some other way is decided by the caller with independent draws
(:mod:`gapoc.generic_builder`): one forced holds in every draw.

Relations are tuples of sorted keys: axes ``("a", b, axis)`` (``b`` from 0,
``axis`` from 1, the notation's numbering), cranks ``("crank", b, j)``,
Pa translations ``("slide", b, j)``, offsets of two parallel lines of one
branch ``("offset", b, axis, axis)`` and S centres ``("S", b, j)``.

Examples
--------
>>> from gapoc.mechanism import Branch, Joint, Mechanism
>>> from gapoc.structure import plan_structure
>>> from gapoc.notation_parser import parse_structure
>>> m = Mechanism("m", (Branch("chain", (
...     Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
...     Joint("R", "R2", axis=(1, 2, 0), point=(3, 1, 5)),
...     Joint("R", "R3", axis=(2, -1, 4), point=(-2, 7, 1)))),))
>>> sorted(unstated_relations(plan_structure(parse_structure("R-R-R")), m))
[('⊥', ('a', 0, 1), ('a', 0, 2)), ('⊥', ('a', 0, 2), ('a', 0, 3))]
>>> unstated_relations(plan_structure(parse_structure("R⊥R⊥R")), m)
{}
"""

from __future__ import annotations

import math
from functools import lru_cache
from itertools import combinations

import numpy as np

from .exact import integer_line
from .structure import axis_table, joint_name

__all__ = ["relations_holding", "unstated_relations", "implies", "describe", "DIRECTION_KINDS"]

#: relation kinds that depend on the directions alone (the others on positions too)
DIRECTION_KINDS = frozenset({"∥", "⊥", "coplanar"})


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _zero(v):
    return not (v[0] or v[1] or v[2])


def _integral(v):
    """An exact rational vector as integers in the same direction (scaled by its lcm)."""
    if all(isinstance(x, int) for x in v):
        return tuple(v)
    m = math.lcm(*(x.denominator for x in v))
    if m == 1:
        return tuple(x.numerator for x in v)
    return tuple(int(x * m) for x in v)


def _entities(mechanism):
    """Direction entities, located lines and S centres of a mechanism, by key.

    Returns ``(directions, lines, centres, offsets)``: key -> integer direction;
    key -> (direction, point) with the points of all branches scaled by one
    factor; key -> point; offset key -> translation.
    """
    points = [j.point for b in mechanism.branches for j in b.joints if j.point is not None]
    scale = math.lcm(*(x.denominator for p in points for x in p
                       if not isinstance(x, int))) if points else 1

    def point(p):
        if scale == 1:
            return tuple(x if isinstance(x, int) else x.numerator for x in p)
        return tuple(int(x * scale) for x in p)

    directions, lines, centres, u_centres = {}, {}, {}, {}
    for b, branch in enumerate(mechanism.branches):
        letters = [j.type for j in branch.joints]
        table = axis_table(letters)
        number = {}
        for a, (j, kind) in enumerate(table, start=1):
            number.setdefault(j, a)
        for j, joint in enumerate(branch.joints):
            a = number[j]
            if joint.type == "S":
                centres[("S", b, j)] = point(joint.point)
                continue
            if joint.type == "U":
                u_centres[("U", b, j)] = point(joint.point)
            axes = joint.axes if joint.type == "U" else (joint.axis,)
            for k, axis in enumerate(axes):
                key = ("a", b, a + k)
                directions[key] = _integral(axis)
                if joint.point is not None:
                    lines[key] = (directions[key], point(joint.point))
            if joint.type == "Pa":
                crank = _integral(joint.crank)
                directions[("crank", b, j)] = crank
                directions[("slide", b, j)] = _cross(directions[("a", b, a)], crank)
    offsets = {}
    for (k1, (d1, p1)), (k2, (d2, p2)) in combinations(lines.items(), 2):
        if k1[1] == k2[1] and _zero(_cross(d1, d2)):
            offset = _cross(d1, _sub(p2, p1))
            if not _zero(offset):
                offsets[("offset", k1[1], k1[2], k2[2])] = offset
    return directions, lines, centres, offsets, u_centres


def _through_one_point(first, second, third):
    """Whether three lines ``(direction, point)`` that meet pairwise pass through one point.

    Pairwise meeting lines are concurrent or lie in one plane; with directions
    not in one plane they are concurrent.  Otherwise the point where the first
    two cross, ``p1 + (num/den) s1``, is tested on the third in integers.
    """
    (s1, p1), (s2, p2), (s3, p3) = first, second, third
    if _dot(s1, _cross(s2, s3)):
        return True
    n = _cross(s1, s2)
    num, den = _dot(_cross(_sub(p2, p1), s2), n), _dot(n, n)
    scaled = tuple(den * a + num * s - den * c for a, s, c in zip(p1, s1, p3))
    return _zero(_cross(scaled, s3))


def _parallel_classes(directions):
    """Keys grouped by measured direction (up to sign): ``[(vector, [keys])]``, the classes
    in the order of their first key, each with that key's vector.

    >>> _parallel_classes({"a": (1, 2, 0), "b": (0, 0, 3), "c": (-2, -4, 0)})
    [((1, 2, 0), ['a', 'c']), ((0, 0, 3), ['b'])]
    """
    classes, by_line = [], {}
    for key, v in directions.items():
        line = integer_line(v)
        if line is None:            # a zero vector is parallel to every class: the first
            return _parallel_classes_pairwise(directions)
        if line in by_line:
            by_line[line][1].append(key)
        else:
            by_line[line] = (v, [key])
            classes.append(by_line[line])
    return classes


def _parallel_classes_pairwise(directions):
    """:func:`_parallel_classes` by cross products, each key against every class so far."""
    classes = []
    for key, v in directions.items():
        for vector, keys in classes:
            if _zero(_cross(vector, v)):
                keys.append(key)
                break
        else:
            classes.append((v, [key]))
    return classes


def relations_holding(mechanism) -> frozenset:
    """Every relation of the vocabulary that holds in ``mechanism`` (see the module docstring).

    Coplanar triples are of pairwise non-parallel directions; ``("∥", k1, k2)``
    pairs list every parallel pair, so a parallel class of three gives three.

    >>> from gapoc.mechanism import Branch, Joint, Mechanism
    >>> m = Mechanism("m", (Branch("chain", (Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
    ...                                      Joint("P", "P2", axis=(0, 1, 0)))),))
    >>> sorted(relations_holding(m))
    [('⊥', ('a', 0, 1), ('a', 0, 2))]
    """
    return _relations_of(mechanism.branches)


@lru_cache(maxsize=256)
def _relations_of(branches) -> frozenset:
    """:func:`relations_holding` of the branches (kept: the builder and the search ask twice)."""
    mechanism = _Branches(branches)
    entities = _entities(mechanism)
    out = set()
    for _, _, relations in _direction_relations(_parallel_classes(entities[0])):
        out.update(relations())
    return frozenset(out | _located_relations(mechanism, entities))


#: the largest entry for which the vectorised tests are exact in int64: a triple
#: product of such vectors is below 6 · 2⁶⁰ < 2⁶³
_INT64_SAFE = 2 ** 20


def _small(vectors) -> bool:
    return max(abs(x) for v in vectors for x in v) < _INT64_SAFE


def perpendicular_pairs(vectors) -> list:
    """The pairs ``(i, j)``, i < j, of integer vectors with a zero dot product, in
    ``combinations`` order: exact (int64 within :data:`_INT64_SAFE`, else Python ints).

    >>> perpendicular_pairs([(1, 0, 0), (0, 1, 0), (1, 1, 0)])
    [(0, 1)]
    """
    if len(vectors) < 2:
        return []
    if not _small(vectors):
        return [(i, j) for (i, v1), (j, v2) in combinations(enumerate(vectors), 2)
                if _dot(v1, v2) == 0]
    rows = np.array(vectors, dtype=np.int64)
    i, j = np.nonzero(np.triu((rows @ rows.T) == 0, 1))
    return list(zip(i.tolist(), j.tolist()))


def coplanar_triples(vectors) -> list:
    """The triples ``(i, j, m)``, i < j < m, of integer vectors in one plane, ordered by
    ``(j, m, i)``: exact (int64 within :data:`_INT64_SAFE`, else Python ints).

    >>> coplanar_triples([(1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 0, 1)])
    [(0, 1, 2)]
    """
    count = len(vectors)
    if count < 3:
        return []
    if not _small(vectors):
        out = []
        for j in range(count):
            for m in range(j + 1, count):
                normal = _cross(vectors[j], vectors[m])
                out += [(i, j, m) for i in range(j) if _dot(vectors[i], normal) == 0]
        return out
    rows = np.array(vectors, dtype=np.int64)
    x, y, z = rows[:, 0], rows[:, 1], rows[:, 2]
    normals = np.stack([np.multiply.outer(y, z) - np.multiply.outer(z, y),
                        np.multiply.outer(z, x) - np.multiply.outer(x, z),
                        np.multiply.outer(x, y) - np.multiply.outer(y, x)], axis=-1)
    products = np.einsum("ik,jmk->jmi", rows, normals)
    j, m, i = np.nonzero((products == 0) & _ordered(count))
    return list(zip(i.tolist(), j.tolist(), m.tolist()))


@lru_cache(maxsize=64)
def _ordered(count):
    """The mask of index triples ``[j, m, i]`` with i < j < m."""
    j, m, i = np.indices((count, count, count))
    return (i < j) & (j < m)


def _direction_relations(classes):
    """The relations of directions, by the parallel classes they are between.

    Yields ``(kind, indices of the classes, relations)``: each parallel class
    (its pairs), each perpendicular pair of classes, each coplanar triple of
    classes (:func:`coplanar_triples`' order); ``relations()`` lists the
    relations between every axis of one class and every axis of the others, as
    :func:`relations_holding` has them.
    """
    keys = [k for _, k in classes]
    vectors = [v for v, _ in classes]
    for i, k1 in enumerate(keys):
        yield "∥", (i,), lambda k1=k1: [("∥",) + pair for pair in combinations(sorted(k1), 2)]
    for i, j in perpendicular_pairs(vectors):
        yield "⊥", (i, j), lambda k1=keys[i], k2=keys[j]: [("⊥",) + tuple(sorted((x, y)))
                                                           for x in k1 for y in k2]
    for i, j, m in coplanar_triples(vectors):
        yield "coplanar", (i, j, m), \
            lambda k1=keys[i], k2=keys[j], k3=keys[m]: [("coplanar",) + tuple(sorted((x, y, z)))
                                                        for x in k1 for y in k2 for z in k3]


def _located_relations(mechanism, entities) -> frozenset:
    """The relations of lines, centres and offsets (:func:`relations_holding`'s others)."""
    directions, lines, centres, offsets, u_centres = entities
    out = set()
    for (k1, (d1, p1)), (k2, (d2, p2)) in combinations(sorted(lines.items()), 2):
        gap = _sub(p2, p1)
        if _zero(_cross(d1, d2)):
            if _zero(_cross(gap, d1)):
                out.add(("coaxial", k1, k2))
        elif _dot(gap, _cross(d1, d2)) == 0:
            out.add(("meet", k1, k2))
    # three lines that meet pairwise: a third line met by both of a meeting pair
    met = {}
    for r in out:
        if r[0] == "meet":
            met.setdefault(r[1], set()).add(r[2])
    for k1, later in met.items():
        for k2 in later:
            for k3 in later & met.get(k2, set()):
                if _through_one_point(lines[k1], lines[k2], lines[k3]):
                    out.add(("concurrent", k1, k2, k3))
    for (s1, c1), (s2, c2) in combinations(sorted(centres.items()), 2):
        if c1 == c2:
            out.add(("same", s1, s2))
    for s, c in sorted(centres.items()):
        for k, (d, p) in sorted(lines.items()):
            if _zero(_cross(_sub(c, p), d)):
                out.add(("through", s, k))
    joint_centres = sorted(list(centres.items()) + list(u_centres.items()))
    for (s1, c1), (s2, c2), (s3, c3) in combinations(joint_centres, 3):
        if len({c1, c2, c3}) == 3 and _zero(_cross(_sub(c2, c1), _sub(c3, c1))):
            out.add(("collinear", s1, s2, s3))
    moving = {k: v for k, v in directions.items() if k[0] == "slide" or
              (k[0] == "a" and k not in lines and not _is_pa_axis(k, mechanism))}
    for o, t in sorted(offsets.items()):
        for k, v in sorted(list(offsets.items()) + list(moving.items())):
            if k != o and k[1] == o[1] and _zero(_cross(t, v)) and (k[0] != "offset" or o < k):
                out.add(("offset∥", o, k))
    # an offset in the plane of two other translations of its branch lowers the rank too
    for b in {o[1] for o in offsets}:
        vectors = sorted((k, v) for k, v in list(offsets.items()) + list(moving.items())
                         if k[1] == b)
        for (k1, v1), (k2, v2), (k3, v3) in combinations(vectors, 3):
            if "offset" in (k1[0], k2[0], k3[0]) and _dot(v1, _cross(v2, v3)) == 0 and \
                    not any(_zero(_cross(x, y)) for x, y in ((v1, v2), (v1, v3), (v2, v3))):
                out.add(("offset coplanar", k1, k2, k3))
    return frozenset(out)


class _Branches:
    """The part of a mechanism the measures read."""

    def __init__(self, branches):
        self.branches = branches


def _is_pa_axis(key, mechanism):
    """Whether the axis key is the pivot of a Pa (a direction, not a translation)."""
    b, a = key[1], key[2]
    table = axis_table([j.type for j in mechanism.branches[b].joints])
    return table[a - 1][1] == "Pa"


def _stated(plan):
    """A predicate: does a relation follow from the plan's relations by the simple rules?"""
    resolved = plan.resolved
    group = dict(resolved.direction)
    neighbours = {r: set() for r in resolved.groups}
    for pair in resolved.perpendicular:
        a, b = tuple(pair)
        neighbours[a].add(b)
        neighbours[b].add(a)
    for b, pattern in enumerate(plan.structure.branches):
        axis = 1
        for j, letter in enumerate(pattern.joints):
            if letter == "Pa":
                pivot = group[("a", b, axis)]
                crank, slide = ("crank", b, j), ("slide", b, j)
                group[crank], group[slide] = crank, slide
                neighbours[crank] = {pivot, slide}
                neighbours[slide] = {pivot, crank}
                neighbours[pivot] |= {crank, slide}
            axis += {"U": 2, "S": 3}.get(letter, 1)
    line = resolved.line
    points = [set(p) for p in resolved.points]
    s_at = {}
    for line_keys, s_joints in plan.s_points:
        roots = {line[k] for k in line_keys}
        for p in points:
            if p & roots:
                roots |= p
        for s in s_joints:
            s_at[("S",) + tuple(s)] = (frozenset(roots), frozenset(s_joints))

    def holds(relation):
        kind, keys = relation[0], relation[1:]
        if kind == "∥":
            return group[keys[0]] == group[keys[1]]
        if kind == "⊥":
            return group[keys[1]] in neighbours[group[keys[0]]]
        if kind == "coplanar":
            g = [group[k] for k in keys]
            return bool(neighbours[g[0]] & neighbours[g[1]] & neighbours[g[2]])
        if kind == "offset coplanar":     # all three ⊥ one direction by statement
            normals = [{group[("a", k[1], k[2])]} if k[0] == "offset" else
                       neighbours[group[k]] for k in keys]
            return bool(normals[0] & normals[1] & normals[2])
        if kind == "coaxial":     # one line, or parallel (as measured) through one point
            r1, r2 = line[keys[0]], line[keys[1]]
            return r1 == r2 or any(r1 in p and r2 in p for p in points)
        if kind == "meet":
            r1, r2 = line[keys[0]], line[keys[1]]
            return r1 == r2 or any(r1 in p and r2 in p for p in points)
        if kind == "same":
            first, second = s_at.get(keys[0]), s_at.get(keys[1])
            return first is not None and first == second
        if kind == "through":
            return keys[0] in s_at and line[keys[1]] in s_at[keys[0]][0]
        if kind == "concurrent":
            roots = {line[k] for k in keys}
            return len(roots) == 1 or any(roots <= p for p in points)
        if kind == "collinear":
            sets = [lines_at(k) for k in keys]
            return bool(sets[0] & sets[1] & sets[2])
        return False

    # what the stated relations of directions depend on (_unstated_directions)
    holds.group, holds.neighbours = group, neighbours

    def lines_at(key):
        """The line roots through a joint centre (a U's, an S's), as stated."""
        if key[0] == "S":
            return s_at.get(key, (frozenset(), ()))[0]
        b, j = key[1], key[2]
        first = 1 + sum({"U": 2, "S": 3}.get(x, 1) for x in plan.structure.branches[b].joints[:j])
        own = {line[("a", b, first)], line[("a", b, first + 1)]}
        return frozenset(set().union(own, *(p for p in points if own <= p)))

    return holds


def unstated_relations(plan, mechanism) -> dict:
    """Relations that hold in ``mechanism`` (built from ``plan``'s structure) but are not stated.

    Returns ``{relation: level}``, ``level`` ``"direction"`` for relations of
    directions alone, ``"position"`` for the others (see the module docstring;
    an empty dict means the instance is generic).
    """
    stated = _stated(plan)
    measured = _Branches(mechanism.branches)
    entities = _entities(measured)
    found = _unstated_directions(_parallel_classes(entities[0]), stated)
    found += [r for r in _located_relations(measured, entities) if not stated(r)]
    return {r: "direction" if r[0] in DIRECTION_KINDS else "position" for r in found}


def _unstated_directions(classes, stated) -> list:
    """The relations of directions between ``classes`` that ``stated`` does not state.

    A stated relation of directions depends on the stated groups of its axes
    alone (:func:`_stated`: one group, one ⊥ pair, three directions ⊥ one), so
    a relation between classes is tested once for each stated group of each
    class, and only where one fails are the axes' relations listed, each judged
    by its groups (three legs of three parallel axes are 27 coplanar triples of
    axes, one of groups).  The relations come in :func:`_direction_relations`'
    order: parallel pairs, ⊥ pairs, coplanar triples.
    """
    group, neighbours = stated.group, stated.neighbours
    vectors = [v for v, _ in classes]
    keys = [k for _, k in classes]
    groups = [tuple({group[k]: None for k in ks}) for ks in keys]
    found = []
    for ks, gs in zip(keys, groups):
        if len(gs) > 1:
            found += [("∥",) + pair for pair in combinations(sorted(ks), 2)
                      if group[pair[0]] != group[pair[1]]]
    for i, j in perpendicular_pairs(vectors):
        if not all(b in neighbours[a] for a in groups[i] for b in groups[j]):
            found += [("⊥",) + tuple(sorted((x, y))) for x in keys[i] for y in keys[j]
                      if group[y] not in neighbours[group[x]]]
    shared = {}         # (j, m): the ⊥ neighbours of each pair of their groups
    for i, j, m in coplanar_triples(vectors):
        if (j, m) not in shared:
            shared[j, m] = [neighbours[b] & neighbours[c] for b in groups[j] for c in groups[m]]
        if not all(neighbours[a] & pair for a in groups[i] for pair in shared[j, m]):
            found += [("coplanar",) + tuple(sorted((x, y, z)))
                      for x in keys[i] for y in keys[j] for z in keys[m]
                      if not neighbours[group[x]] & neighbours[group[y]] & neighbours[group[z]]]
    return found


def implies(holds: frozenset, relation: tuple) -> bool:
    """Whether ``relation`` holds in an instance whose measured relations are ``holds``.

    Measured sets list coplanar triples of non-parallel directions and lines
    that meet at one point only, so a parallel pair stands for every coplanar
    triple through it, and a coaxial pair for the meeting of those lines.
    """
    if relation in holds:
        return True
    kind, keys = relation[0], relation[1:]

    def pair(k, a, b):
        return (k,) + tuple(sorted((a, b))) in holds

    if kind == "coplanar":
        return any(pair("∥", a, b) for a, b in combinations(keys, 2))
    if kind == "meet":
        return pair("coaxial", *keys)
    if kind == "concurrent":
        return any(pair("coaxial", a, b) for a, b in combinations(keys, 2)) and \
            all(pair("meet", a, b) or pair("coaxial", a, b) for a, b in combinations(keys, 2))
    if kind == "collinear":
        return any(pair("same", a, b) for a, b in combinations(keys, 2))
    if kind == "offset∥":
        offset = keys[0]
        return pair("coaxial", ("a",) + offset[1:3], ("a", offset[1], offset[3]))
    return False


_WORDS = {"∥": "{} ∥ {}", "⊥": "{} ⊥ {}", "coplanar": "the directions of {}, {} and {} are coplanar",
          "coaxial": "{} and {} are coaxial", "meet": "{} and {} intersect",
          "same": "{} and {} are the same point", "through": "{1} passes through {0}",
          "collinear": "{}, {} and {} are collinear", "offset∥": "{} is parallel to {}",
          "offset coplanar": "{}, {} and {} are coplanar",
          "concurrent": "{}, {} and {} pass through one point"}


def describe(plan, relation) -> str:
    """A relation in words, its keys named as the plan names them.

    >>> from gapoc.structure import plan_structure
    >>> from gapoc.notation_parser import parse_structure
    >>> describe(plan_structure(parse_structure("R-R")), ("⊥", ("a", 0, 1), ("a", 0, 2)))
    'axis 1 (R1) ⊥ axis 2 (R2)'
    """
    structure = plan.structure

    def name(key):
        if key[0] == "slide":
            return f"the translation of {joint_name(structure, key[1], key[2])}"
        if key[0] in ("S", "U"):
            return f"the centre of {joint_name(structure, key[1], key[2])}"
        if key[0] == "offset":
            return (f"the translation of {plan.name(('a', key[1], key[2]))} about "
                    f"{plan.name(('a', key[1], key[3]))}")
        return plan.name(key)

    return _WORDS[relation[0]].format(*(name(k) for k in relation[1:]))
