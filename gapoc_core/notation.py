"""Yang-style structure notation: read it, print it, build a generic instance.

A *structure* names the joints of a serial chain or of the branches of a
parallel mechanism (PM) and the relations among their axes, as Yang writes
them (``R∥R∥R``, ``3-{-R⊥P-S-}``, ``3-{-R∥R-Pa-R-; 4∥1, 3⊥1}``).
:func:`parse_structure` reads the text into a plain :class:`Structure`
value, :func:`format_structure` prints its canonical text, and
:func:`build_mechanism` makes a :class:`~gapoc.mechanism.Mechanism` with
exact rational geometry that honours every stated relation and no other.

Grammar
-------
Spaces are ignored anywhere.  ``|`` separates alternatives below::

    structure  := term ('+' term)* [assembly]
    term       := [COUNT '-'] branch            COUNT copies of the branch (default 1)
    branch     := '{' ['-'] chain ['-'] [';' clauses ['-']] '}'  |  chain [';' clauses]
    chain      := joint (sep joint)*            separated: R∥R-Pa-R
                | joint joint*                  compact, joint letters only: RPS, UPU
    joint      := 'R' | 'P' | 'H' | 'C' | 'U' | 'S' | 'Pa'
    sep        := '-' (general) | '∥' (parallel) | '⊥' (perpendicular)
    clauses    := clause (',' clause)*
    clause     := AXIS (rel AXIS)+              4∥1, 3⊥1, 1∥4∥5
                | AXIS rel NAME | AXIS '@' NAME  1∥d, 2⊥d, 3@o: this branch only
                | 'coaxial' '(' AXIS (',' AXIS)+ ')'
                | 'concurrent' '(' AXIS (',' AXIS)+ ')'
    rel        := '∥' | '⊥'
    assembly   := '[' cond (',' cond)* ']'
    cond       := items ('∥' | '⊥' | '@') NAME   1∥d, 1⊥d, 1,2,3@o, all∥d, all@o
    items      := ('all' | AXIS) (',' ('all' | AXIS))*

Spellings: ``∥`` is also ``||`` or ``‖``; ``⊥`` is also ``_|_`` or ``⟂``;
``-`` is also ``−`` (minus sign) or ``–`` (en dash).  So
``3-{-R_|_P-S-}[1_|_d]`` is ``3-{-R⊥P-S-}[1⊥d]`` and ``R||R||R`` is
``R∥R∥R``.  Names (``d``, ``o``, ``d2``) are lower-case words other than
``all``, ``coaxial`` and ``concurrent``.

Meaning
-------
* **Axes** are numbered inside a branch from the base, one per elementary
  axis: R, P, H, C and Pa give 1 (a Pa its pivot direction), U gives 2 (the
  base side first), S gives 3.  In ``U-P-U`` the axes are 1, 2 (U), 3 (P),
  4, 5 (U).  S axes cannot be referenced: an S has only a centre, which
  an ``@`` condition can place at a common point (``3-{-P-S-}[2,3,4@o]``).
* A **separator** relates the last axis of the joint on its left with the
  first axis of the joint on its right; ``-`` states nothing.  Chains of
  ``∥`` are transitive: ``R∥R∥R`` is one parallel group.
* **Clauses** after ``;`` relate any two axes of the branch (``4∥1``,
  ``3⊥1``), make axes one line (``coaxial(1,2)``) or make them pass through
  one point (``concurrent(1,2,3)``).  Only R, H, C and U axes have a
  position; P and Pa axes are directions and can only be ∥ or ⊥.
* Implicit relations: a U's two axes meet at its centre and are not
  parallel; a C is one line; a Pa's crank is ⊥ its pivots.
* **Braces** are optional around one branch: ``{-R∥R∥R-}`` is ``R∥R∥R``.
  ``3-{...}`` is three copies, ``2-{...}+{...}`` mixes branches, and the
  compact ``3-RPS`` is ``3-{-R-P-S-}``.  One branch is a serial chain; two
  or more are the limbs of a PM.
* **Assembly conditions** relate axes across branches by their numbers in
  each branch: ``[1∥d]`` axis 1 of every branch is parallel to one common
  direction d; ``[1⊥d]`` perpendicular to it (for 3-RPS: the R axes are
  parallel to one plane); ``[1,2,3@o]`` those axes of every branch pass
  through one common point o; ``all`` stands for every axis of every branch
  (``all@o``: every axis that has a position).  Several conditions with the
  same name refer to the same direction or point.
* **Conditions of one branch** are clauses that name a common direction or
  point: in ``{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}`` axis 1 of the first branch
  and axis 2 of the second are parallel to one direction d (branches of
  different structures number their axes differently).  A clause of a
  ``3-{...}`` term holds in each of its copies; what holds in every branch
  is printed in the bracket.

What is not stated is general: :func:`build_mechanism` checks exactly that
no unstated relation holds between the axes, centres and directions of the
instance it returns (no accidental parallel, perpendicular or intersecting
axes, no axis through another joint's centre, no three directions coplanar
unless all are ⊥ one direction) and draws again otherwise.  A relation
among directions that the stated ones force (``R⊥R⊥R⊥R; 1⊥3, 2⊥4`` makes
axis 4 ∥ axis 1) shows in every draw; it is then accepted and named in the
mechanism's ``notes``.  Parallel axes of different branches that an
assembly condition sends through one point (``[2∥d, 2@o]``) become one line.

Examples
--------
>>> delta = parse_structure("3-{-R||R-Pa-R-; 4||1, 3_|_1}")
>>> format_structure(delta)
'3-{-R∥R⊥Pa⊥R-; 4∥1}'
>>> len(delta.branches), delta.branches[0].joints
(3, ('R', 'R', 'Pa', 'R'))
>>> sorted((r.kind, r.axes) for r in delta.branches[0].relations)
[('parallel', (1, 2, 4)), ('perpendicular', (1, 3))]
>>> parse_structure(format_structure(delta)) == delta
True
>>> m = build_mechanism("R∥R∥R", seed=1)
>>> m.name, [j.name for j in m.branches[0].joints]
('{-R∥R∥R-}', ['R1', 'R2', 'R3'])
>>> len({j.axis for j in m.branches[0].joints})
1
>>> parse_structure("R-Q")
Traceback (most recent call last):
...
gapoc.errors.NotationError: 'R-Q', character 3 'Q': unknown joint letter 'Q' (joints: R, P, H, C, U, S, Pa; names of directions and points are lower case)
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field, replace
from fractions import Fraction
from itertools import combinations

from .errors import NotationError
from .exact import null_space, primitive
from .mechanism import Branch, Joint, Mechanism

__all__ = [
    "JOINT_AXES",
    "MAX_BRANCHES",
    "Relation",
    "BranchPattern",
    "Assembly",
    "Structure",
    "parse_structure",
    "format_structure",
    "build_mechanism",
    "looks_like_notation",
]

#: how many elementary axes each joint letter contributes to the axis numbering
JOINT_AXES = {"R": 1, "P": 1, "H": 1, "C": 1, "U": 2, "S": 3, "Pa": 1}

#: the most branches a structure may have
MAX_BRANCHES = 64

_JOINT_LIST = "R, P, H, C, U, S, Pa"
_LOCATED = frozenset({"R", "H", "C", "Ua", "Ub"})
_RELATION_KINDS = ("parallel", "perpendicular", "coaxial", "concurrent")
_ASSEMBLY_KINDS = ("parallel", "perpendicular", "through")
_RESERVED = frozenset({"all", "coaxial", "concurrent"})
_SEPARATORS = (("_|_", "⊥"), ("||", "∥"), ("∥", "∥"), ("‖", "∥"), ("⊥", "⊥"), ("⟂", "⊥"),
               ("-", "-"), ("−", "-"), ("–", "-"))
_PUNCTUATION = "{}[](),;+@"
_SYMBOL = {"parallel": "∥", "perpendicular": "⊥", "through": "@"}
_KIND = {symbol: kind for kind, symbol in _SYMBOL.items()}
_ASCII = {"∥": "||", "⊥": "_|_"}

#: draws of the whole geometry before giving up on a generic instance
_ATTEMPTS = 60
#: draws of one direction before keeping one that has an accidental relation
_LOCAL_TRIES = 12
#: draws that must all show a direction relation before it is taken as implied
_EVIDENCE = 4
#: direction orders tried at most, draws per order, and orders compared when
#: some relations are forced
_ORDERS = 8
_DRAWS_PER_ORDER = 10
_ORDERS_WHEN_FORCED = 3
_DIRECTION_BOUND = 5
_POSITION_BOUND = 9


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
        return format_structure(self)


class _Conflict(Exception):
    """Relations that cannot hold together (turned into a NotationError)."""


# --------------------------------------------------------------------------
# union-find on comparable keys (the root of a set is its least key)


def _find(parent, key):
    root = key
    while parent[root] != root:
        root = parent[root]
    while parent[key] != root:
        parent[key], key = root, parent[key]
    return root


def _union(parent, a, b):
    ra, rb = _find(parent, a), _find(parent, b)
    if ra != rb:
        lo, hi = (ra, rb) if ra < rb else (rb, ra)
        parent[hi] = lo


# --------------------------------------------------------------------------
# the relations engine shared by a branch and a whole structure


def _axis_table(joints):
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
class _Resolved:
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
        _union(direction, a, b)
    for group in coaxial:
        for a, b in zip(group, group[1:]):
            _union(direction, a, b)
            _union(line, a, b)
    perp = set()
    for a, b in perpendicular:
        ra, rb = _find(direction, a), _find(direction, b)
        if ra == rb:
            raise _Conflict(f"{name(a)} and {name(b)} would be both parallel and perpendicular")
        perp.add(frozenset((ra, rb)))
    for a, b in u_pairs:
        if _find(direction, a) == _find(direction, b):
            raise _Conflict(f"{name(a)} and {name(b)} are the two axes of one U joint, "
                            f"which cannot be parallel")

    def branches(root):
        return {branch_of(k) for k in located if _find(line, k) == root}

    points = [set(group) for group in concurrent] + [{a, b} for a, b in u_pairs]
    while True:
        points = [frozenset(_find(line, k) for k in point) for point in points]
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
                group = _find(direction, root)
                if group in seen:
                    other = seen[group]
                    if branch_of is None or branches(other) & branches(root):
                        raise _Conflict(f"{name(other)} and {name(root)} are parallel, so they "
                                        f"cannot pass through one point unless they are "
                                        f"coaxial")
                    shared = (other, root)
                    break
                seen[group] = root
            if shared:
                break
        if shared is None:
            break
        _union(line, *shared)
    groups, lines = {}, {}
    for k in keys:
        groups.setdefault(_find(direction, k), []).append(k)
    for k in located:
        lines.setdefault(_find(line, k), []).append(k)
    return _Resolved({k: _find(direction, k) for k in keys},
                     {r: tuple(sorted(m)) for r, m in groups.items()}, perp,
                     {k: _find(line, k) for k in located},
                     {r: tuple(sorted(m)) for r, m in lines.items()}, points)


def _branch_parts(joints, relations, key=lambda a: a, where=""):
    """Keys and relation lists of one branch, checked against its axis table."""
    table = _axis_table(joints)
    n = len(table)
    keys, located = [], set()
    for a, (_, kind) in enumerate(table, start=1):
        if kind != "S":
            keys.append(key(a))
            if kind in _LOCATED:
                located.add(key(a))
    parallel, perpendicular, coaxial, concurrent = [], [], [], []
    for relation in relations:
        if not isinstance(relation, Relation):
            raise _Conflict(f"{where}expected Relation values, got {relation!r}")
        if relation.kind not in _RELATION_KINDS:
            raise _Conflict(f"{where}unknown relation kind {relation.kind!r} "
                            f"(kinds: {', '.join(_RELATION_KINDS)})")
        axes = tuple(relation.axes)
        for a in axes:
            if not isinstance(a, int) or isinstance(a, bool) or not 1 <= a <= n:
                raise _Conflict(f"{where}axis {a!r} is out of range (axes 1 to {n})")
            if table[a - 1][1] == "S":
                raise _Conflict(f"{where}axis {a} belongs to an S joint, whose axes "
                                f"cannot be referenced")
            if relation.kind in ("coaxial", "concurrent") and table[a - 1][1] not in _LOCATED:
                raise _Conflict(f"{where}axis {a} is a {table[a - 1][1]} axis: a direction "
                                f"without a position, so it cannot be {relation.kind}")
        if len(set(axes)) != len(axes) or len(axes) < 2 or \
                (relation.kind == "perpendicular" and len(axes) != 2):
            raise _Conflict(f"{where}a {relation.kind} relation needs "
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
    return keys, located, parallel, perpendicular, coaxial, concurrent, u_pairs


def _normal_relations(joints, relations):
    """The canonical relation set of a branch (see :class:`BranchPattern`)."""
    parts = _branch_parts(joints, relations)
    resolved = _resolve(*parts, name=lambda a: f"axis {a}")
    u_sets = {frozenset((resolved.line[a], resolved.line[b])) for a, b in parts[6]}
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


def _make_pattern(joints, relations) -> BranchPattern:
    return BranchPattern(tuple(joints), _normal_relations(joints, relations))


def _branch_label(structure, b):
    return f"branch {b + 1} ({_format_joints(structure.branches[b].joints)})"


def _assembly_axes(structure, condition, b, where):
    """The axis numbers of branch ``b`` an assembly condition applies to."""
    if condition.branches and b not in condition.branches:
        return []
    pattern = structure.branches[b]
    table = _axis_table(pattern.joints)
    if condition.every:
        kinds = _LOCATED if condition.kind == "through" else None
        return [a for a, (_, kind) in enumerate(table, start=1)
                if kind != "S" and (kinds is None or kind in kinds)]
    for a in condition.axes:
        if not isinstance(a, int) or isinstance(a, bool) or not 1 <= a <= len(table):
            raise _Conflict(f"{where}axis {a!r} is out of range for {_branch_label(structure, b)}, "
                            f"which has axes 1 to {len(table)}")
        kind = table[a - 1][1]
        if kind == "S" and condition.kind != "through":
            raise _Conflict(f"{where}axis {a} of {_branch_label(structure, b)} belongs to an S "
                            f"joint, whose axes cannot be referenced (an S centre can pass "
                            f"through a point: {a}@o)")
        if condition.kind == "through" and kind not in _LOCATED and kind != "S":
            raise _Conflict(f"{where}axis {a} of {_branch_label(structure, b)} is a {kind} axis: "
                            f"a direction without a position, so it cannot pass through a "
                            f"point (only R, H, C and U axes can)")
    return list(condition.axes)


def _key_name(structure):
    serial = not structure.is_parallel

    def name(key):
        if key[0] == "d":
            return f"direction {key[1]}"
        if key[0] == "crank":
            return f"the crank of {_joint_name(structure, key[1], key[2])}"
        b, a = key[1], key[2]
        table = _axis_table(structure.branches[b].joints)
        j, kind = table[a - 1]
        label = _joint_name(structure, b, j) + {"Ua": "a", "Ub": "b"}.get(kind, "")
        return f"axis {a} ({label})" if serial else f"axis {a} of branch {b + 1} ({label})"

    return name


def _joint_name(structure, b, j):
    letter = structure.branches[b].joints[j]
    return f"{letter}{b + 1}{j + 1}" if structure.is_parallel else f"{letter}{j + 1}"


@dataclass
class _Plan:
    structure: Structure
    resolved: _Resolved
    name: object                       # key -> text
    virtual: frozenset                 # named-direction roots (no axis in the group)
    s_points: tuple = ()               # (line keys, S joints (b, j)) at one named point


def _plan(structure: Structure) -> _Plan:
    """Resolve every relation of a structure over all its branches at once."""
    if not isinstance(structure, Structure):
        raise TypeError(f"expected a Structure, got {type(structure).__name__}")
    if not structure.branches:
        raise _Conflict("a structure needs at least one branch")
    if len(structure.branches) > MAX_BRANCHES:
        raise _Conflict(f"{len(structure.branches)} branches: at most {MAX_BRANCHES} are allowed")
    keys, located = [], set()
    parallel, perpendicular, coaxial, concurrent, u_pairs = [], [], [], [], []
    for b, pattern in enumerate(structure.branches):
        if not isinstance(pattern, BranchPattern) or not pattern.joints:
            raise _Conflict(f"branch {b + 1}: expected a non-empty BranchPattern")
        for letter in pattern.joints:
            if letter not in JOINT_AXES:
                raise _Conflict(f"branch {b + 1}: unknown joint letter {letter!r} "
                                f"(joints: {_JOINT_LIST})")
        parts = _branch_parts(pattern.joints, pattern.relations,
                              key=lambda a, b=b: ("a", b, a), where=f"branch {b + 1}: ")
        keys += parts[0]
        located |= parts[1]
        parallel += parts[2]
        perpendicular += parts[3]
        coaxial += parts[4]
        concurrent += parts[5]
        u_pairs += parts[6]
    kinds, s_points = {}, {}
    for condition in structure.assembly:
        if not isinstance(condition, Assembly) or condition.kind not in _ASSEMBLY_KINDS:
            raise _Conflict(f"unknown assembly condition {condition!r}")
        role = "point" if condition.kind == "through" else "direction"
        if kinds.setdefault(condition.target, role) != role:
            raise _Conflict(f"the name {condition.target!r} is used both as a direction "
                            f"(∥, ⊥) and as a point (@)")
        members, s_joints = [], set()
        for b, pattern in enumerate(structure.branches):
            table = _axis_table(pattern.joints)
            for a in _assembly_axes(structure, condition, b, ""):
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
    return _Plan(structure, resolved, name, virtual, located_s)


# --------------------------------------------------------------------------
# reading


@dataclass(frozen=True)
class _Token:
    kind: str          # joint, sep, num, name, punct, end
    value: object
    pos: int
    spelling: str


def _fail(text, pos, message):
    shown = repr(text[pos]) if pos < len(text) else "(end of text)"
    return NotationError(f"{text!r}, character {pos + 1} {shown}: {message}")


def _tokens(text):
    out, i, n = [], 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        for spelling, sep in _SEPARATORS:
            if text.startswith(spelling, i):
                out.append(_Token("sep", sep, i, spelling))
                i += len(spelling)
                break
        else:
            if text.startswith("Pa", i):
                out.append(_Token("joint", "Pa", i, "Pa"))
                i += 2
            elif ch in "RPHCUS":
                out.append(_Token("joint", ch, i, ch))
                i += 1
            elif ch in "0123456789":
                j = i
                while j < n and text[j] in "0123456789":
                    j += 1
                out.append(_Token("num", int(text[i:j]), i, text[i:j]))
                i = j
            elif ch in _PUNCTUATION:
                out.append(_Token("punct", ch, i, ch))
                i += 1
            elif "a" <= ch <= "z":
                j = i
                while j < n and (text[j].isascii() and (text[j].isalnum() or text[j] == "_")):
                    j += 1
                out.append(_Token("name", text[i:j], i, text[i:j]))
                i = j
            elif ch.isalpha():
                raise _fail(text, i, f"unknown joint letter {ch!r} (joints: {_JOINT_LIST}; "
                                     f"names of directions and points are lower case)")
            elif ch == "|":
                raise _fail(text, i, "a single '|' is not a relation: write '||' or '∥' for "
                                     "parallel, '_|_' or '⊥' for perpendicular")
            else:
                raise _fail(text, i, "unexpected character; expected a joint letter "
                                     f"({_JOINT_LIST}), a relation (-, ∥, ⊥), a number or "
                                     "one of { } [ ] ( ) , ; + @")
    out.append(_Token("end", None, n, ""))
    return out


class _Reader:
    """A cursor over the tokens of one text (the recursive-descent parser below)."""

    def __init__(self, text):
        self.text = text
        self.tokens = _tokens(text)
        self.index = 0

    def peek(self, offset=0):
        return self.tokens[min(self.index + offset, len(self.tokens) - 1)]

    def take(self):
        token = self.peek()
        self.index += 1
        return token

    def at(self, kind, value=None, offset=0):
        token = self.peek(offset)
        return token.kind == kind and (value is None or token.value == value)

    def error(self, message, token=None):
        return _fail(self.text, (token or self.peek()).pos, message)


def _structure(reader):
    branches, raw_conditions, own = [], [], []
    while True:
        first = len(branches)
        patterns, clauses = _term(reader)
        branches += patterns
        for condition, token in clauses:
            own.append((replace(condition, branches=tuple(range(first, len(branches)))), token))
        if len(branches) > MAX_BRANCHES:
            raise reader.error(f"too many branches: at most {MAX_BRANCHES} are allowed")
        if reader.at("punct", "+"):
            reader.take()
            continue
        break
    if reader.at("punct", "["):
        raw_conditions = _assembly_block(reader, branches)
    if not reader.at("end"):
        expected = "the end of the text" if raw_conditions else "'+', '[' or the end of the text"
        raise reader.error(f"expected {expected}")
    return _checked_structure(reader, tuple(branches), own + raw_conditions)


def _term(reader):
    count = 1
    if reader.at("num"):
        token = reader.take()
        count = token.value
        if count < 1:
            raise reader.error("a branch count must be 1 or more", token)
        if count > MAX_BRANCHES:
            raise reader.error(f"a branch count of {count} is too many (at most "
                               f"{MAX_BRANCHES} branches)", token)
        if not reader.at("sep", "-"):
            raise reader.error(f"expected '-' after the branch count {count} "
                               f"(as in 3-{{-R-P-S-}} or 3-RPS)")
        reader.take()
    pattern, conditions = _branch(reader)
    return [pattern] * count, conditions


def _branch(reader):
    """``(pattern, [(Assembly, token)])``: the branch and its own assembly clauses."""
    braced = reader.at("punct", "{")
    if braced:
        reader.take()
        if reader.at("sep", "-"):
            reader.take()
        if reader.at("punct", "}"):
            raise reader.error("empty branch: expected a joint letter "
                               f"({_JOINT_LIST}) inside the braces")
    elif reader.at("sep"):
        raise reader.error("a branch starts with a joint letter; the leading '-' of Yang's "
                           "notation needs braces, as in {-R-P-S-}")
    joints, raws = _chain(reader, braced)
    conditions = []
    if reader.at("punct", ";"):
        reader.take()
        _clauses(reader, joints, raws, conditions)
        if braced and _closing_dash(reader):
            reader.take()
    if braced:
        if not reader.at("punct", "}"):
            raise reader.error("expected '}' to close the branch (relation clauses go "
                               "after ';', as in {-U-P-U-; 1∥5, 2∥4})")
        reader.take()
    return _checked_pattern(reader, joints, raws), conditions


def _chain(reader, braced):
    joints, raws = [], []
    token = reader.peek()
    if token.kind != "joint":
        raise reader.error(_expected_joint(token, None))
    joints.append(reader.take().value)
    compact = separated = False
    while True:
        token = reader.peek()
        if token.kind == "joint":
            if separated:
                raise reader.error("expected a relation (-, ∥, ⊥) between joints: a chain "
                                   "is either separated (R-P-S) or compact (RPS), not both")
            compact = True
            joints.append(reader.take().value)
            continue
        if token.kind != "sep":
            break
        after = reader.peek(1)
        if token.value == "-" and braced and after.kind == "punct" and after.value in "};":
            reader.take()
            break
        if braced and after.kind == "end":
            raise reader.error("the branch is not closed: expected '}'", after)
        if compact:
            raise reader.error("a compact chain (joint letters only, as in RPS) cannot "
                               "have relations; write R-P-S, R∥P-S, ...")
        separated = True
        reader.take()
        if after.kind != "joint":
            raise reader.error(_expected_joint(after, f"{token.spelling!r}"), after)
        left = joints[-1]
        axes_before = sum(JOINT_AXES[j] for j in joints)
        joints.append(reader.take().value)
        if token.value != "-":
            if "S" in (left, after.value):
                raise reader.error(f"an S joint has no axis to be "
                                   f"{'parallel' if token.value == '∥' else 'perpendicular'} "
                                   f"to; write '-' next to an S", token)
            kind = "parallel" if token.value == "∥" else "perpendicular"
            raws.append((Relation(kind, (axes_before, axes_before + 1)), token))
    return joints, raws


def _closing_dash(reader):
    """A '-' right before '}': Yang's trailing dash, also accepted after the clauses."""
    return reader.at("sep", "-") and reader.at("punct", "}", offset=1)


