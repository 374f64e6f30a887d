"""The translations of a branch pattern as named subspaces, and their generic rank.

The machinery of :mod:`gapoc.rules.union`: small views of an
:class:`~gapoc.axis_pattern.AxisPattern` (rotation classes, declared
perpendicularity, the rank of rotation directions, rule 1), the generic
position counting (:func:`span_dim`, :func:`atom_rank`) and the translation
rules, each a small pure function that returns its *atoms* — generic
vectors of named subspaces — with a note for the rule trace
(:data:`TRANSLATION_RULES`).  The rules are stated in the docstring of
:mod:`gapoc.rules.union`.

Examples
--------
>>> from gapoc.axis_pattern import parse_key
>>> rrr = parse_key("R.R.R|0.0.0|||")
>>> atoms = [a for rule in TRANSLATION_RULES for found, _ in rule[1](rrr) for a in found]
>>> atoms, atom_rank(rrr, atoms)
([('plane', 0), ('plane', 0)], 2)
"""

from __future__ import annotations

from itertools import combinations

from gapoc.axis_pattern import PRISMATIC

__all__ = [
    "ROTATIONAL",
    "KINDS",
    "TRANSLATION_RULES",
    "rotation_classes",
    "direction_rank",
    "span_dim",
    "atom_rank",
    "atom_inside",
    "atom_text",
    "axis_label",
    "class_label",
    "parallel_axis_atoms",
    "dependent_direction_atoms",
    "prismatic_atoms",
]

ROTATIONAL = ("R", "H")
KINDS = ("R", "P", "Pa", "H")

# atom descriptors: ("line", c) a line ∥ class c; ("plane", ref) the plane ⊥ ref, where
# ref is a class number, ("centres", g, h) the line of two centres or ("common", g, h) the
# common direction of two U planes; ("space",) all of R³.
_SPACE = ("space",)
_SUP = {1: "¹", 2: "²", 3: "³"}


def axis_label(pattern, axis) -> str:
    return f"{pattern.kinds[axis]}{axis + 1}"


def class_label(pattern, c, prefer=ROTATIONAL) -> str:
    """The first axis of class ``c`` of a kind in ``prefer``, else its first axis."""
    axes = [i for i, k in enumerate(pattern.classes) if k == c]
    preferred = [i for i in axes if pattern.kinds[i] in prefer]
    return axis_label(pattern, (preferred or axes)[0])


def _group_of(pattern):
    """``{axis: group index}`` for axes in concurrent groups."""
    return {axis: g for g, group in enumerate(pattern.concurrent) for axis in group}


def _point(pattern, axis):
    """The point an axis passes through: a shared centre or its own point."""
    groups = _group_of(pattern)
    return ("centre", groups[axis]) if axis in groups else ("free", axis)


def rotation_classes(pattern) -> list[int]:
    """The classes of the rotation axes (R, H), in order of first appearance.

    >>> from gapoc.axis_pattern import parse_key
    >>> rotation_classes(parse_key("R.P.R.R|0.1.0.2|||"))
    [0, 2]
    """
    out = []
    for kind, c in zip(pattern.kinds, pattern.classes):
        if kind in ROTATIONAL and c not in out:
            out.append(c)
    return out


def _perp(pattern, a, b) -> bool:
    """Whether the direction ``a`` is declared perpendicular to ``b``.

    ``a`` is a class; ``b`` a class or a derived reference.  The line of two
    centres is generic (perpendicular to nothing); the common direction of
    two U planes is perpendicular to a class perpendicular to both axes of
    one of the two U.
    """
    if isinstance(b, int):
        return a != b and tuple(sorted((a, b))) in pattern.perpendicular
    if b[0] == "common":
        for g in b[1:]:
            axes = pattern.concurrent[g]
            if all(_perp(pattern, a, pattern.classes[i]) for i in axes):
                return True
    return False


def direction_rank(pattern, classes) -> int:
    """Rule 1: the rank of the directions of ``classes`` (distinct, generic but for ⊥).

    Three classes are coplanar only when a fourth class is declared
    perpendicular to all three.

    >>> from gapoc.axis_pattern import parse_key
    >>> direction_rank(parse_key("R.R.R.R|0.1.2.3|||"), [0, 1, 2, 3])
    3
    """
    classes = sorted(set(classes))
    if len(classes) <= 2:
        return len(classes)
    everything = set(pattern.classes)
    for triple in combinations(classes, 3):
        if not any(all(_perp(pattern, c, x) for c in triple) for x in everything - set(triple)):
            return 3
    return 2


# --------------------------------------------------------------------------
# generic position: sums of named subspaces, ranks of generic atoms


