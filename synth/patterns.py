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
from itertools import combinations, product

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


def _adjacent_class_pairs(kinds, classes):
    """Class pairs that may be declared perpendicular.

    Only a prismatic direction (P, or a Pa pivot) against a rotation axis,
    met at adjacent joints: between two rotations or two translations a
    right angle never changes a rank, so such relations are left out.
    """
    prismatic = {c for k, c in zip(kinds, classes) if k in PRISMATIC}
    rotational = {c for k, c in zip(kinds, classes) if k not in PRISMATIC}
    pairs = set()
    for a, b in zip(classes, classes[1:]):
        if a != b and ((a in prismatic and b in rotational) or
                       (b in prismatic and a in rotational)):
            pairs.add(tuple(sorted((a, b))))
    return sorted(pairs)


def _concurrency_options(kinds, classes):
    """Sets of non-overlapping concurrent groups of consecutive R axes."""
    n = len(kinds)
    candidates = []
    for length in (2, 3):
        for start in range(n - length + 1):
            axes = tuple(range(start, start + length))
            if all(kinds[i] == "R" for i in axes) and len({classes[i] for i in axes}) == length:
                candidates.append(axes)
    options = [()]
    for group in candidates:
        options.append((group,))
    for g1, g2 in combinations(candidates, 2):
        if not set(g1) & set(g2) and g1[-1] + 1 < g2[0]:
            options.append((g1, g2))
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


def enumerate_patterns(max_joints: int = 5, helical: bool = False, min_joints: int = 1,
                       max_perpendicular: int = 2,
                       joint_types=("R", "P", "Pa")) -> Iterator[AxisPattern]:
    """Yield every canonical branch pattern of the vocabulary, each once.

    Joints ``joint_types`` (R, P, Pa by default; H added when ``helical``);
    at most ``max_perpendicular``
    perpendicular class pairs; at most two concurrent groups.  Patterns that
    are rank-degenerate by counting alone (two parallel P, four parallel R)
    are not produced.
    """
    alphabet = tuple(joint_types) + (("H",) if helical and "H" not in joint_types else ())
    for n in range(min_joints, max_joints + 1):
        for kinds in product(alphabet, repeat=n):
            if sum(1 for k in kinds if k in PRISMATIC) > 3:
                continue
            for classes in restricted_growth_strings(n):
                if not _valid_classes(kinds, classes):
                    continue
                adjacent = _adjacent_class_pairs(kinds, classes)
                coaxial_candidates = [(i, i + 1) for i in range(n - 1)
                                      if kinds[i] == "R" and kinds[i + 1] == "P"
                                      and classes[i] == classes[i + 1]]
                for count in range(0, min(max_perpendicular, len(adjacent)) + 1):
                    for perp in combinations(adjacent, count):
                        for conc in _concurrency_options(kinds, classes):
                            if not _s_groups_free(classes, perp, conc):
                                continue
                            grouped = {i for g in conc for i in g}
                            free = [c for c in coaxial_candidates if c[0] not in grouped]
                            for k in range(len(free) + 1):
                                for coax in combinations(free, k):
                                    yield AxisPattern(kinds, classes, frozenset(perp), conc,
                                                        coax)