def _expected_joint(token, after):
    """The message for a missing joint letter; ``after`` is the relation before it, if any."""
    where = "to start a branch" if after is None else f"after {after}"
    if token.kind == "name" and token.value.upper() in ("R", "P", "H", "C", "U", "S", "PA"):
        return f"expected a joint letter {where}; joint letters are upper case " \
               f"({_JOINT_LIST})"
    if after is not None and (token.kind == "end" or token.kind == "punct"):
        return f"expected a joint letter ({_JOINT_LIST}) {where}; a chain cannot end with " \
               f"a relation"
    return f"expected a joint letter ({_JOINT_LIST}) {where}"


def _axis(reader, joints, s_centre=False):
    """An axis number of the branch; an S axis only with ``s_centre`` (before ``@``)."""
    token = reader.peek()
    if token.kind != "num":
        raise reader.error("expected an axis number")
    reader.take()
    table = _axis_table(joints)
    a = token.value
    if not 1 <= a <= len(table):
        raise reader.error(f"axis {a} is out of range: this branch "
                           f"({_format_joints(joints)}) has axes 1 to {len(table)}", token)
    j, kind = table[a - 1]
    if kind == "S" and not s_centre:
        raise reader.error(f"axis {a} belongs to the S joint (joint {j + 1}); S axes cannot "
                           f"be referenced, an S has only a centre (which can pass through a "
                           f"common point: {a}@o)", token)
    return a, token