def span_dim(pattern, descriptors) -> int:
    """The dimension of the sum of named subspaces of R³ in generic position.

    >>> from gapoc.axis_pattern import parse_key
    >>> p = parse_key("R.R.R.P|0.0.0.1|0-1||")
    >>> span_dim(p, [("plane", 0), ("line", 1)]), span_dim(p, [("plane", 0), ("line", 0)])
    (2, 3)
    """
    descriptors = list(descriptors)
    if not descriptors:
        return 0
    if any(d[0] == "space" for d in descriptors):
        return 3
    normals = {d[1] for d in descriptors if d[0] == "plane"}
    lines = {d[1] for d in descriptors if d[0] == "line"}
    if len(normals) >= 2:
        return 3
    if normals:
        (normal,) = normals
        return 3 if any(not _perp(pattern, a, normal) for a in lines) else 2
    return direction_rank(pattern, lines)


def atom_rank(pattern, atoms, spans=None) -> int:
    """The rank of generic vectors drawn from the named subspaces ``atoms``.

    ``min over subsets J of dim(Σ_J) + |atoms − J|`` (generic vectors in
    given subspaces).  ``spans`` (a dict the caller keeps for one pattern)
    holds :func:`span_dim` of each set of subspaces met, which depends on the
    set alone: a rule that adds atoms to a list then finds the sums of the
    old subsets there.

    >>> from gapoc.axis_pattern import parse_key
    >>> p = parse_key("R.R.R|0.0.0|||")
    >>> atom_rank(p, [("plane", 0)] * 3), atom_rank(p, [("plane", 0), ("line", 0)])
    (2, 2)
    """
    atoms = list(atoms)
    best = len(atoms)
    for size in range(1, len(atoms) + 1):
        for subset in combinations(range(len(atoms)), size):
            chosen = [atoms[i] for i in subset]
            if spans is None:
                value = span_dim(pattern, chosen)
            else:
                named = frozenset(chosen)
                if named not in spans:
                    spans[named] = span_dim(pattern, chosen)
                value = spans[named]
            value += len(atoms) - size
            best = min(best, value)
    return best


def atom_inside(pattern, atom, normal) -> bool:
    """Whether the subspace of ``atom`` lies in the plane ⊥ class ``normal``."""
    if atom[0] == "plane":
        return atom[1] == normal
    if atom[0] == "line":
        return _perp(pattern, atom[1], normal)
    return False


def atom_text(pattern, atom) -> str:
    if atom[0] == "line":
        return f"t¹(∥{class_label(pattern, atom[1], ('P',))})"
    if atom[0] == "space":
        return "t¹"
    ref = atom[1]
    if isinstance(ref, int):
        return f"t¹(⊥{class_label(pattern, ref, KINDS)})"
    if ref[0] == "centres":
        return "t¹(⊥O1O2)"
    return "t¹(⊥(U1∩U2))"


# --------------------------------------------------------------------------
# the translation rules: each returns ((atoms, note), ...), one entry per contribution


def _members(pattern):
    """``{class: [(axis, point, kind), ...]}`` for the rotation axes."""
    out = {}
    for axis, (kind, c) in enumerate(zip(pattern.kinds, pattern.classes)):
        if kind in ROTATIONAL:
            out.setdefault(c, []).append((axis, _point(pattern, axis), kind))
    return out


def _centre_first(members):
    """The member to measure a class from: the one at the first centre, else the first."""
    at_centres = [m for m in members if m[1][0] == "centre"]
    return min(at_centres, key=lambda m: m[1][1]) if at_centres else members[0]


def parallel_axis_atoms(pattern) -> tuple:
    """Rules 4, 8 and 9: translations from parallel rotation axes of one class.

    Each class with k axes gives k − 1 differences, measured from its axis at
    the first centre (else its first axis).  A difference between two
    centres is shared by every class with axes at both (rule 9).

    >>> from gapoc.axis_pattern import parse_key
    >>> for atoms, note in parallel_axis_atoms(parse_key("R.R.R|0.0.0|||")):
    ...     print(atoms, note)
    (('plane', 0), ('plane', 0)) rule 4: R1∥R2∥R3 → t²(⊥R1)
    >>> parallel_axis_atoms(parse_key("R.R.R.R|0.1.1.0||0-1,2-3|"))[0][0]
    (('plane', ('centres', 0, 1)), ('plane', ('centres', 0, 1)))
    """
    out = []
    between = {}
    for c, members in _members(pattern).items():
        if len(members) < 2:
            continue
        root = _centre_first(members)
        plain, pitched = [], []
        for other in members:
            if other is root:
                continue
            if "H" in (root[2], other[2]):
                pitched.append(other)
            elif root[1][0] == "centre" and other[1][0] == "centre":
                key = tuple(sorted((root[1][1], other[1][1])))
                between.setdefault(key, []).append((c, _pair_names(pattern, root, other)))
            else:
                plain.append(other)
        normal = class_label(pattern, c)
        if plain:
            names = "∥".join(axis_label(pattern, m[0]) for m in sorted([root] + plain))
            k = len(plain)
            out.append(((("plane", c),) * k, f"rule 4: {names} → t{_SUP[min(k, 2)]}(⊥{normal})"))
        if pitched:
            names = "∥".join(axis_label(pattern, m[0]) for m in sorted([root] + pitched))
            out.append(((_SPACE,) * len(pitched),
                        f"rule 8: {names} with a pitch → t{_SUP[min(len(pitched), 3)]} off the "
                        f"plane ⊥{normal}"))
    for (g, h), shared in sorted(between.items()):
        if len(shared) == 1:
            (c, names), = shared
            out.append(((("plane", c),), f"rule 4: {names} → t¹(⊥{class_label(pattern, c)})"))
        else:
            names = ", ".join(n for _, n in shared)
            out.append(((("plane", ("centres", g, h)),) * 2,
                        f"rule 9: {names} through two centres → t²(⊥O1O2)"))
    return tuple(out)


