"""The structure model: branch patterns, assembly conditions, and their relations.

The values :func:`gapoc.notation.parse_structure` returns, and the one
relations engine that normalises them: parallel groups, perpendicular pairs,
lines and common points, over one branch (:func:`normal_relations`, the
canonical relation set of a :class:`BranchPattern`) or over a whole
structure (:func:`plan`).  A contradiction raises :class:`Conflict`, which
the reader and the builder turn into a :class:`~gapoc.errors.NotationError`.
The grammar of the text is in :mod:`gapoc.notation`.

Examples
--------
>>> pattern = make_pattern(("R", "R", "R"), [Relation("parallel", (1, 2)),
...                                          Relation("parallel", (2, 3))])
>>> sorted(pattern.relations)
[Relation(kind='parallel', axes=(1, 2, 3))]
>>> make_pattern(("U",), [Relation("parallel", (1, 2))])
Traceback (most recent call last):
...
gapoc.structure.Conflict: axis 1 and axis 2 are the two axes of one U joint, which cannot be parallel
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import NamedTuple

__all__ = [
    "JOINT_AXES",
    "MAX_BRANCHES",
    "ASSEMBLY_KINDS",
    "Relation",
    "BranchPattern",
    "Assembly",
    "Structure",
    "Conflict",
    "axis_table",
    "make_pattern",
    "normal_relations",
    "merge_conditions",
    "plan_structure",
]

#: how many elementary axes each joint letter contributes to the axis numbering
JOINT_AXES = {"R": 1, "P": 1, "H": 1, "C": 1, "U": 2, "S": 3, "Pa": 1}

#: the most branches a structure may have
MAX_BRANCHES = 64

#: the kinds of an assembly condition, in the order they are printed
ASSEMBLY_KINDS = ("parallel", "perpendicular", "through")

JOINT_LIST = "R, P, H, C, U, S, Pa"
LOCATED = frozenset({"R", "H", "C", "Ua", "Ub"})
_RELATION_KINDS = ("parallel", "perpendicular", "coaxial", "concurrent")
#: the printed symbol of each assembly kind
SYMBOL = {"parallel": "∥", "perpendicular": "⊥", "through": "@"}


# --------------------------------------------------------------------------
# the values


@dataclass(frozen=True)
class Relation:
    """A relation between axes of one branch (axis numbers from 1).

    ``kind`` is ``"parallel"`` (one parallel group, every axis listed),
    ``"perpendicular"`` (two axes, each standing for its parallel group),
    ``"coaxial"`` (one line) or ``"concurrent"`` (lines through one point).
    """

    kind: str
    axes: tuple


@dataclass(frozen=True)
class BranchPattern:
    """The joint letters of one branch, base first, and the relations among its axes.

    Patterns made by :func:`parse_structure` hold relations in canonical
    form: one ``parallel`` relation per parallel group, ``perpendicular``
    between the first axes of two groups, ``coaxial`` per line of two or more
    axes, ``concurrent`` on the first axis of each line, implied ones (a U's
    own centre) left out.
    """

    joints: tuple
    relations: frozenset = field(default_factory=frozenset)

    @property
    def axis_count(self) -> int:
        return sum(JOINT_AXES[j] for j in self.joints)


@dataclass(frozen=True)
class Assembly:
    """An assembly condition across branches.

    ``kind`` is ``"parallel"`` or ``"perpendicular"`` (to the common
    direction ``target``) or ``"through"`` (the common point ``target``);
    ``axes`` are axis numbers of every branch; ``every`` means all axes;
    ``branches`` (0-based) limits the condition to those branches (empty:
    every branch).
    """

    kind: str
    target: str
    axes: tuple = ()
    every: bool = False
    branches: tuple = ()


@dataclass(frozen=True)
class Structure:
    """Branch patterns (one per branch, copies repeated) and assembly conditions."""

    branches: tuple
    assembly: tuple = ()

    @property
    def is_parallel(self) -> bool:
        return len(self.branches) > 1

    def __str__(self) -> str:
        from .notation_printer import format_structure

        return format_structure(self)


class Conflict(Exception):
    """Relations that cannot hold together (turned into a NotationError)."""


# --------------------------------------------------------------------------
# union-find on comparable keys (the root of a set is its least key)


def find(parent: dict, key):
    root = key
    while parent[root] != root:
        root = parent[root]
    while parent[key] != root:
        parent[key], key = root, parent[key]
    return root


def union(parent: dict, a, b) -> None:
    ra, rb = find(parent, a), find(parent, b)
    if ra != rb:
        lo, hi = (ra, rb) if ra < rb else (rb, ra)
        parent[hi] = lo


# --------------------------------------------------------------------------
# the relations engine shared by a branch and a whole structure


def axis_table(joints) -> list[tuple[int, str]]:
    """``[(joint_index, kind)]`` for axis numbers 1, 2, ...; kind ``Ua``/``Ub`` for a U."""
    table = []
    for j, letter in enumerate(joints):
        if letter == "U":
            table += [(j, "Ua"), (j, "Ub")]
        elif letter == "S":
            table += [(j, "S")] * 3
        else:
            table.append((j, letter))
    return table


@dataclass
class Resolved:
    direction: dict      # key -> root of its parallel group
    groups: dict         # root -> sorted members
    perpendicular: set   # frozenset({root, root})
    line: dict           # located key -> root of its line
    lines: dict          # root -> sorted members
    points: list         # [frozenset(line roots)], merged


def _resolve(keys, located, parallel, perpendicular, coaxial, concurrent, u_pairs, name,
             branch_of=None):
    """Group axes into parallel groups, lines and common points; refuse contradictions.

    ``keys`` are every referable axis (and named directions), ``located`` the
    ones with a position; the relations are lists of key pairs or key groups;
    ``name(key)`` describes a key in messages.  Parallel lines through one
    point are refused, except lines of different branches (``branch_of``
    tells) which then become one line: an assembly condition can say so
    (``[2∥d, 2@o]``) but no clause can.
    """
    direction = {k: k for k in keys}
    line = {k: k for k in located}
    for a, b in parallel:
        union(direction, a, b)
    for group in coaxial:
        for a, b in zip(group, group[1:]):
            union(direction, a, b)
            union(line, a, b)
    perp = set()
    for a, b in perpendicular:
        ra, rb = find(direction, a), find(direction, b)
        if ra == rb:
            raise Conflict(f"{name(a)} and {name(b)} would be both parallel and perpendicular")
        perp.add(frozenset((ra, rb)))
    for a, b in u_pairs:
        if find(direction, a) == find(direction, b):
            raise Conflict(f"{name(a)} and {name(b)} are the two axes of one U joint, "
                            f"which cannot be parallel")

    def branches(root):
        return {branch_of(k) for k in located if find(line, k) == root}

    points = [set(group) for group in concurrent] + [{a, b} for a, b in u_pairs]
    while True:
        points = [frozenset(find(line, k) for k in point) for point in points]
        merged = True
        while merged:
            merged = False
            for i, j in combinations(range(len(points)), 2):
                if len(points[i] & points[j]) >= 2:
                    points[i] = points[i] | points.pop(j)
                    merged = True
                    break
        shared = None
        for point in points:
            seen = {}
            for root in sorted(point):
                group = find(direction, root)
                if group in seen:
                    other = seen[group]
                    if branch_of is None or branches(other) & branches(root):
                        raise Conflict(f"{name(other)} and {name(root)} are parallel, so they "
                                        f"cannot pass through one point unless they are "
                                        f"coaxial")
                    shared = (other, root)
                    break
                seen[group] = root
            if shared:
                break
        if shared is None:
            break
        union(line, *shared)
    groups, lines = {}, {}
    for k in keys:
        groups.setdefault(find(direction, k), []).append(k)
    for k in located:
        lines.setdefault(find(line, k), []).append(k)
    return Resolved({k: find(direction, k) for k in keys},
                     {r: tuple(sorted(m)) for r, m in groups.items()}, perp,
                     {k: find(line, k) for k in located},
                     {r: tuple(sorted(m)) for r, m in lines.items()}, points)


class _BranchParts(NamedTuple):
    """The referable axes of one branch and its relations as lists of keys."""

    keys: list          # every referable axis
    located: set        # the axes with a position (R, H, C, U)
    parallel: list      # key pairs
    perpendicular: list  # key pairs
    coaxial: list       # key groups
    concurrent: list    # key groups
    u_pairs: list       # the two axes of each U


def _branch_parts(joints, relations, key=lambda a: a, where="") -> _BranchParts:
    """Keys and relation lists of one branch, checked against its axis table."""
    table = axis_table(joints)
    n = len(table)
    keys, located = [], set()
    for a, (_, kind) in enumerate(table, start=1):
        if kind != "S":
            keys.append(key(a))
            if kind in LOCATED:
                located.add(key(a))
    parallel, perpendicular, coaxial, concurrent = [], [], [], []
    for relation in relations:
        if not isinstance(relation, Relation):
            raise Conflict(f"{where}expected Relation values, got {relation!r}")
        if relation.kind not in _RELATION_KINDS:
            raise Conflict(f"{where}unknown relation kind {relation.kind!r} "
                            f"(kinds: {', '.join(_RELATION_KINDS)})")
        axes = tuple(relation.axes)
        for a in axes:
            if not isinstance(a, int) or isinstance(a, bool) or not 1 <= a <= n:
                raise Conflict(f"{where}axis {a!r} is out of range (axes 1 to {n})")
            if table[a - 1][1] == "S":
                raise Conflict(f"{where}axis {a} belongs to an S joint, whose axes "
                                f"cannot be referenced")
            if relation.kind in ("coaxial", "concurrent") and table[a - 1][1] not in LOCATED:
                raise Conflict(f"{where}axis {a} is a {table[a - 1][1]} axis: a direction "
                                f"without a position, so it cannot be {relation.kind}")
        if len(set(axes)) != len(axes) or len(axes) < 2 or \
                (relation.kind == "perpendicular" and len(axes) != 2):
            raise Conflict(f"{where}a {relation.kind} relation needs "
                            f"{'two' if relation.kind == 'perpendicular' else 'two or more'} "
                            f"different axes, got {axes}")
        keyed = [key(a) for a in axes]
        if relation.kind == "parallel":
            parallel += list(zip(keyed, keyed[1:]))
        elif relation.kind == "perpendicular":
            perpendicular.append(tuple(keyed))
        elif relation.kind == "coaxial":
            coaxial.append(keyed)
        else:
            concurrent.append(keyed)
    u_pairs = [(key(a), key(a + 1)) for a, (_, kind) in enumerate(table, start=1)
               if kind == "Ua"]
    return _BranchParts(keys, located, parallel, perpendicular, coaxial, concurrent, u_pairs)


def normal_relations(joints, relations) -> frozenset:
    """The canonical relation set of a branch (see :class:`BranchPattern`)."""
    parts = _branch_parts(joints, relations)
    resolved = _resolve(*parts, name=lambda a: f"axis {a}")
    u_sets = {frozenset((resolved.line[a], resolved.line[b])) for a, b in parts.u_pairs}
    out = set()
    for members in resolved.groups.values():
        if len(members) > 1:
            out.add(Relation("parallel", members))
    for pair in resolved.perpendicular:
        out.add(Relation("perpendicular", tuple(sorted(pair))))
    for members in resolved.lines.values():
        if len(members) > 1:
            out.add(Relation("coaxial", members))
    for point in resolved.points:
        if len(point) > 1 and point not in u_sets:
            out.add(Relation("concurrent", tuple(sorted(point))))
    return frozenset(out)


def make_pattern(joints, relations) -> BranchPattern:
    return BranchPattern(tuple(joints), normal_relations(joints, relations))


def _branch_label(structure, b):
    return f"branch {b + 1} ({format_joints(structure.branches[b].joints)})"


def assembly_axes(structure: Structure, condition: Assembly, b: int, where: str) -> list[int]:
    """The axis numbers of branch ``b`` an assembly condition applies to."""
    if condition.branches and b not in condition.branches:
        return []
    pattern = structure.branches[b]
    table = axis_table(pattern.joints)
    if condition.every:
        kinds = LOCATED if condition.kind == "through" else None
        return [a for a, (_, kind) in enumerate(table, start=1)
                if kind != "S" and (kinds is None or kind in kinds)]
    for a in condition.axes:
        if not isinstance(a, int) or isinstance(a, bool) or not 1 <= a <= len(table):
            raise Conflict(f"{where}axis {a!r} is out of range for {_branch_label(structure, b)}, "
                            f"which has axes 1 to {len(table)}")
        kind = table[a - 1][1]
        if kind == "S" and condition.kind != "through":
            raise Conflict(f"{where}axis {a} of {_branch_label(structure, b)} belongs to an S "
                            f"joint, whose axes cannot be referenced (an S centre can pass "
                            f"through a point: {a}@o)")
        if condition.kind == "through" and kind not in LOCATED and kind != "S":
            raise Conflict(f"{where}axis {a} of {_branch_label(structure, b)} is a {kind} axis: "
                            f"a direction without a position, so it cannot pass through a "
                            f"point (only R, H, C and U axes can)")
    return list(condition.axes)


def _key_name(structure):
    serial = not structure.is_parallel

    def name(key):
        if key[0] == "d":
            return f"direction {key[1]}"
        if key[0] == "crank":
            return f"the crank of {joint_name(structure, key[1], key[2])}"
        b, a = key[1], key[2]
        table = axis_table(structure.branches[b].joints)
        j, kind = table[a - 1]
        label = joint_name(structure, b, j) + {"Ua": "a", "Ub": "b"}.get(kind, "")
        return f"axis {a} ({label})" if serial else f"axis {a} of branch {b + 1} ({label})"

    return name


def joint_name(structure: Structure, b: int, j: int) -> str:
    letter = structure.branches[b].joints[j]
    return f"{letter}{b + 1}{j + 1}" if structure.is_parallel else f"{letter}{j + 1}"


@dataclass
class Plan:
    structure: Structure
    resolved: Resolved
    name: object                       # key -> text
    virtual: frozenset                 # named-direction roots (no axis in the group)
    s_points: tuple = ()               # (line keys, S joints (b, j)) at one named point


def plan_structure(structure: Structure) -> Plan:
    """Resolve every relation of a structure over all its branches at once."""
    if not isinstance(structure, Structure):
        raise TypeError(f"expected a Structure, got {type(structure).__name__}")
    if not structure.branches:
        raise Conflict("a structure needs at least one branch")
    if len(structure.branches) > MAX_BRANCHES:
        raise Conflict(f"{len(structure.branches)} branches: at most {MAX_BRANCHES} are allowed")
    keys, located = [], set()
    parallel, perpendicular, coaxial, concurrent, u_pairs = [], [], [], [], []
    for b, pattern in enumerate(structure.branches):
        if not isinstance(pattern, BranchPattern) or not pattern.joints:
            raise Conflict(f"branch {b + 1}: expected a non-empty BranchPattern")
        for letter in pattern.joints:
            if letter not in JOINT_AXES:
                raise Conflict(f"branch {b + 1}: unknown joint letter {letter!r} "
                                f"(joints: {JOINT_LIST})")
        parts = _branch_parts(pattern.joints, pattern.relations,
                              key=lambda a, b=b: ("a", b, a), where=f"branch {b + 1}: ")
        keys += parts.keys
        located |= parts.located
        parallel += parts.parallel
        perpendicular += parts.perpendicular
        coaxial += parts.coaxial
        concurrent += parts.concurrent
        u_pairs += parts.u_pairs
    kinds, s_points = {}, {}
    for condition in structure.assembly:
        if not isinstance(condition, Assembly) or condition.kind not in ASSEMBLY_KINDS:
            raise Conflict(f"unknown assembly condition {condition!r}")
        role = "point" if condition.kind == "through" else "direction"
        if kinds.setdefault(condition.target, role) != role:
            raise Conflict(f"the name {condition.target!r} is used both as a direction "
                            f"(∥, ⊥) and as a point (@)")
        members, s_joints = [], set()
        for b, pattern in enumerate(structure.branches):
            table = axis_table(pattern.joints)
            for a in assembly_axes(structure, condition, b, ""):
                if table[a - 1][1] == "S":
                    s_joints.add((b, table[a - 1][0]))
                else:
                    members.append(("a", b, a))
        if s_joints:
            lines, joints = s_points.get(condition.target, (set(), set()))
            s_points[condition.target] = (lines | set(members), joints | s_joints)
        if role == "direction":
            target = ("d", condition.target, 0)
            if target not in keys:
                keys.append(target)
            pairs = [(k, target) for k in members]
            (parallel if condition.kind == "parallel" else perpendicular).extend(pairs)
        elif members:
            concurrent.append(members)
    name = _key_name(structure)
    resolved = _resolve(keys, located, parallel, perpendicular, coaxial, concurrent, u_pairs,
                        name, branch_of=lambda key: key[1])
    virtual = frozenset(r for r in resolved.groups if r[0] == "d")
    located_s = tuple((frozenset(lines), tuple(sorted(joints)))
                      for _, (lines, joints) in sorted(s_points.items()))
    return Plan(structure, resolved, name, virtual, located_s)



def merge_conditions(conditions, branches: int) -> tuple[Assembly, ...]:
    """The canonical assembly of ``branches`` branches: per kind and name, sorted.

    Axes that every branch relates to a name form one condition of every
    branch (printed in the bracket); the rest are conditions of the branches
    they belong to, those with the same axes grouped.

    >>> own = [Assembly("parallel", "d", (1,), branches=(0,)),
    ...        Assembly("parallel", "d", (1,), branches=(1, 2))]
    >>> merge_conditions(own, 3)
    (Assembly(kind='parallel', target='d', axes=(1,), every=False, branches=()),)
    """
    merged = {}
    for c in conditions:
        key = (ASSEMBLY_KINDS.index(c.kind), c.target)
        every, axes = merged.get(key, (False, [set() for _ in range(branches)]))
        for b in (c.branches or range(branches)):
            axes[b] |= set(c.axes)
        merged[key] = (every or c.every, axes)
    out = []
    for (k, target), (every, axes) in sorted(merged.items()):
        kind = ASSEMBLY_KINDS[k]
        if every:
            out.append(Assembly(kind, target, (), True))
            continue
        common = set.intersection(*axes) if axes else set()
        if common:
            out.append(Assembly(kind, target, tuple(sorted(common))))
        groups = {}
        for b, own in enumerate(axes):
            if own - common:
                groups.setdefault(tuple(sorted(own - common)), []).append(b)
        out += [Assembly(kind, target, own, False, tuple(bs))
                for own, bs in sorted(groups.items(), key=lambda item: item[1])]
    return tuple(out)




def format_joints(joints) -> str:
    """``R-P-S``: the joint letters of a branch, for messages."""
    return "-".join(joints)
