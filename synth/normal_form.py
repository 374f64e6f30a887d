"""The kinematic normal form: one catalogue row per kinematic chain.

Two rows of the search can be one mechanism written twice.  A C is an R
and a P along its axis (coaxial or merely parallel: a P has a direction
only), and adjacent joints that commute can be written in either order:
two translations (P, Pa) side by side, an R (or H) and a P along its axis.
Swapping them leaves the home line of every joint where it was, so every
relation carries over with its axis numbers renumbered.

A leg is described here by its **writing**: the joint word (``R``, ``P``,
``Pa``, ``H``, one per one-freedom axis) and a set of atoms on axis
positions, split in two parts:

* leg atoms: ``("par", i, j)`` (parallel), ``("perp", i, j)``
  (perpendicular), ``("conc", (i, j, ...))`` (axes through one point);
* assembly atoms: ``("normal", i)`` (axis i of every leg ⊥ a common
  direction), ``("parallel", i)`` (∥ a common direction; it implies the
  ⊥ atom), ``("same", i, j)`` (the common direction of axes i and j is one
  direction: a mixed row's uniform condition), ``("common", (i, ...))``
  (the group through one common point).

:func:`orbit` is every writing of a leg reached by commuting swaps,
:func:`normal_leg` the least of them.  A mechanism's key is the sorted
normal legs (:func:`mechanism_key`); :func:`topology_graph` is the
mechanism as a networkx graph (links as nodes, joints as edges carrying
the joint type, the axis number in the normal writing and the atoms of the
axis), and :func:`same_mechanism` tests two of them for a node- and
edge-matched isomorphism, which finds identical legs in any order across
legs and rows.  Networkx alone does not see the swaps (a swapped joint
borders another middle link), so the graph is built on the normal
writing: orbit for the swaps, isomorphism for the legs.

:func:`collapse_rows` applies both to the verified rows of one target:

* **twins** (the same key, confirmed by isomorphism) become one row, the
  best by the practical score (:func:`gapoc.synth.ranking.score`); the
  other writings go to its ``variants`` column;
* **special cases**: a row whose legs are the legs of another row with
  extra relations (a proper superset of the leg atoms on a common writing)
  and an assembly at least as strong (a superset of the assembly atoms) is
  listed in the ``special_cases`` column of each of its weakest such rows
  (its families) and is no row of its own;
* both again on the **geometry** of the verified instances
  (:mod:`gapoc.synth.geometry_families`): rows of one joint word whose
  instances have the same relations are twins, and a row whose instance has
  every relation of another's and more (relations the assembly forces
  included: ``[1∥d, 3∥d2]`` where the target makes d2 ∥ d) is a special case.

A mixed row stands for its multiset of leg classes (its ``leg_classes``
column: any member of a class can replace its leg), so mixed rows are
compared with mixed rows only and symmetric rows with symmetric rows: a
mixed row whose representative legs happen to be one chain stays, and
``mixed`` leaves the symmetric rows as they are.  :func:`same_mechanism`
still tells that such a row and the symmetric row are one mechanism.

Both columns hold structure texts separated by `` | ``; a special case
with several writings is listed as its best writing and the others, joined
by `` = `` (``3-{-P-P-C-} = 3-{-P-P-P∥R-} = …``), and a special case that is
a mechanism of :mod:`gapoc.catalogue` ends with its name, ``(known: 3-CRR)``.

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> c_leg = leg_writing(parse_key("R.P.P.P|0.0.1.2|||0-1"))       # C-P-P
>>> r_par_p = leg_writing(parse_key("P.R.P.P|0.0.1.2|||"))        # P∥R-P-P
>>> normal_leg(*c_leg) == normal_leg(*r_par_p)
True
>>> normal_leg(*leg_writing(parse_key("R.P|0.1|||"))) == \\
...     normal_leg(*leg_writing(parse_key("P.R|0.1|||")))       # R-P and P-R differ
False
"""

from __future__ import annotations

from functools import lru_cache
from itertools import combinations, permutations

import networkx as nx
from networkx.algorithms.isomorphism import (categorical_multiedge_match,
                                             categorical_node_match)

from gapoc.axis_pattern import PRISMATIC
from gapoc.mechanism import Mechanism

from .assembly import AssemblyChoice, centre_groups, rotation_classes
from .geometry_families import geometry_relations
from .naming import known_name
from .ranking import joints_per_leg, score