def _common_name(reader, what):
    """The name of a common direction or point after ∥, ⊥ or @ (``what`` says which)."""
    target = reader.peek()
    if target.kind != "name" or target.value in _RESERVED:
        raise reader.error(f"expected a name for the common {what} "
                           f"(such as {'o' if what == 'point' else 'd'})", target)
    return reader.take().value


def _own_condition(reader, joints, a, first, symbol, conditions):
    """A clause ``a∥d``, ``a⊥d`` or ``a@o``: this branch's axis and a common name."""
    kind = _KIND[symbol]
    table = _axis_table(joints)
    if kind == "through" and table[a - 1][1] not in _LOCATED and table[a - 1][1] != "S":
        raise reader.error(f"axis {a} is a {table[a - 1][1]} axis: a direction without a "
                           f"position, so it cannot pass through a point (only R, H, C and U "
                           f"axes can)", first)
    name = _common_name(reader, "point" if kind == "through" else "direction")
    conditions.append((Assembly(kind, name, (a,)), first))


def _clauses(reader, joints, raws, conditions):
    table = _axis_table(joints)
    while True:
        token = reader.peek()
        if token.kind == "num":
            a, first = _axis(reader, joints, s_centre=reader.at("punct", "@", offset=1))
            related = named = False
            if reader.at("punct", "@"):
                reader.take()
                _own_condition(reader, joints, a, first, "@", conditions)
                named = True
            while not named and reader.at("sep") and not _closing_dash(reader):
                sep = reader.take()
                if sep.value == "-":
                    raise reader.error("'-' is not a relation between axes; write ∥ "
                                       "(parallel) or ⊥ (perpendicular)", sep)
                if reader.at("name"):
                    _own_condition(reader, joints, a, first, sep.value, conditions)
                    named = True
                    break
                if not reader.at("num"):
                    raise reader.error(f"expected an axis number or the name of a common "
                                       f"direction (such as d) after {sep.spelling!r}")
                b, second = _axis(reader, joints)
                if a == b:
                    raise reader.error(f"axis {a} is related to itself", second)
                kind = "parallel" if sep.value == "∥" else "perpendicular"
                raws.append((Relation(kind, (a, b)), first))
                a, first, related = b, second, True
            if not (related or named):
                raise reader.error(f"expected ∥, ⊥ or @ after axis {a}")
        elif token.kind == "name" and token.value in ("coaxial", "concurrent"):
            reader.take()
            if not reader.at("punct", "("):
                raise reader.error(f"expected '(' after {token.value}, as in "
                                   f"{token.value}(1,2)")
            reader.take()
            axes = []
            while True:
                a, at = _axis(reader, joints)
                if a in axes:
                    raise reader.error(f"axis {a} is listed twice", at)
                if table[a - 1][1] not in _LOCATED:
                    raise reader.error(f"axis {a} is a {table[a - 1][1]} axis: a direction "
                                       f"without a position, so it cannot be {token.value} "
                                       f"(only R, H, C and U axes can)", at)
                axes.append(a)
                if reader.at("punct", ","):
                    reader.take()
                    continue
                if reader.at("punct", ")"):
                    reader.take()
                    break
                raise reader.error("expected ',' or ')' in the axis list")
            if len(axes) < 2:
                raise reader.error(f"{token.value}(...) needs two or more axes", token)
            raws.append((Relation(token.value, tuple(axes)), token))
        elif token.kind == "name":
            raise reader.error(f"unknown relation {token.value!r}; relations are a∥b, a⊥b, "
                               f"coaxial(a,b,...), concurrent(a,b,...) and, with a common "
                               f"direction or point, a∥d, a⊥d, a@o")
        else:
            raise reader.error("expected a relation clause (a∥b, a⊥b, coaxial(a,b,...), "
                               "concurrent(a,b,...))")
        if reader.at("punct", ","):
            reader.take()
            continue
        if reader.at("num") or reader.at("name"):
            raise reader.error("expected ',' between relation clauses")
        return