def _pair_names(pattern, a, b) -> str:
    return "∥".join(axis_label(pattern, m[0]) for m in sorted((a, b)))


def dependent_direction_atoms(pattern) -> tuple:
    """Rule 10: translations from dependencies among more than three rotation directions.

    Every rotation class is represented by one axis (at its first centre when
    it has one); the representatives are grouped by point, the largest
    group is the base.

    >>> from gapoc.axis_pattern import parse_key
    >>> dependent_direction_atoms(parse_key("R.R.R.R|0.1.2.3|||"))[0][0]
    (('space',),)
    >>> dependent_direction_atoms(parse_key("R.R.R.R|0.1.2.3||1-2-3|"))[0]
    ((('plane', 0),), 'rule 10: R1 against the S → t¹(⊥R1)')
    >>> dependent_direction_atoms(parse_key("R.P.R.R|0.1.2.3|0-1,1-2,1-3|2-3|"))[0][0]
    (('plane', 0),)
    """
    classes = rotation_classes(pattern)
    extra = len(classes) - direction_rank(pattern, classes)
    if extra <= 0:
        return ()
    groups = {}
    for c, members in _members(pattern).items():
        _, point, kind = _centre_first(members)
        groups.setdefault(point, []).append((c, kind))
    order = sorted(groups, key=lambda p: (-len(groups[p]), p[0] != "centre", p[1]))
    base, others = order[0], order[1:]
    out = []
    lone_against_u = len(groups[base]) == 2 and len(others) == 1 and len(groups[others[0]]) == 1
    if len(groups[base]) >= 3 or lone_against_u:
        # every axis but one through one centre: Σ aᵢ pᵢ × sᵢ = a (p − O) × s ⊥ the lone s
        for point in others:
            members = groups[point]
            if len(members) == 1:
                (c, kind), = members
                name = class_label(pattern, c)
                what = "the S" if len(groups[base]) >= 3 else "the U, coplanar directions"
                if kind == "H":
                    out.append(((_SPACE,), f"rule 10: {name} (pitch) against {what} → t¹"))
                else:
                    out.append(((("plane", c),),
                                f"rule 10: {name} against {what} → t¹(⊥{name})"))
            else:
                key = ("centres",) + tuple(sorted((base[1], point[1])))
                out.append(((("plane", key),) * 2, "rule 10: a U against the S → t²(⊥O1O2)"))
        return tuple(out)
    if len(groups[base]) == 2:
        for point in others:
            if len(groups[point]) == 2:
                key = ("common",) + tuple(sorted((base[1], point[1])))
                out.append(((("plane", key),),
                            "rule 10: U against U, dependent directions → t¹(⊥(U1∩U2))"))
    generic = extra - len(out)
    if generic:
        out.append(((_SPACE,) * generic,
                    f"rule 10: {len(classes)} rotation directions, {generic} more "
                    f"dependenc{'y' if generic == 1 else 'ies'} → {generic} generic t¹"))
    return tuple(out)


def prismatic_atoms(pattern) -> tuple:
    """Rules 2, 5 and 7: a P gives t¹(∥P), a Pa a generic t¹ in the plane ⊥ its pivots.

    One entry per joint; whether it adds a translation (rule 2) or not
    (rule 7) is decided when it is united.

    >>> from gapoc.axis_pattern import parse_key
    >>> prismatic_atoms(parse_key("R.R.Pa.R|0.0.1.0|0-1||"))
    (((('plane', 1),), 'Pa3'),)
    >>> prismatic_atoms(parse_key("R.P|0.0|||0-1"))[0][1]
    'P2 (rule 5: R1, P2 on one line, a C)'
    """
    out = []
    coaxial = {b: a for a, b in pattern.coaxial}
    for axis, (kind, c) in enumerate(zip(pattern.kinds, pattern.classes)):
        if kind not in PRISMATIC:
            continue
        name = axis_label(pattern, axis)
        if axis in coaxial:
            name += f" (rule 5: {axis_label(pattern, coaxial[axis])}, {name} on one line, a C)"
        out.append(((("line", c) if kind == "P" else ("plane", c),), name))
    return tuple(out)


TRANSLATION_RULES = (
    ("parallel axes", parallel_axis_atoms),
    ("dependent directions", dependent_direction_atoms),
    ("prismatic joints", prismatic_atoms),
)
"""The sources of independent translations, in the order they are united."""