__all__ = ["leg_writing", "orbit", "normal_leg", "mechanism_legs", "mechanism_key",
           "topology_graph", "same_mechanism", "is_special_case", "collapse_rows",
           "SEPARATOR", "SAME", "NORMAL_FORM_FIELDS"]

#: between the structure texts of the ``variants`` and ``special_cases`` columns
SEPARATOR = " | "

#: between the writings of one special case (its best writing first)
SAME = " = "

#: the columns this module fills
NORMAL_FORM_FIELDS = ("variants", "special_cases")

_ASSEMBLY_TAGS = ("normal", "parallel", "same", "common")


def leg_writing(pattern, directions=None, centres=None, shared=False):
    """One leg as ``(word, leg atoms, assembly atoms)`` (see the module docstring).

    ``directions`` maps a class to ``"normal"``/``"parallel"``/``"general"``,
    ``centres`` a centre index (:func:`~gapoc.synth.assembly.centre_groups`: a
    concurrent group or one R axis) to ``"common"``/``"general"``;
    ``shared``: the conditioned classes share one common direction.  The
    coaxial mark of a C is dropped: an R and a P parallel to it are a C.

    >>> from gapoc.synth.patterns import parse_key
    >>> word, leg, assembly = leg_writing(parse_key("R.R.P|0.0.1|0-1||"), {0: "parallel"})
    >>> word, sorted(leg), sorted(assembly)
    (('R', 'R', 'P'), [('par', 0, 1), ('perp', 0, 2), ('perp', 1, 2)], \
[('normal', 0), ('normal', 1), ('parallel', 0), ('parallel', 1)])
    """
    directions, centres = dict(directions or {}), dict(centres or {})
    classes = pattern.classes
    leg, assembly = set(), set()
    for i, j in combinations(range(pattern.size), 2):
        if classes[i] == classes[j]:
            leg.add(("par", i, j))
        elif tuple(sorted((classes[i], classes[j]))) in pattern.perpendicular:
            leg.add(("perp", i, j))
    for group in pattern.concurrent:
        leg.add(("conc", tuple(group)))
    for g, group in enumerate(centre_groups(pattern)):   # groups, then single R axes
        if centres.get(g) == "common":
            assembly.add(("common", tuple(group)))
    conditioned = []
    for i, c in enumerate(classes):
        condition = directions.get(c, "general")
        if condition in ("normal", "parallel"):
            assembly.add(("normal", i))
            conditioned.append(i)
        if condition == "parallel":
            assembly.add(("parallel", i))
    if shared:
        assembly.update(("same", i, j) for i, j in combinations(conditioned, 2)
                        if classes[i] != classes[j])
    return tuple(pattern.kinds), frozenset(leg), frozenset(assembly)


def _commute(word, leg, i) -> bool:
    pair = (word[i], word[i + 1])
    if pair[0] in PRISMATIC and pair[1] in PRISMATIC:
        return True                      # translations commute
    rotation = {"R", "H"} & set(pair)
    return bool(rotation) and "P" in pair and ("par", i, i + 1) in leg


def _renumber(atoms, perm):
    out = set()
    for atom in atoms:
        if isinstance(atom[1], tuple):
            out.add((atom[0], tuple(sorted(perm[a] for a in atom[1]))))
        elif len(atom) == 3:
            a, b = perm[atom[1]], perm[atom[2]]
            out.add((atom[0], min(a, b), max(a, b)))
        else:
            out.add((atom[0], perm[atom[1]]))
    return frozenset(out)


def _swap(writing, i):
    word, leg, assembly = writing
    perm = list(range(len(word)))
    perm[i], perm[i + 1] = i + 1, i
    new_word = list(word)
    new_word[i], new_word[i + 1] = word[i + 1], word[i]
    return tuple(new_word), _renumber(leg, perm), _renumber(assembly, perm)


def orbit(word, leg, assembly=frozenset()) -> frozenset:
    """Every writing of one leg chain reached by swapping commuting adjacent joints.

    >>> len(orbit(("P", "P", "P"), frozenset()))
    1
    >>> sorted(w for w, _, _ in orbit(("R", "P", "P"), frozenset({("par", 0, 1)})))
    [('P', 'R', 'P'), ('R', 'P', 'P'), ('R', 'P', 'P')]
    """
    return _orbit(tuple(word), frozenset(leg), frozenset(assembly))