def _checked_pattern(reader, joints, raws):
    relations = [r for r, _ in raws]
    try:
        return _make_pattern(joints, relations)
    except _Conflict:
        pass
    for k in range(1, len(raws) + 1):
        try:
            _make_pattern(joints, relations[:k])
        except _Conflict as conflict:
            raise reader.error(f"contradictory relations: {conflict}", raws[k - 1][1]) from None
    raise AssertionError("unreachable: the whole set failed but no prefix did")


def _assembly_block(reader, branches):
    opening = reader.take()
    raws, pending = [], []
    if reader.at("punct", "]"):
        raise reader.error("empty assembly conditions: write [1∥d], [1⊥d], [1,2,3@o], ...")
    while True:
        token = reader.peek()
        if token.kind == "num":
            pending.append((reader.take().value, token))
        elif token.kind == "name" and token.value == "all":
            pending.append(("all", reader.take()))
        else:
            raise reader.error("expected an axis number or 'all' in the assembly conditions")
        token = reader.peek()
        if (token.kind == "sep" and token.value in "∥⊥") or \
                (token.kind == "punct" and token.value == "@"):
            reader.take()
            kind = _KIND[token.value]
            target = _common_name(reader, "point" if kind == "through" else "direction")
            every = any(a == "all" for a, _ in pending)
            axes = tuple(sorted({a for a, _ in pending if a != "all"}))
            condition = Assembly(kind, target, () if every else axes, every)
            so_far = Structure(tuple(branches))
            for a, at in pending:
                single = Assembly(kind, target, () if a == "all" else (a,), a == "all")
                for b in range(len(branches)):
                    try:
                        _assembly_axes(so_far, single, b, "")
                    except _Conflict as conflict:
                        raise reader.error(str(conflict), at) from None
            raws.append((condition, pending[0][1]))
            pending = []
        elif token.kind == "sep":
            raise reader.error("expected ∥, ⊥ or @ in an assembly condition; '-' relates nothing")
        if reader.at("punct", ","):
            reader.take()
            continue
        if reader.at("punct", "]"):
            if pending:
                numbers = ", ".join(str(a) for a, _ in pending)
                what = f"axes {numbers} need" if len(pending) > 1 else f"axis {numbers} needs"
                raise reader.error(f"{what} a relation: write {pending[0][0]}∥d, "
                                   f"{pending[0][0]}⊥d or {pending[0][0]}@o")
            reader.take()
            return raws
        raise reader.error(f"expected ',' or ']' to continue the assembly conditions opened "
                           f"at character {opening.pos + 1}")


