"""Branch patterns for the synthesiser: enumeration and the networkx view.

The model is :class:`gapoc.axis_pattern.AxisPattern` (re-exported here
with its key, printer and axis numbering): the one-freedom joints of a
branch from the base (``R``, ``P``, ``Pa``, ``H``), parallel classes,
perpendicular class pairs, concurrent groups and coaxial pairs.
:func:`enumerate_patterns` yields every canonical pattern of the
vocabulary once; :func:`pattern_graph` gives the networkx view with
relation attributes (networkx's WL hashes are not stable across versions,
so :func:`pattern_key` is the key).

Examples
--------
>>> delta = AxisPattern(("R", "R", "Pa", "R"), (0, 0, 1, 0), frozenset({(0, 1)}), (), ())
>>> structure_text(delta)
'R∥R⊥Pa⊥R; 4∥1'
>>> delta in set(enumerate_patterns(4))
True
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache
from itertools import combinations, permutations, product

import networkx as nx

from gapoc.axis_pattern import (PRISMATIC, AxisPattern, axis_numbers, canonical, freedom,
                                parse_key, pattern_key, structure_text)

__all__ = [
    "AxisPattern",
    "pattern_key",
    "parse_key",
    "canonical",
    "structure_text",
    "pattern_graph",
    "enumerate_patterns",
    "restricted_growth_strings",
    "freedom",
    "axis_numbers",
    "PRISMATIC",
    "direction_order",
    "triples_with_common_normal",
    "perpendicular_limit",
]


def restricted_growth_strings(n: int) -> Iterator[tuple[int, ...]]:
    """All set partitions of ``range(n)`` as restricted growth strings.

    >>> list(restricted_growth_strings(3))
    [(0, 0, 0), (0, 0, 1), (0, 1, 0), (0, 1, 1), (0, 1, 2)]
    """
    def grow(prefix, top):
        if len(prefix) == n:
            yield tuple(prefix)
            return
        for value in range(top + 2):
            yield from grow(prefix + [value], max(top, value))

    if n == 0:
        yield ()
        return
    yield from grow([0], 0)


# --------------------------------------------------------------------------
# the networkx view


def pattern_graph(pattern: AxisPattern) -> nx.DiGraph:
    """The pattern as a graph: one node per axis (attribute ``kind``), ``chain``
    edges from base to platform, and ``relation`` edges (``parallel``,
    ``perpendicular``, ``coaxial``, ``concurrent``) between axes.

    >>> g = pattern_graph(AxisPattern(("R", "R"), (0, 0), frozenset(), (), ()))
    >>> sorted((a, b, d["relation"]) for a, b, d in g.edges(data=True))
    [(0, 1, 'chain'), (0, 1, 'parallel')]
    """
    graph = nx.MultiDiGraph()
    for i, kind in enumerate(pattern.kinds):
        graph.add_node(i, kind=kind)
    for i in range(pattern.size - 1):
        graph.add_edge(i, i + 1, relation="chain")
    for a, b in combinations(range(pattern.size), 2):
        ca, cb = pattern.classes[a], pattern.classes[b]
        if ca == cb:
            graph.add_edge(a, b, relation="parallel")
        elif tuple(sorted((ca, cb))) in pattern.perpendicular:
            graph.add_edge(a, b, relation="perpendicular")
    for a, b in pattern.coaxial:
        graph.add_edge(a, b, relation="coaxial")
    for group in pattern.concurrent:
        for a, b in combinations(group, 2):
            graph.add_edge(a, b, relation="concurrent")
    return graph


# --------------------------------------------------------------------------
# enumeration


def _valid_classes(kinds, classes) -> bool:
    members = {}
    for kind, c in zip(kinds, classes):
        members.setdefault(c, []).append(kind)
    for group in members.values():
        if sum(1 for k in group if k == "P") > 1:
            return False  # two parallel P: the same translation twice
        if sum(1 for k in group if k in ("R", "H")) > 3:
            return False  # four parallel rotations span only three dimensions
    return True


def _class_pairs(kinds, classes):
    """Class pairs that may be declared perpendicular: any two different classes.

    P–R, R–R, P–P, Pa–R..., adjacent or not: a right angle between two
    rotations or two translations changes no rank of the leg alone, but it
    can decide the PM's (the planar legs of 2T1R, a P ⊥ R3 of P-R-R-R); the
    essential-relation filter of :mod:`gapoc.synth.library` judges them.

    >>> _class_pairs(("P", "R", "P"), (0, 1, 2))
    [(0, 1), (0, 2), (1, 2)]
    """
    return list(combinations(sorted(set(classes)), 2))


def triples_with_common_normal(n_classes, perpendicular):
    """Class triples that stated right angles put in one plane (all three ⊥ one class).

    >>> sorted(triples_with_common_normal(4, {(0, 3), (1, 3), (2, 3)}))
    [(0, 1, 2)]
    """
    out = set()
    for x in range(n_classes):
        partners = sorted({b if a == x else a for a, b in perpendicular if x in (a, b)})
        out.update(combinations(partners, 3))
    return out


def _probe_direction(rng, normal_to=()) -> tuple | None:
    """A random small integer direction perpendicular to every vector in ``normal_to``
    (None when they leave no direction: three independent ones).

    The enumeration's probe of whether a set of right angles forces another
    relation (:func:`direction_order`); instances are drawn by the one
    builder, :func:`gapoc.generic_builder.build_mechanism`.

    >>> import random
    >>> from gapoc.exact import dot
    >>> d = _probe_direction(random.Random(1), [(1, 0, 0), (0, 1, 1)])
    >>> d, dot(d, (1, 0, 0)), dot(d, (0, 1, 1))
    ((0, 1, -1), 0, 0)
    """
    from gapoc.exact import cross, dot, is_zero, primitive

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


def _try_directions(n_classes, perpendicular, order, rng):
    """Integer directions in ``order`` honouring ``perpendicular``, or None."""
    assigned = {}
    for c in order:
        normals = [assigned[b if a == c else a] for a, b in perpendicular
                   if c in (a, b) and (b if a == c else a) in assigned]
        d = _probe_direction(rng, normals)
        if d is None:
            return None
        assigned[c] = d
    return assigned


def _exactly_stated(n_classes, perpendicular, assigned) -> bool:
    """No two classes parallel, no unstated right angle, no unexplained coplanar triple."""
    from gapoc.exact import cross, dot, is_zero

    classes = range(n_classes)
    for a, b in combinations(classes, 2):
        if is_zero(cross(assigned[a], assigned[b])):
            return False
        if (dot(assigned[a], assigned[b]) == 0) != ((a, b) in perpendicular):
            return False
    explained = triples_with_common_normal(n_classes, perpendicular)
    for triple in combinations(classes, 3):
        a, b, c = (assigned[i] for i in triple)
        if dot(cross(a, b), c) == 0 and triple not in explained:
            return False
    return True


@lru_cache(maxsize=None)
def direction_order(n_classes: int, perpendicular: frozenset) -> tuple | None:
    """An order of the classes in which drawing each direction ⊥ its drawn partners
    gives exactly the stated right angles, or None when the set forces another relation.

    A class ⊥ two others is fixed (their cross product); two classes ⊥ the
    same two others would be parallel, so such a set is not a pattern of its
    own.  The order is the one the instance builder draws in.

    >>> direction_order(3, frozenset({(0, 1), (0, 2), (1, 2)}))  # an orthogonal frame
    (0, 1, 2)
    >>> direction_order(4, frozenset({(0, 2), (0, 3), (1, 2), (1, 3)})) is None  # 0 ∥ 1
    True
    >>> direction_order(4, frozenset({(0, 3), (1, 3), (2, 3)}))  # 3 first: 0, 1, 2 coplanar
    (3, 0, 1, 2)
    """
    import random

    perpendicular = frozenset(tuple(sorted(p)) for p in perpendicular)
    degree = {c: sum(c in p for p in perpendicular) for c in range(n_classes)}
    for order in sorted(permutations(range(n_classes)),
                        key=lambda o: (o != tuple(range(n_classes)), -degree[o[0]], o)):
        # generic: the order works for every seed (one draw can be coplanar by accident)
        draws = [_try_directions(n_classes, perpendicular, order,
                                 random.Random(1000 * seed + n_classes)) for seed in range(3)]
        if all(d is not None and _exactly_stated(n_classes, perpendicular, d) for d in draws):
            return order
    return None


def _concurrency_options(kinds, classes):
    """Concurrent groups of R axes of distinct classes.

    Groups of two or three consecutive R axes (U, S), up to two of them apart
    from each other; or one group of two or three R axes that are not
    consecutive (axes 1, 2, 4 of a spherical leg whose third joint is off the
    centre, ``R-R-R-R; meet(1,2), meet(1,4), meet(2,4)``).
    """
    n = len(kinds)
    candidates, scattered = [], []
    rotations = [i for i in range(n) if kinds[i] == "R"]
    for length in (2, 3):
        for axes in combinations(rotations, length):
            if len({classes[i] for i in axes}) != length:
                continue
            if axes[-1] - axes[0] == length - 1:
                candidates.append(axes)
            else:
                scattered.append(axes)
    options = [()]
    for group in candidates:
        options.append((group,))
    for g1, g2 in combinations(candidates, 2):
        if not set(g1) & set(g2) and g1[-1] + 1 < g2[0]:
            options.append((g1, g2))
    options.extend((group,) for group in scattered)
    return options


def _s_groups_free(classes, perpendicular, concurrent) -> bool:
    """Axes of a three-axis group (an S) carry no other relation."""
    for group in concurrent:
        if len(group) != 3:
            continue
        for i in group:
            c = classes[i]
            if classes.count(c) > 1 or any(c in pair for pair in perpendicular):
                return False
    return True


#: right angles per pattern when ``max_perpendicular`` is None (the default): as many as
#: a leg of up to :data:`FULL_RIGHT_ANGLES_UP_TO` joints can hold (every family of the
#: brute-force comparison at four joints needs at most four), one for longer legs
#: (with four, the five-joint patterns would be 401 758 instead of 71 174)
AUTO_RIGHT_ANGLES = {"short": 4, "long": 1}
FULL_RIGHT_ANGLES_UP_TO = 4


def perpendicular_limit(size: int, max_perpendicular: int | None) -> int:
    """The most right angles a pattern of ``size`` joints may state.

    >>> perpendicular_limit(4, None), perpendicular_limit(5, None), perpendicular_limit(5, 2)
    (4, 1, 2)
    """
    if max_perpendicular is not None:
        return max_perpendicular
    return AUTO_RIGHT_ANGLES["short" if size <= FULL_RIGHT_ANGLES_UP_TO else "long"]


def enumerate_patterns(max_joints: int = 5, helical: bool = False, min_joints: int = 1,
                       max_perpendicular: int | None = None,
                       joint_types=("R", "P", "Pa")) -> Iterator[AxisPattern]:
    """Yield every canonical branch pattern of the vocabulary, each once.

    Joints ``joint_types`` (R, P, Pa by default; H added when ``helical``);
    at most ``max_perpendicular`` perpendicular class pairs (None: by the
    leg's length, :func:`perpendicular_limit`), between any two classes, that force no other relation (:func:`direction_order`); at most
    two concurrent groups of consecutive R axes, or one group that is not
    consecutive (:func:`_concurrency_options`).  Patterns that are
    rank-degenerate by counting alone (two parallel P, four parallel R) are
    not produced.

    >>> sum(1 for _ in enumerate_patterns(3))
    537
    >>> sum(1 for _ in enumerate_patterns(4, max_perpendicular=1))
    5196
    """
    alphabet = tuple(joint_types) + (("H",) if helical and "H" not in joint_types else ())
    for n in range(min_joints, max_joints + 1):
        for kinds in product(alphabet, repeat=n):
            if sum(1 for k in kinds if k in PRISMATIC) > 3:
                continue
            for classes in restricted_growth_strings(n):
                if not _valid_classes(kinds, classes):
                    continue
                pairs = _class_pairs(kinds, classes)
                n_classes = max(classes) + 1
                coaxial_candidates = [(i, i + 1) for i in range(n - 1)
                                      if kinds[i] == "R" and kinds[i + 1] == "P"
                                      and classes[i] == classes[i + 1]]
                limit = perpendicular_limit(n, max_perpendicular)
                for count in range(0, min(limit, len(pairs)) + 1):
                    for perp in combinations(pairs, count):
                        if count > 1 and direction_order(n_classes, frozenset(perp)) is None:
                            continue  # the set forces another relation
                        for conc in _concurrency_options(kinds, classes):
                            if not _s_groups_free(classes, perp, conc):
                                continue
                            grouped = {i for g in conc for i in g}
                            free = [c for c in coaxial_candidates if c[0] not in grouped]
                            for k in range(len(free) + 1):
                                for coax in combinations(free, k):
                                    yield AxisPattern(kinds, classes, frozenset(perp), conc,
                                                        coax)