@lru_cache(maxsize=None)
def _orbit(word, leg, assembly):
    return frozenset(orbit_origins(word, leg, assembly))


@lru_cache(maxsize=None)
def orbit_origins(word, leg, assembly) -> dict:
    """Every writing of :func:`orbit`, each with ``origin``: the axis of the given writing
    at each of its positions (along the swaps that first reached it).

    >>> orbit_origins(("R", "P"), frozenset({("par", 0, 1)}), frozenset())[
    ...     (("P", "R"), frozenset({("par", 0, 1)}), frozenset())]
    (1, 0)
    """
    start = (word, leg, assembly)
    origins, todo = {start: tuple(range(len(word)))}, [start]
    while todo:
        writing = todo.pop()
        for i in range(len(writing[0]) - 1):
            if _commute(writing[0], writing[1], i):
                nxt = _swap(writing, i)
                if nxt not in origins:
                    moved = list(origins[writing])
                    moved[i], moved[i + 1] = moved[i + 1], moved[i]
                    origins[nxt] = tuple(moved)
                    todo.append(nxt)
    return origins


def _sortable(writing):
    word, leg, assembly = writing
    return (word, tuple(sorted(leg, key=repr)), tuple(sorted(assembly, key=repr)))


def normal_leg(word, leg, assembly=frozenset()):
    """The least writing of the leg's orbit, as a hashable ``(word, leg, assembly)``."""
    return _normal_leg(tuple(word), frozenset(leg), frozenset(assembly))


@lru_cache(maxsize=None)
def _normal_leg(word, leg, assembly):
    return min((_sortable(w) for w in _orbit(word, leg, assembly)), key=repr)


def mechanism_legs(patterns, assembly) -> list:
    """The writing of every leg of a row: ``patterns`` one per leg, ``assembly`` an
    :class:`~gapoc.synth.assembly.AssemblyChoice` (symmetric row, a direction per class)
    or a :class:`~gapoc.synth.mixed.MixedAssembly` (each leg's classes against one
    common direction)."""
    if isinstance(assembly, AssemblyChoice):
        directions, centres = dict(assembly.directions), dict(assembly.centres)
        return [leg_writing(p, directions, centres, shared=assembly.shared) for p in patterns]
    return [leg_writing(p, dict(assembly.leg(i).directions), dict(assembly.leg(i).centres),
                        shared=True) for i, p in enumerate(patterns)]


def mechanism_key(legs) -> tuple:
    """One key per kinematic chain: the sorted normal forms of the legs."""
    return tuple(sorted((normal_leg(*leg) for leg in legs), key=repr))


def topology_graph(legs) -> nx.MultiGraph:
    """The mechanism as a graph: base, platform and every leg's links as nodes
    (attribute ``role``), every joint an edge from the link before it to the link
    after it, with its ``kind``, its ``axis`` in the leg's normal writing and the
    ``atoms`` of that axis (relation, other axes).

    >>> from gapoc.synth.patterns import parse_key
    >>> g = topology_graph([leg_writing(parse_key("P.P.P|0.1.2|||"))] * 3)
    >>> g.number_of_nodes(), g.number_of_edges(), g.degree("base")
    (8, 9, 3)
    """
    graph = nx.MultiGraph()
    graph.add_node("base", role="base")
    graph.add_node("platform", role="platform")
    for b, leg in enumerate(legs):
        word, leg_atoms, assembly_atoms = normal_leg(*leg)
        atoms = leg_atoms + assembly_atoms
        before = "base"
        for k, kind in enumerate(word):
            after = "platform" if k == len(word) - 1 else (b, k)
            if after != "platform":
                graph.add_node(after, role="link")
            mine = frozenset(a for a in atoms if k in (a[1] if isinstance(a[1], tuple)
                                                       else a[1:]))
            graph.add_edge(before, after, kind=kind, axis=k, atoms=mine)
            before = after
    return graph


_NODE = categorical_node_match("role", None)
_EDGE = categorical_multiedge_match(["kind", "axis", "atoms"], [None, None, None])


def same_mechanism(first, second) -> bool:
    """Whether two topology graphs (:func:`topology_graph`) are one mechanism."""
    return nx.is_isomorphic(first, second, node_match=_NODE, edge_match=_EDGE)