def _merge_conditions(conditions, branches: int):
    """The canonical assembly of ``branches`` branches: per kind and name, sorted.

    Axes that every branch relates to a name form one condition of every
    branch (printed in the bracket); the rest are conditions of the branches
    they belong to, those with the same axes grouped.

    >>> own = [Assembly("parallel", "d", (1,), branches=(0,)),
    ...        Assembly("parallel", "d", (1,), branches=(1, 2))]
    >>> _merge_conditions(own, 3)
    (Assembly(kind='parallel', target='d', axes=(1,), every=False, branches=()),)
    """
    merged = {}
    for c in conditions:
        key = (_ASSEMBLY_KINDS.index(c.kind), c.target)
        every, axes = merged.get(key, (False, [set() for _ in range(branches)]))
        for b in (c.branches or range(branches)):
            axes[b] |= set(c.axes)
        merged[key] = (every or c.every, axes)
    out = []
    for (k, target), (every, axes) in sorted(merged.items()):
        kind = _ASSEMBLY_KINDS[k]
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


def _checked_structure(reader, branches, raws):
    conditions = [c for c, _ in raws]
    structure = Structure(branches, _merge_conditions(conditions, len(branches)))
    try:
        _plan(structure)
        return structure
    except _Conflict:
        pass
    for k in range(1, len(raws) + 1):
        try:
            _plan(Structure(branches, _merge_conditions(conditions[:k], len(branches))))
        except _Conflict as conflict:
            raise reader.error(f"contradictory assembly conditions: {conflict}",
                               raws[k - 1][1]) from None
    raise AssertionError("unreachable: the whole set failed but no prefix did")


def parse_structure(text: str) -> Structure:
    """Read Yang-style structure notation (the module docstring gives the grammar).

    Parameters
    ----------
    text : str
        Unicode or ASCII notation, such as ``"3-{-R⊥P-S-}[1⊥d]"`` or
        ``"3-{-R_|_P-S-}[1_|_d]"``.

    Returns
    -------
    Structure
        Branch patterns in canonical form (copies repeated) and the assembly
        conditions merged per name.

    Raises
    ------
    NotationError
        When the text cannot be read or its relations contradict each
        other; the message names the character and what was expected.

    Examples
    --------
    >>> s = parse_structure("2-{-R||R||R-}+{-P-P-P-}")
    >>> [b.joints for b in s.branches]
    [('R', 'R', 'R'), ('R', 'R', 'R'), ('P', 'P', 'P')]
    >>> parse_structure("3-RPS") == parse_structure("3-{-R-P-S-}")
    True
    >>> parse_structure("R∥R; 1⊥2")
    Traceback (most recent call last):
    ...
    gapoc.errors.NotationError: 'R∥R; 1⊥2', character 6 '1': contradictory relations: axis 1 and axis 2 would be both parallel and perpendicular
    """
    if not isinstance(text, str):
        raise TypeError(f"parse_structure expects text, got {type(text).__name__}")
    if not text.strip():
        raise NotationError("empty structure notation: expected joints such as 'R∥R∥R' "
                            "or '3-{-R⊥P-S-}'")
    return _structure(_Reader(text))


# --------------------------------------------------------------------------
# printing


def _format_joints(joints):
    return "-".join(joints)


def _format_branch(pattern: BranchPattern, symbols=None, own=()) -> str:
    """``{-R∥R-P-; clauses}``; ``own`` are the branch's own assembly clauses (``1∥d``)."""
    symbols = symbols or {}
    joints = tuple(pattern.joints)
    try:
        relations = _normal_relations(joints, pattern.relations)
    except _Conflict as conflict:
        raise NotationError(f"branch {_format_joints(joints)}: contradictory relations: "
                            f"{conflict}") from None
    group, perp = {}, set()
    for r in relations:
        if r.kind == "parallel":
            for a in r.axes:
                group[a] = r.axes[0]
    for r in relations:
        if r.kind == "perpendicular":
            perp.add(frozenset(r.axes))

    def root(a):
        return group.get(a, a)

    text, first_axis, shown_perp = joints[0], 1, set()
    links = {}
    for left, right in zip(joints, joints[1:]):
        last = first_axis + JOINT_AXES[left] - 1
        nxt = last + 1
        sep = "-"
        if "S" not in (left, right):
            if root(last) == root(nxt):
                sep = "∥"
                links[nxt] = last
            elif frozenset((root(last), root(nxt))) in perp:
                sep = "⊥"
                shown_perp.add(frozenset((root(last), root(nxt))))
        text += symbols.get(sep, sep) + right
        first_axis = nxt
    # axes already tied by a printed ∥ or by a coaxial clause need no ∥ clause
    shown = {a: a for a in group}
    for a, b in links.items():
        _union(shown, a, b)
    for r in relations:
        if r.kind == "coaxial":
            for a, b in zip(r.axes, r.axes[1:]):
                _union(shown, a, b)
    clauses = []
    for r in sorted((r for r in relations if r.kind == "parallel"), key=lambda r: r.axes):
        base, tied = r.axes[0], {_find(shown, r.axes[0])}
        for a in r.axes[1:]:
            if _find(shown, a) not in tied:
                tied.add(_find(shown, a))
                clauses.append(f"{a}{symbols.get('∥', '∥')}{base}")
    for r in sorted((r for r in relations if r.kind == "perpendicular"), key=lambda r: r.axes):
        if frozenset(r.axes) not in shown_perp:
            clauses.append(f"{r.axes[1]}{symbols.get('⊥', '⊥')}{r.axes[0]}")
    for kind in ("coaxial", "concurrent"):
        for r in sorted((r for r in relations if r.kind == kind), key=lambda r: r.axes):
            clauses.append(f"{kind}({','.join(map(str, r.axes))})")
    clauses += list(own)
    return "{-" + text + "-" + ("; " + ", ".join(clauses) if clauses else "") + "}"


def format_structure(structure: Structure, *, ascii: bool = False) -> str:
    """The canonical text of a structure: ``parse_structure(format_structure(s)) == s``.

    Parameters
    ----------
    structure : Structure
    ascii : bool, optional
        Spell ∥ as ``||`` and ⊥ as ``_|_``.

    Examples
    --------
    >>> format_structure(parse_structure("U-P-U; 1||5, 2||4"))
    '{-U-P-U-; 5∥1, 4∥2}'
    >>> format_structure(parse_structure("3-{-R⊥P-S-}[1⊥d]"), ascii=True)
    '3-{-R_|_P-S-}[1_|_d]'
    >>> format_structure(parse_structure("{-R∥R∥R-}+{-R∥R∥R-}"))
    '2-{-R∥R∥R-}'
    """
    if not isinstance(structure, Structure):
        raise TypeError(f"format_structure expects a Structure, got {type(structure).__name__}")
    symbols = _ASCII if ascii else {}
    merged = _merge_conditions(structure.assembly, len(structure.branches))
    own = [[] for _ in structure.branches]
    for c in merged:
        sym = _SYMBOL[c.kind]
        for b in c.branches:
            own[b] += [f"{a}{symbols.get(sym, sym)}{c.target}" for a in c.axes]
    terms = []
    for pattern, clauses in zip(structure.branches, own):
        if terms and terms[-1][0] == (pattern, clauses):
            terms[-1][1] += 1
        else:
            terms.append([(pattern, clauses), 1])
    text = "+".join((f"{count}-" if count > 1 else "") + _format_branch(pattern, symbols,
                                                                          clauses)
                    for (pattern, clauses), count in terms)
    conditions = []
    for c in merged:
        if not c.branches:
            axes = "all" if c.every else ",".join(map(str, c.axes))
            sym = _SYMBOL[c.kind]
            conditions.append(f"{axes}{symbols.get(sym, sym)}{c.target}")
    if conditions:
        text += "[" + ", ".join(conditions) + "]"
    return text


def looks_like_notation(text: str) -> bool:
    """A cheap test: is ``text`` meant as structure notation rather than a file name?

    True when the part before any ``;`` or ``[`` is made of joint letters,
    relations, counts, braces and ``+`` only (so ``3-RPS`` and ``R∥R∥R`` are
    notation, ``sarrus``, ``Sarrus`` and ``3-RPS.json`` are not).  A text
    that looks like notation may still fail to parse, with a helpful error.

    >>> [looks_like_notation(t) for t in ("6-UPS", "R||R||R", "3-{-R⊥P-S-}[1⊥d]", "sarrus",
    ...                                   "3-RPS.json", "legs/3-RPS", "")]
    [True, True, True, False, False, False, False]
    """
    if not isinstance(text, str):
        return False
    text = text.strip()
    if not text or any(ch in text for ch in "./\\"):
        return False
    head = text
    for stop in ";[":
        head = head.split(stop, 1)[0]
    head = head.replace("Pa", "")
    for spelling, _ in _SEPARATORS:
        head = head.replace(spelling, " ")
    if not any(ch in "RPHCUS" for ch in head) and "Pa" not in text:
        return False
    return all(ch in "RPHCUS0123456789{}+ " or ch.isspace() for ch in head)


# --------------------------------------------------------------------------
# building a generic instance


def _random_vector(basis, rng, bound):
    """A non-zero random integer combination of ``basis``, as primitive integers."""
    while True:
        coefficients = [rng.randint(-bound, bound) for _ in basis]
        v = tuple(sum((c * b[i] for c, b in zip(coefficients, basis)), Fraction(0))
                  for i in range(len(basis[0])))
        if any(v):
            return primitive(v)


_IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


# integer vector helpers: every drawn direction and point is integral
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _det(a, b, c):
    return _dot(a, _cross(b, c))


def _direction_entities(plan):
    """Direction-bearing entities to verify: real groups and Pa cranks, with their ⊥ sets."""
    resolved = plan.resolved
    neighbours = {r: set() for r in resolved.groups}
    for pair in resolved.perpendicular:
        a, b = tuple(pair)
        neighbours[a].add(b)
        neighbours[b].add(a)
    cranks = []
    for b, pattern in enumerate(plan.structure.branches):
        axis = 0
        for j, letter in enumerate(pattern.joints):
            axis += JOINT_AXES[letter]
            if letter == "Pa":
                key = ("crank", b, j)
                pivot = resolved.direction[("a", b, axis)]
                neighbours[key] = {pivot}
                cranks.append((key, pivot))
    return neighbours, cranks


def _fits(key, vector, drawn, neighbours, virtual):
    """Does ``vector`` for ``key`` have no accidental relation with the directions drawn?"""
    if key in virtual:
        return True
    others = [(k, v) for k, v in drawn.items() if k not in virtual and k != key]
    for k, v in others:
        if not any(_cross(vector, v)):
            return False
        if _dot(vector, v) == 0 and k not in neighbours[key] and key not in neighbours[k]:
            return False
    for (k1, v1), (k2, v2) in combinations(others, 2):
        if _det(vector, v1, v2) == 0 and not (neighbours[key] & neighbours[k1] & neighbours[k2]):
            return False
    return True


def _direction_order(plan, rng=None):
    """The order to draw parallel groups in: maximum-cardinality search.

    Next is the group with the most ⊥ neighbours drawn already; among those,
    groups of axes before named directions (a named direction is only a
    carrier of conditions, best fitted to the axes), then the most ⊥
    neighbours in all, then the least key.  With ``rng`` every tie after the
    first rule is broken at random instead.  Drawing a group right after
    what it must be ⊥ to keeps the instance as general as the relations
    allow: in ``3-{-R⊥P-S-}[1⊥d]`` d comes second and the other R axes stay
    free in its normal plane.
    """
    neighbours, _ = _direction_entities(plan)
    roots = sorted(plan.resolved.groups)
    rank = {r: i for i, r in enumerate(roots)}
    if rng is not None:
        tie = {r: rng.random() for r in roots}

        def priority(r):
            return (drawn[r], tie[r])
    else:
        def priority(r):
            return (drawn[r], r not in plan.virtual, len(neighbours[r]), -rank[r])
    drawn = {r: 0 for r in roots}
    order, remaining = [], set(roots)
    while remaining:
        pick = max(remaining, key=priority)
        remaining.discard(pick)
        order.append(pick)
        for n in neighbours[pick]:
            if n in drawn:
                drawn[n] += 1
    return tuple(order)


def _draw_directions(plan, order, rng):
    neighbours, cranks = _direction_entities(plan)
    drawn = {}
    for root in order:
        rows = [drawn[n] for n in neighbours[root] if n in drawn]
        basis = null_space(rows, 3) if rows else _IDENTITY
        if not basis:
            return None, None, ("the perpendicular relations cannot all hold in space "
                                f"(nothing is left for {plan.name(root)})")
        candidate = None
        for _ in range(_LOCAL_TRIES):
            candidate = _random_vector(basis, rng, _DIRECTION_BOUND)
            if _fits(root, candidate, drawn, neighbours, plan.virtual):
                break
        drawn[root] = candidate
    crank_vectors = {}
    for key, pivot in cranks:
        basis = null_space([drawn[pivot]], 3)
        candidate = None
        for _ in range(_LOCAL_TRIES):
            candidate = _random_vector(basis, rng, _DIRECTION_BOUND)
            if _fits(key, candidate, {**drawn, **crank_vectors}, neighbours, plan.virtual):
                break
        crank_vectors[key] = candidate
    return drawn, crank_vectors, None