def _leg_below(family, special):
    """``None``, ``"equal"`` or ``"weaker"``: how leg ``family`` relates to leg
    ``special`` on a common writing (leg atoms ⊆, assembly atoms ⊆)."""
    word, leg, assembly = normal_leg(*family)
    leg, assembly = frozenset(leg), frozenset(assembly)
    best = None
    for w, l2, a2 in orbit(*special):
        if w == word and leg <= l2 and assembly <= a2:
            if leg < l2:
                return "weaker"
            best = "equal"
    return best


def _joint_counts(legs):
    return sorted(tuple(sorted(leg[0])) for leg in legs)


def is_special_case(family_legs, special_legs) -> bool:
    """Whether ``special_legs`` is ``family_legs`` with extra relations in its legs
    and an assembly at least as strong (legs matched in some order).

    >>> from gapoc.synth.patterns import parse_key
    >>> general = [leg_writing(parse_key("R.P.P|0.1.2|||"))] * 3
    >>> square = [leg_writing(parse_key("R.P.P|0.1.2|0-1||"))] * 3
    >>> is_special_case(general, square), is_special_case(square, general)
    (True, False)
    """
    if len(family_legs) != len(special_legs) or \
            _joint_counts(family_legs) != _joint_counts(special_legs):
        return False                      # swaps keep the joints of every leg
    table = [[_leg_below(f, s) for s in special_legs] for f in family_legs]
    for order in permutations(range(len(special_legs))):
        marks = [table[i][j] for i, j in enumerate(order)]
        if None not in marks and "weaker" in marks:
            return True
    return False


def _is_mixed(row) -> bool:
    return not isinstance(row["_assembly"], AssemblyChoice)


def _known_name(rows) -> str:
    """The catalogue mechanism that one of the writings ``rows`` of a symmetric chain is."""
    for row in rows:
        if isinstance(row["_assembly"], AssemblyChoice):
            name = known_name(row["_patterns"], row["_assembly"], row["type"])
            if name:
                return name
    return ""


def _order(row):
    return (score(row), joints_per_leg(row), str(row["structure"]))


def _twin_groups(entries):
    """Entries ``(row, mechanism, legs)`` grouped by key; a group of mixed rows is split
    again by graph isomorphism (the two must agree; the split is a safeguard).  The legs
    of a symmetric row are one writing repeated, so its graph is built from its key
    alone: one key, one graph."""
    by_key = {}
    for entry in entries:
        by_key.setdefault((_is_mixed(entry[0]), mechanism_key(entry[2])), []).append(entry)
    groups = []
    for (mixed, _), members in by_key.items():
        if not mixed:
            groups.append(members)
            continue
        split = []
        for entry in members:
            graph = topology_graph(entry[2])
            for group in split:
                if same_mechanism(group[0], graph):
                    group[1].append(entry)
                    break
            else:
                split.append((graph, [entry]))
        groups.extend(group for _, group in split)
    return groups


def _symmetric_families(entries, stays=None):
    """For every symmetric entry, the entries it is a special case of
    (:func:`is_special_case` on legs that are one writing repeated: a writing of the
    special leg with the family's normal word has strictly more leg atoms and at least
    its assembly atoms), found through an index of the families by normal word.

    ``stays``: ``{id(row): (twin entry, entry that stays)}`` for rows merged into
    another as its twin by geometry; such a twin is a family too, and the entry that
    stays in its place is found for it (a special case of one writing is a special
    case of the chain whatever writing stays)."""
    stays = stays or {}
    by_word = {}
    for entry in list(entries) + [twin for twin, _ in stays.values()]:
        word, leg, assembly = normal_leg(*entry[2][0])
        by_word.setdefault((len(entry[2]), word), []).append(
            (entry, frozenset(leg), frozenset(assembly)))
    families = {}
    for special in entries:
        found, seen = [], {id(special[0])}
        for word, leg, assembly in orbit(*special[2][0]):
            for family, family_leg, family_assembly in by_word.get((len(special[2]), word), ()):
                family = stays.get(id(family[0]), (None, family))[1]
                if id(family[0]) not in seen and family_leg < leg and family_assembly <= assembly:
                    seen.add(id(family[0]))
                    found.append(family)
        families[id(special[0])] = found
    return families