def _point_entities(plan):
    """Common points and S centres: ``[(line roots, S joints (b, j))]``.

    A common point has two or more lines, or S centres placed there by an
    ``@`` condition; every other S centre is a point of its own.
    """
    resolved = plan.resolved
    entities = [[set(point), []] for point in resolved.points if len(point) >= 2]
    for line_keys, s_joints in plan.s_points:
        roots = {resolved.line[k] for k in line_keys}
        entity = next((e for e in entities if roots & e[0]), None)
        if entity is None:
            entities.append([roots, list(s_joints)])
        else:
            entity[0] |= roots
            entity[1] += list(s_joints)
    placed = {s for _, joints in entities for s in joints}
    for b, pattern in enumerate(plan.structure.branches):
        for j, letter in enumerate(pattern.joints):
            if letter == "S" and (b, j) not in placed:
                entities.append([set(), [(b, j)]])
    return [(frozenset(lines), tuple(joints)) for lines, joints in entities]


def _draw_positions(plan, directions, rng):
    """Exact points: a random solution of the linear incidence conditions."""
    resolved = plan.resolved
    lines = sorted(resolved.lines)
    entities = _point_entities(plan)
    column = {root: 3 * i for i, root in enumerate(lines)}
    offset = 3 * len(lines)
    ncols = offset + 3 * len(entities)
    rows = []
    for e, (point, _) in enumerate(entities):
        for root in sorted(point):
            d = directions[resolved.direction[root]]
            # (P − B) × d = 0, one row per component
            for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
                row = [Fraction(0)] * ncols
                # component i of x × d is x_j d_k − x_k d_j
                for var, sign in ((offset + 3 * e, 1), (column[root], -1)):
                    row[var + j] += sign * d[k]
                    row[var + k] -= sign * d[j]
                rows.append(row)
    basis = null_space(rows, ncols) if rows else tuple(
        tuple(Fraction(int(i == c)) for i in range(ncols)) for c in range(ncols))
    values = [Fraction(0)] * ncols
    for vector in basis:
        c = rng.randint(-_POSITION_BOUND, _POSITION_BOUND)
        if c:
            values = [x + c * y for x, y in zip(values, vector)]

    def point(start):
        return tuple(values[start:start + 3])

    points = [point(offset + 3 * e) for e in range(len(entities))]
    # a line through a common point is based there: the same line, simpler numbers
    bases = {root: next((points[e] for e, (through, _) in enumerate(entities) if root in through),
                        point(column[root])) for root in lines}
    used = [x for p in list(bases.values()) + points for x in p]
    # one homothety about the origin makes every coordinate a small integer
    denominator = math.lcm(*(x.denominator for x in used)) if used else 1
    common = math.gcd(*(int(x * denominator) for x in used)) if used else 1
    factor = Fraction(denominator, common or 1)

    def integral(p):
        return tuple(int(x * factor) for x in p)

    return ({root: integral(p) for root, p in bases.items()}, entities,
            [integral(p) for p in points])


def _accidental(plan, directions, cranks, bases, entities, points):
    """Every relation that holds in the drawn geometry but was not stated.

    Returns ``{key: (level, message)}``; ``level`` is ``"direction"`` for
    relations among directions alone (parallel, perpendicular, coplanar),
    ``"position"`` for the others.
    """
    resolved, name = plan.resolved, plan.name
    neighbours, _ = _direction_entities(plan)
    found = {}

    def note(level, key, message):
        found.setdefault(key, (level, message))

    vectors = [(r, directions[r]) for r in sorted(resolved.groups) if r not in plan.virtual]
    vectors += sorted(cranks.items())
    for (k1, v1), (k2, v2) in combinations(vectors, 2):
        if not any(_cross(v1, v2)):
            note("direction", ("∥", k1, k2), f"{name(k1)} ∥ {name(k2)}")
            continue
        stated = k2 in neighbours[k1] or k1 in neighbours[k2]
        if (_dot(v1, v2) == 0) != stated:
            note("direction", ("⊥", k1, k2), f"{name(k1)} ⊥ {name(k2)}")
    # a named direction no axis follows (every axis ⊥ it) must still be a direction of
    # its own: parallel to another named direction or to an axis group it would state more
    for r in sorted(plan.virtual):
        for k, v in [(g, directions[g]) for g in sorted(resolved.groups) if g != r]:
            if not any(_cross(directions[r], v)) and ("∥", k, r) not in found:
                note("direction", ("∥named", r, k), f"{name(r)} ∥ {name(k)}")
    for (k1, v1), (k2, v2), (k3, v3) in combinations(vectors, 3):
        if _det(v1, v2, v3) == 0 and not (neighbours[k1] & neighbours[k2] & neighbours[k3]):
            note("direction", ("coplanar", k1, k2, k3),
                 f"the directions of {name(k1)}, {name(k2)} and {name(k3)} are coplanar")
    lines = sorted(resolved.lines)
    meets = [point for point, _ in entities]
    for l1, l2 in combinations(lines, 2):
        d1, d2 = directions[resolved.direction[l1]], directions[resolved.direction[l2]]
        gap = _sub(bases[l2], bases[l1])
        if not any(_cross(d1, d2)):
            if not any(_cross(gap, d1)):
                note("position", ("coaxial", l1, l2), f"{name(l1)} and {name(l2)} are coaxial")
        elif _dot(gap, _cross(d1, d2)) == 0 and not any(l1 in p and l2 in p for p in meets):
            note("position", ("meet", l1, l2), f"{name(l1)} and {name(l2)} intersect")

    def label(e):
        point, s_joints = entities[e]
        if s_joints and not point:
            return "the centre of " + ", ".join(_joint_name(plan.structure, *s)
                                                for s in s_joints)
        return "the common point of " + ", ".join(
            [name(k) for k in sorted(point)] + [_joint_name(plan.structure, *s) for s in s_joints])

    for e1, e2 in combinations(range(len(entities)), 2):
        if points[e1] == points[e2]:
            note("position", ("same", e1, e2), f"{label(e1)} and {label(e2)} are the same point")
    for e, (point, _) in enumerate(entities):
        for root in lines:
            d = directions[resolved.direction[root]]
            if root not in point and not any(_cross(_sub(points[e], bases[root]), d)):
                note("position", ("through", root, e), f"{name(root)} passes through {label(e)}")
    for e1, e2, e3 in combinations(range(len(entities)), 3):
        if not any(_cross(_sub(points[e2], points[e1]), _sub(points[e3], points[e1]))):
            sets = [entities[e][0] for e in (e1, e2, e3)]
            if not (sets[0] & sets[1] & sets[2]):
                note("position", ("collinear", e1, e2, e3),
                     f"{label(e1)}, {label(e2)} and {label(e3)} are collinear")
    return found


def _mechanism(plan, directions, cranks, bases, entities, points, pitches, name):
    resolved, structure = plan.resolved, plan.structure
    parallel = structure.is_parallel

    def exact(v):
        return tuple(Fraction(x) for x in v)

    def line_point(key):
        root = resolved.line[key]
        for e, (point, _) in enumerate(entities):
            if root in point:
                return exact(points[e])
        return exact(bases[root])

    def direction(key):
        return exact(directions[resolved.direction[key]])

    s_centres = {s: exact(points[e]) for e, (_, s_joints) in enumerate(entities)
                 for s in s_joints}
    branches = []
    for b, pattern in enumerate(structure.branches):
        joints, axis = [], 1
        for j, letter in enumerate(pattern.joints):
            key = ("a", b, axis)
            joint_name = _joint_name(structure, b, j)
            if letter in ("R", "C"):
                joint = Joint(letter, joint_name, axis=direction(key), point=line_point(key))
            elif letter == "H":
                joint = Joint("H", joint_name, axis=direction(key), point=line_point(key),
                              pitch=pitches[(b, j)])
            elif letter == "P":
                joint = Joint("P", joint_name, axis=direction(key))
            elif letter == "Pa":
                joint = Joint("Pa", joint_name, axis=direction(key),
                              crank=exact(cranks[("crank", b, j)]))
            elif letter == "U":
                second = ("a", b, axis + 1)
                both = {resolved.line[key], resolved.line[second]}
                centre = next(points[e] for e, (point, _) in enumerate(entities)
                              if both <= point)
                joint = Joint("U", joint_name, axes=(direction(key), direction(second)),
                              point=exact(centre))
            else:
                joint = Joint("S", joint_name, point=s_centres[(b, j)])
            joints.append(joint)
            axis += JOINT_AXES[letter]
        branches.append(Branch(f"leg {b + 1}" if parallel else "chain", tuple(joints)))
    return Mechanism(name, tuple(branches))


def build_mechanism(text_or_structure, *, seed: int = 0, name: str | None = None) -> Mechanism:
    """A generic instance of a structure, with exact rational geometry.

    Directions and points are small integers drawn from
    ``random.Random(seed)``: parallel groups share one direction, a
    direction that must be ⊥ others is drawn in their orthogonal complement,
    common points and coaxial lines come from an exact solution of the
    incidence conditions.  The instance is then checked exactly for any
    relation that was not asked for (see the module docstring) and drawn
    again if it has one; direction relations the stated ones force are
    accepted and listed in ``notes``.  ``reference_point`` is left ``None``.

    Parameters
    ----------
    text_or_structure : str or Structure
    seed : int, optional
        The same seed gives the same mechanism.
    name : str, optional
        The mechanism's name; by default the canonical structure text.

    Raises
    ------
    NotationError
        When the text cannot be read, or the relations cannot all hold in
        space, or every draw has an unstated relation among positions (the
        relations force it, or the builder cannot draw them: three lines
        meeting pairwise at three different points, say).

    Examples
    --------
    >>> m = build_mechanism("3-{-R-R-R-; concurrent(1,2,3)}[all@o]", seed=3)
    >>> len({j.point for b in m.branches for j in b.joints})
    1
    >>> m = build_mechanism("U-P-U; 1∥5, 2∥4")
    >>> u1, p, u2 = m.branches[0].joints
    >>> u1.axes == (u2.axes[1], u2.axes[0]), [j.name for j in (u1, p, u2)]
    (True, ['U1', 'P2', 'U3'])
    """
    if isinstance(text_or_structure, str):
        structure = parse_structure(text_or_structure)
    elif isinstance(text_or_structure, Structure):
        structure = text_or_structure
    else:
        raise TypeError(f"build_mechanism expects notation text or a Structure, "
                        f"got {type(text_or_structure).__name__}")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if name is not None and not isinstance(name, str):
        raise TypeError(f"name must be a string or None, got {name!r}")
    try:
        plan = _plan(structure)
    except _Conflict as conflict:
        raise NotationError(f"contradictory relations: {conflict}") from None
    text = format_structure(structure)
    rng = random.Random(seed)
    geometry, found, problems = _search(plan, rng)
    if geometry is None:
        worst = max(problems, key=problems.get)
        if worst.startswith("the perpendicular relations"):
            advice = "change the relations"
        else:
            advice = ("the stated relations may force it (then state it), or ask for lines the "
                      "builder cannot draw (such as three lines meeting pairwise at three "
                      "points)")
        raise NotationError(f"cannot build a generic instance of {text!r}: in {problems[worst]} "
                            f"of {_ATTEMPTS} draws {worst}; {advice}")
    pitches = {(b, j): Fraction(rng.choice((-1, 1)) * rng.randint(1, 9), rng.randint(1, 4))
               for b, pattern in enumerate(structure.branches)
               for j, letter in enumerate(pattern.joints) if letter == "H"}
    mechanism = _mechanism(plan, *geometry, pitches, text if name is None else name)
    return replace(mechanism, notes=_implied_note(found))


def _search(plan, rng):
    """Draw until an instance has no unstated relation, or only forced ones.

    Returns ``(geometry, implied relations, problems seen)``; ``geometry`` is
    None when every draw had a relation that was not stated and not forced.
    Draws use one direction order at a time (:func:`_direction_order`, then
    randomised ones); when relations are forced, a few orders are compared
    and the instance with the fewest implied relations is kept.
    """
    problems, best, draws = {}, None, 0
    for k in range(_ORDERS):
        order = _direction_order(plan, rng if k else None)
        evidence = []
        while draws < _ATTEMPTS and len(evidence) < _DRAWS_PER_ORDER:
            draws += 1
            directions, cranks, problem = _draw_directions(plan, order, rng)
            if problem is not None:
                # the perpendicular relations got stuck in this order: try another
                problems[problem] = problems.get(problem, 0) + 1
                break
            bases, entities, points = _draw_positions(plan, directions, rng)
            found = _accidental(plan, directions, cranks, bases, entities, points)
            geometry = (directions, cranks, bases, entities, points)
            if not found:
                return geometry, {}, problems
            evidence.append(found)
            implied = _implied(evidence)
            if implied and set(found) <= set(implied):
                if best is None or _cost(found) < _cost(best[1]):
                    best = (geometry, found)
                break
            for _, message in found.values():
                problems[message] = problems.get(message, 0) + 1
        if draws >= _ATTEMPTS or (best is not None and k + 1 >= _ORDERS_WHEN_FORCED
                                  and not _cost(best[1])[0]):
            break
    if best is not None:
        return best[0], best[1], problems
    return None, None, problems


def _cost(found):
    """How special an instance with implied relations is: first the named directions
    parallel to something (two names mean two directions: ``[1∥d, 2⊥d2]`` where d2 ∥ d
    would also solve the relations), then the number of relations."""
    return sum(1 for key in found if key[0] == "∥named"), len(found)


def _implied_note(found):
    """The mechanism's note on implied relations (coplanarity that a ∥ explains left out)."""
    if not found:
        return ()
    parallel = {frozenset(key[1:]) for key in found if key[0] == "∥"}
    shown = [found[key][1] for key in sorted(found, key=repr)
             if not (key[0] == "coplanar" and
                     any(frozenset(p) in parallel for p in combinations(key[1:], 2)))]
    return ("relations implied by the structure, true in every instance: " +
            "; ".join(shown),)


def _implied(evidence):
    """Direction relations found in every one of enough independent draws: forced ones.

    A relation among directions that the stated ones do not force holds at a
    random draw with small probability, so one that holds in every one of
    :data:`_EVIDENCE` draws is taken as implied (the random-evaluation test
    of a polynomial identity).  Relations involving positions are never
    taken as implied: drawing directions before positions can itself force
    them.
    """
    if len(evidence) < _EVIDENCE:
        return ()
    common = set(evidence[0])
    for found in evidence[1:]:
        common &= set(found)
    return tuple(key for key in common if evidence[0][key][0] == "direction")