def collapse_rows(pairs):
    """One row per kinematic chain among the verified rows of ``pairs``.

    ``pairs`` are ``(row, mechanism)`` as the search makes them (rows with
    ``_patterns`` and ``_assembly``); rejected rows pass through.  Returns
    ``(pairs, counts)``: the kept pairs in the given order, each row with
    ``variants`` and ``special_cases`` filled in (and a symmetric row's
    ``known_mechanism``: the catalogue name of any of its writings), and the counts
    ``rows_before_normal_form``, ``twin_groups``, ``twin_rows`` (rows that
    became a variant) and ``special_cases`` (rows listed under a family).
    """
    entries, passing = [], []
    for row, mechanism in pairs:
        row["variants"], row["special_cases"] = "", ""
        if row.get("verified"):
            entries.append((row, mechanism, mechanism_legs(row["_patterns"], row["_assembly"])))
        else:
            passing.append(id(row))
    kept, members = [], {}
    twin_groups = twin_rows = 0
    for group in _twin_groups(entries):
        group.sort(key=lambda entry: _order(entry[0]))
        best = group[0]
        if len(group) > 1:
            twin_groups += 1
            twin_rows += len(group) - 1
            best[0]["variants"] = SEPARATOR.join(str(e[0]["structure"]) for e in group[1:])
        kept.append(best)
        members[id(best[0])] = [e[0] for e in group]
    # the same again on the geometry of the verified instances (relations the assembly
    # forces included): rows of one geometry are one chain, a stronger one a special case
    geometric = [e for e in kept if not _is_mixed(e[0]) and isinstance(e[1], Mechanism)]
    same_shape, weaker_shapes = geometry_relations(geometric, _order)
    merged = {id(e[0]) for group in same_shape.values() for e in group}
    for best in geometric:
        twins = same_shape.get(id(best[0]), [])
        if twins:
            twin_groups += not best[0]["variants"]     # not a group of writings already
            twin_rows += len(twins)
        for twin in twins:
            texts = [best[0]["variants"], str(twin[0]["structure"]), twin[0]["variants"]]
            best[0]["variants"] = SEPARATOR.join(t for t in texts if t)
            members[id(best[0])].extend(members.pop(id(twin[0])))
    stays = {id(twin[0]): (twin, best) for best in geometric
             for twin in same_shape.get(id(best[0]), [])}
    kept = [e for e in kept if id(e[0]) not in merged]
    # symmetric rows through an index by normal word; a family and its mixed special case
    # have the same legs' joints (swaps keep them): compare only rows of one such signature
    families = _symmetric_families([e for e in kept if not _is_mixed(e[0])], stays)
    for key, found in weaker_shapes.items():
        if key in families:
            seen = {id(f[0]) for f in families[key]}
            families[key] += [f for f in found if id(f[0]) not in seen]
    mixed_rows = [e for e in kept if _is_mixed(e[0])]
    signature = {id(entry[0]): (len(entry[2]), tuple(_joint_counts(entry[2])))
                 for entry in mixed_rows}
    by_joints = {}
    for entry in mixed_rows:
        by_joints.setdefault(signature[id(entry[0])], []).append(entry)
    families.update({id(s[0]): [f for f in by_joints[signature[id(s[0])]]
                                if f is not s and is_special_case(f[2], s[2])]
                     for s in mixed_rows})
    specials = {key for key, found in families.items() if found}
    below = {key: {id(f[0]) for f in found} for key, found in families.items()}
    listed = {}
    for special in sorted(kept, key=lambda entry: _order(entry[0])):
        found = families[id(special[0])]
        # a family that is itself a special case of another found one is not the weakest
        weakest = [f for f in found if not any(id(g[0]) in below[id(f[0])] for g in found)]
        writings = [str(special[0]["structure"])] + \
            [t for t in special[0]["variants"].split(SEPARATOR) if t]
        name = _known_name(members[id(special[0])])
        entry = SAME.join(writings) + (f" (known: {name})" if name else "")
        for family in weakest:
            listed.setdefault(id(family[0]), []).append(entry)
    for row, _, _ in kept:
        row["special_cases"] = SEPARATOR.join(listed.get(id(row), []))
        if not _is_mixed(row):          # a twin by geometry may be the named writing
            row["known_mechanism"] = _known_name(members[id(row)])
    survivors = {id(entry[0]) for entry in kept} - specials
    out = [(row, mechanism) for row, mechanism in pairs
           if id(row) in survivors or id(row) in passing]
    counts = {"rows_before_normal_form": len(entries), "twin_groups": twin_groups,
              "twin_rows": twin_rows, "special_cases": len(specials)}
    return out, counts
