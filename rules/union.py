"""Yang's union rules for a single open chain, applied symbolically to a branch pattern.

:func:`predict_poc` reads a :class:`gapoc.synth.patterns.BranchPattern` (joint
kinds from the base, parallel classes, perpendicular class pairs, concurrent
groups, coaxial pairs) and predicts the POC numbers of a generic instance —
``dim``, ``rotations``, ``translations`` (independent) and
``translation_span`` (independent and derived) — with a trace of the rules
used and a Yang-style text.  Nothing here touches coordinates: every
decision is a rule on the pattern's relations, stated for generic position
(generic points, generic reference point o′, directions generic apart from
the stated relations), so comparing it with the GA engine
(:func:`gapoc.synth.branches.branch_record`) is an independent check.

The rules (numbered as in ``/work/shared/YANG.md``)
----------------------------------------------------
rule 1 (rotations)
    r = rank of the directions of the rotation classes (R, H): one per
    class up to 3, unless three classes are all declared perpendicular to a
    common class (then they are coplanar).
rule 2 / 7 (prismatic translations)
    a P adds t¹(∥P); a Pa adds t¹ in the plane ⊥ its pivots (a generic
    direction of that plane, the circle's tangent).  Each adds an
    independent translation unless it already lies in the translations
    found so far (a P ⊥ R after {-R∥R∥R-} adds nothing; P ∥ R gives t³).
rule 3 (derived translations)
    a rotation about an axis missing o′ moves o′: it counts in
    ``translation_span`` but not in ``translations`` (see rule 10).
rule 4 (parallel axes)
    k parallel R of one class through distinct points give k − 1
    independent translations ⊥ R (t¹ for R∥R, t²(⊥R) for R∥R∥R), each a
    generic direction of the plane ⊥ R.  An H in the class adds its pitch:
    the translation leaves that plane.
rule 5 (coaxial joints)
    a C (R and P on one line) is R plus P ∥ R: the shared line adds
    nothing beyond the parallelism.
rule 6 (concurrent axes)
    axes through one point share that point: a U or S adds rotations and
    only derived translations; an S with nothing else is spherical,
    ``[t^2(derived); r^3]``.
rule 8 (helical joint)
    an H adds r¹(∥H) and a translation tied to it (its pitch): dim 1.
rule 9 (nonlinear: groups with parallel axes)
    two concurrent groups (U at O1 and U at O2) whose axes are pairwise
    parallel (U-U with 1∥3, 2∥4; the Tsai leg) give the two translations
    O1O2 × R, which span the plane ⊥ O1O2, not a plane ⊥ an axis.
rule 10 (nonlinear: dependent rotation directions)
    with more than three rotation classes the directions are dependent;
    each dependency Σ aᵢ sᵢ = 0 turns the derived translations of the
    groups into one independent translation Σ aᵢ pᵢ × sᵢ.  Its direction:
    generic when at least two groups off the base group take part; ⊥ the
    lone axis when the base group is an S ({-S-R-}); ⊥ the common direction
    of the two U planes for {-U-U-} (one translation); the whole plane
    ⊥ O1O2 for {-S-U-}.
    The translation span (rules 3 and 10 together) is then fixed by the
    numbers.  It is dim minus the number of independent rotations about
    lines through o′ that the set contains; at a generic o′ that number is
    max(0, dim − 3) except for the two structures whose rotations move o′
    only in a plane — planar (r = 1, every translation ⊥ the axis, no
    pitch) and spherical (t = 0, r = 3, every axis through one point) — so
    the span is ``min(3, t + r)``, and 2 for those two.
saturation
    dim = r + t ≤ min(6, Σf); dim < Σf is a rank-degenerate chain.

Generic position
----------------
The translations are collected as *atoms*, each a generic vector of a
named subspace — a line ∥ a class, the plane ⊥ a class, the plane ⊥ the
line of two centres, the plane ⊥ the common direction of two U planes, or
all of R³ — and their rank is the rank of generic vectors drawn from
subspaces: ``min over subsets J of dim(Σ_J) + |rest|``.  Sums of named
subspaces follow the counting rules of generic position: two different
planes fill R³; a line fills a plane out to R³ unless a stated
perpendicularity puts it in the plane.

Range
-----
``tests/test_union_rules.py`` checks the rules against the engine on every
pattern of :func:`gapoc.synth.patterns.enumerate_patterns` with up to four
joints, on a deterministic sample of the five-joint ones and on a sample
with helical joints.  Within that range (at most five rotation axes, at
most two concurrent groups) no family of axes is in static equilibrium
beyond what rules 4, 9 and 10 count.  Longer chains are predicted by the
same rules (two S through different centres share only the rotation about
O1O2, which the plane ⊥ O1O2 of rule 10 accounts for), but chains with six
or more rotation axes may hold dependencies these rules do not detect.

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> poc = predict_poc(parse_key("R.R.R|0.0.0|||"))
>>> poc.numbers, poc.text
((3, 1, 2, 2), '[t^2(⊥R1); r^1(∥R1)]')
>>> predict_key("R.R.R.P|0.0.0.0|||").text
'[t^3; r^1(∥R1)]'
>>> predict_key("R.R.R.P|0.0.0.1|0-1||").numbers
(3, 1, 2, 2)
>>> tsai = predict_key("R.R.P.R.R|0.1.2.1.0||0-1,3-4|")
>>> tsai.numbers, tsai.text
((5, 2, 3, 3), '[t^3; r^2(∥◇(R1,R2))]')
>>> for line in predict_key("R.R.R.R|0.0.1.1|||").rule_trace:
...     print(line)
rule 1: 2 rotation classes → r^2
rule 4: R1∥R2 → t¹(⊥R1), t → 1
rule 4: R3∥R4 → t¹(⊥R3), t → 2
rule 10: t=2, r=2, derived translations fill the rest → translation span 3
saturation: dim 4 = Σf 4

References
----------
.. [1] T.-L. Yang, A. Liu, H. Shen, L. Hang, Y. Luo, Q. Jin, *Topology Design
   of Robot Mechanisms*, Springer 2018, ch. 3 (POC equations, union rules).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

from gapoc.errors import NotationError

__all__ = [
    "PredictedPOC",
    "predict_poc",
    "predict_key",
    "rotation_classes",
    "direction_rank",
    "span_dim",
    "atom_rank",
    "parallel_axis_atoms",
    "dependent_direction_atoms",
    "prismatic_atoms",
    "translation_span_rule",
    "TRANSLATION_RULES",
]

ROTATIONAL = ("R", "H")
PRISMATIC = ("P", "Pa")
KINDS = ("R", "P", "Pa", "H")

# atom descriptors: ("line", c) a line ∥ class c; ("plane", ref) the plane ⊥ ref, where
# ref is a class number, ("centres", g, h) the line of two centres or ("common", g, h) the
# common direction of two U planes; ("space",) all of R³.
_SPACE = ("space",)
_SUP = {1: "¹", 2: "²", 3: "³"}


@dataclass(frozen=True)
class PredictedPOC:
    """The POC numbers predicted by the union rules, the rules used and Yang's text."""

    dim: int
    rotations: int
    translations: int
    translation_span: int
    rule_trace: tuple
    text: str

    @property
    def numbers(self):
        """``(dim, rotations, translations, translation_span)`` as the engine's record."""
        return (self.dim, self.rotations, self.translations, self.translation_span)

    @property
    def derived(self) -> int:
        """Translations that exist only through rotations about axes missing o′."""
        return self.translation_span - self.translations


# --------------------------------------------------------------------------
# validation and small views of a pattern


def _validate(pattern):
    for field in ("kinds", "classes", "perpendicular", "concurrent", "coaxial"):
        if not hasattr(pattern, field):
            raise NotationError(f"a branch pattern needs the field {field!r}; "
                                f"got {type(pattern).__name__}")
    kinds, classes = tuple(pattern.kinds), tuple(pattern.classes)
    if not kinds:
        raise NotationError("a branch pattern needs at least one joint")
    bad = [k for k in kinds if k not in KINDS]
    if bad:
        raise NotationError(f"unknown joint kind {bad[0]!r}; allowed: {', '.join(KINDS)}")
    if len(classes) != len(kinds):
        raise NotationError(f"{len(kinds)} joints but {len(classes)} classes")
    known = set(classes)
    for pair in pattern.perpendicular:
        if len(pair) != 2 or not set(pair) <= known or pair[0] == pair[1]:
            raise NotationError(f"perpendicular pair {pair!r} must name two different classes "
                                f"of {sorted(known)}")
    seen = set()
    for group in pattern.concurrent:
        if len(group) < 2 or any(not 0 <= i < len(kinds) or kinds[i] != "R" for i in group):
            raise NotationError(f"concurrent group {group!r} must list two or more R axes")
        if len({classes[i] for i in group}) != len(group) or seen & set(group):
            raise NotationError(f"concurrent group {group!r} needs non-parallel axes that "
                                f"belong to no other group")
        seen |= set(group)
    for pair in pattern.coaxial:
        a, b = pair
        if not (0 <= a < len(kinds) and 0 <= b < len(kinds)) or kinds[a] != "R" \
                or kinds[b] != "P" or classes[a] != classes[b]:
            raise NotationError(f"coaxial pair {pair!r} must be an R and a P of one class")


def _label(pattern, axis) -> str:
    return f"{pattern.kinds[axis]}{axis + 1}"


def _class_label(pattern, c, prefer=ROTATIONAL) -> str:
    """The first axis of class ``c`` of a kind in ``prefer``, else its first axis."""
    axes = [i for i, k in enumerate(pattern.classes) if k == c]
    preferred = [i for i in axes if pattern.kinds[i] in prefer]
    return _label(pattern, (preferred or axes)[0])


def _group_of(pattern):
    """``{axis: group index}`` for axes in concurrent groups."""
    return {axis: g for g, group in enumerate(pattern.concurrent) for axis in group}


def _point(pattern, axis):
    """The point an axis passes through: a shared centre or its own point."""
    groups = _group_of(pattern)
    return ("centre", groups[axis]) if axis in groups else ("free", axis)


def rotation_classes(pattern):
    """The classes of the rotation axes (R, H), in order of first appearance.

    >>> from gapoc.synth.patterns import parse_key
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

    >>> from gapoc.synth.patterns import parse_key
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

    >>> from gapoc.synth.patterns import parse_key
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


def atom_rank(pattern, atoms) -> int:
    """The rank of generic vectors drawn from the named subspaces ``atoms``.

    ``min over subsets J of dim(Σ_J) + |atoms − J|`` (generic vectors in
    given subspaces).

    >>> from gapoc.synth.patterns import parse_key
    >>> p = parse_key("R.R.R|0.0.0|||")
    >>> atom_rank(p, [("plane", 0)] * 3), atom_rank(p, [("plane", 0), ("line", 0)])
    (2, 2)
    """
    atoms = list(atoms)
    best = len(atoms)
    for size in range(1, len(atoms) + 1):
        for subset in combinations(range(len(atoms)), size):
            value = span_dim(pattern, [atoms[i] for i in subset]) + len(atoms) - size
            best = min(best, value)
    return best


def _inside(pattern, atom, normal) -> bool:
    """Whether the subspace of ``atom`` lies in the plane ⊥ class ``normal``."""
    if atom[0] == "plane":
        return atom[1] == normal
    if atom[0] == "line":
        return _perp(pattern, atom[1], normal)
    return False


def _atom_text(pattern, atom) -> str:
    if atom[0] == "line":
        return f"t¹(∥{_class_label(pattern, atom[1], ('P',))})"
    if atom[0] == "space":
        return "t¹"
    ref = atom[1]
    if isinstance(ref, int):
        return f"t¹(⊥{_class_label(pattern, ref, KINDS)})"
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


def parallel_axis_atoms(pattern):
    """Rules 4, 8 and 9: translations from parallel rotation axes of one class.

    Each class with k axes gives k − 1 differences, measured from its axis at
    the first centre (else its first axis).  A difference between two
    centres is shared by every class with axes at both (rule 9).

    >>> from gapoc.synth.patterns import parse_key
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
        normal = _class_label(pattern, c)
        if plain:
            names = "∥".join(_label(pattern, m[0]) for m in sorted([root] + plain))
            k = len(plain)
            out.append(((("plane", c),) * k, f"rule 4: {names} → t{_SUP[min(k, 2)]}(⊥{normal})"))
        if pitched:
            names = "∥".join(_label(pattern, m[0]) for m in sorted([root] + pitched))
            out.append(((_SPACE,) * len(pitched),
                        f"rule 8: {names} with a pitch → t{_SUP[min(len(pitched), 3)]} off the "
                        f"plane ⊥{normal}"))
    for (g, h), shared in sorted(between.items()):
        if len(shared) == 1:
            (c, names), = shared
            out.append(((("plane", c),), f"rule 4: {names} → t¹(⊥{_class_label(pattern, c)})"))
        else:
            names = ", ".join(n for _, n in shared)
            out.append(((("plane", ("centres", g, h)),) * 2,
                        f"rule 9: {names} through two centres → t²(⊥O1O2)"))
    return tuple(out)


def _pair_names(pattern, a, b) -> str:
    return "∥".join(_label(pattern, m[0]) for m in sorted((a, b)))


def dependent_direction_atoms(pattern):
    """Rule 10: translations from dependencies among more than three rotation directions.

    Every rotation class is represented by one axis (at its first centre when
    it has one); the representatives are grouped by point, the largest
    group is the base.

    >>> from gapoc.synth.patterns import parse_key
    >>> dependent_direction_atoms(parse_key("R.R.R.R|0.1.2.3|||"))[0][0]
    (('space',),)
    >>> dependent_direction_atoms(parse_key("R.R.R.R|0.1.2.3||1-2-3|"))[0]
    ((('plane', 0),), 'rule 10: R1 against the S → t¹(⊥R1)')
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
    if len(groups[base]) >= 3:
        for point in others:
            members = groups[point]
            if len(members) == 1:
                (c, kind), = members
                name = _class_label(pattern, c)
                if kind == "H":
                    out.append(((_SPACE,), f"rule 10: {name} (pitch) against the S → t¹"))
                else:
                    out.append(((("plane", c),), f"rule 10: {name} against the S → t¹(⊥{name})"))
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


def prismatic_atoms(pattern):
    """Rules 2, 5 and 7: a P gives t¹(∥P), a Pa a generic t¹ in the plane ⊥ its pivots.

    One entry per joint; whether it adds a translation (rule 2) or not
    (rule 7) is decided when it is united.

    >>> from gapoc.synth.patterns import parse_key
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
        name = _label(pattern, axis)
        if axis in coaxial:
            name += f" (rule 5: {_label(pattern, coaxial[axis])}, {name} on one line, a C)"
        out.append(((("line", c) if kind == "P" else ("plane", c),), name))
    return tuple(out)


TRANSLATION_RULES = (
    ("parallel axes", parallel_axis_atoms),
    ("dependent directions", dependent_direction_atoms),
    ("prismatic joints", prismatic_atoms),
)
"""The sources of independent translations, in the order they are united."""


# --------------------------------------------------------------------------
# derived translations


def translation_span_rule(rotations: int, translations: int, *, planar: bool = False,
                          spherical: bool = False) -> int:
    """Rules 3, 6 and 10: independent plus derived translations at a generic o′.

    ``min(3, t + r)``, except a planar set (r = 1, t = 2, the axis ⊥ every
    translation, no pitch) and a spherical one (t = 0, r = 3, one centre),
    whose rotations move o′ only in a plane.

    >>> translation_span_rule(1, 2, planar=True), translation_span_rule(1, 2)
    (2, 3)
    >>> translation_span_rule(3, 0, spherical=True), translation_span_rule(2, 2)
    (2, 3)
    """
    if planar and rotations == 1 and translations == 2:
        return 2
    if spherical and rotations == 3 and translations == 0:
        return 2
    return min(3, translations + rotations)


def _is_spherical(pattern) -> bool:
    """Rule 6: every axis is an R through one centre."""
    axes = set(range(len(pattern.kinds)))
    return all(k == "R" for k in pattern.kinds) and \
        any(set(group) == axes for group in pattern.concurrent)


def _is_planar(pattern, atoms, classes) -> bool:
    """Every translation ⊥ the only rotation class, and that class has no pitch."""
    if len(classes) != 1:
        return False
    (c,) = classes
    pitched = any(k == "H" and cc == c for k, cc in zip(pattern.kinds, pattern.classes))
    return not pitched and all(_inside(pattern, a, c) for a in atoms)


# --------------------------------------------------------------------------
# the text


def _translation_text(pattern, atoms, t) -> str:
    if t == 0:
        return "t^0"
    if t == 3:
        return "t^3"
    useful = list(atoms)
    if t == 1:
        lines = [a for a in useful if a[0] == "line"]
        if lines:
            return f"t^1(∥{_class_label(pattern, lines[0][1], ('P',))})"
        return "t^1"
    for c in sorted(set(pattern.classes)):
        if all(_inside(pattern, a, c) for a in useful):
            return f"t^2(⊥{_class_label(pattern, c, KINDS)})"
    lines = sorted({a[1] for a in useful if a[0] == "line"})
    if len(lines) == 2 and all(a[0] == "line" for a in useful):
        names = ",".join(_class_label(pattern, c, ("P",)) for c in lines)
        return f"t^2(∥◇({names}))"
    return "t^2"


def _rotation_text(pattern, classes, r) -> str:
    if r == 1:
        return f"r^1(∥{_class_label(pattern, classes[0])})"
    if r == 2:
        names = ",".join(_class_label(pattern, c) for c in classes[:2])
        return f"r^2(∥◇({names}))"
    return f"r^{r}"


def _text(pattern, atoms, classes, r, t, span) -> str:
    derived = span - t
    pieces = []
    if t or not derived:
        pieces.append(_translation_text(pattern, atoms, t))
    if derived:
        pieces.append(f"t^{derived}(derived)")
    return f"[{' ∪ '.join(pieces)}; {_rotation_text(pattern, classes, r)}]"


# --------------------------------------------------------------------------
# the entry points


def predict_poc(pattern) -> PredictedPOC:
    """The POC numbers of a generic instance of ``pattern`` by Yang's union rules.

    Parameters
    ----------
    pattern : gapoc.synth.patterns.BranchPattern
        The branch from the base: kinds, parallel classes and relations.

    Returns
    -------
    PredictedPOC
        ``dim``, ``rotations``, ``translations``, ``translation_span``, the
        rules applied (``rule_trace``) and Yang's text.

    Raises
    ------
    NotationError
        When the pattern is malformed (unknown kind, relation on missing axes).

    Examples
    --------
    >>> from gapoc.synth.patterns import BranchPattern
    >>> rps = BranchPattern(("R", "P", "R", "R", "R"), (0, 1, 2, 3, 4), frozenset({(0, 1)}),
    ...                     ((2, 3, 4),), ())
    >>> poc = predict_poc(rps)
    >>> poc.numbers, poc.derived, poc.text
    ((5, 3, 2, 3), 1, '[t^2(⊥R1) ∪ t^1(derived); r^3]')
    """
    _validate(pattern)
    classes = rotation_classes(pattern)
    r = direction_rank(pattern, classes)
    trace = [f"rule 1: {len(classes)} rotation class{'es' if len(classes) != 1 else ''} → r^{r}"]
    atoms = []
    for _, rule in TRANSLATION_RULES:
        for new_atoms, note in rule(pattern):
            before = atom_rank(pattern, atoms)
            atoms.extend(new_atoms)
            after = atom_rank(pattern, atoms)
            if rule is not prismatic_atoms:
                trace.append(f"{note}, t → {after}")
            elif after > before:
                trace.append(f"rule {7 if before else 2}: {note} adds "
                             f"{_atom_text(pattern, new_atoms[0])}, t → {after}")
            else:
                trace.append(f"rule 7: {note} {_atom_text(pattern, new_atoms[0])} lies in "
                             f"the translations: adds nothing")
    t = atom_rank(pattern, atoms)
    planar = t == 2 and _is_planar(pattern, atoms, classes)
    spherical = t == 0 and r == 3 and _is_spherical(pattern)
    span = translation_span_rule(r, t, planar=planar, spherical=spherical)
    if planar:
        trace.append(f"rule 3: planar, every translation ⊥{_class_label(pattern, classes[0])} "
                     f"→ translation span 2")
    elif spherical:
        trace.append("rule 6: all axes through one point (spherical) → translation span 2")
    elif span > t:
        trace.append(f"rule {10 if t else 3}: t={t}, r={r}, derived translations fill the rest "
                     f"→ translation span {span}")
    freedom = len(pattern.kinds)
    dim = min(r + t, 6, freedom)
    trace.append(f"saturation: dim {dim} {'=' if dim == freedom else '<'} Σf {freedom}")
    text = _text(pattern, atoms, classes, r, t, span)
    return PredictedPOC(dim, r, dim - r, span, tuple(trace), text)


def predict_key(key: str) -> PredictedPOC:
    """:func:`predict_poc` of the pattern with the text key ``key`` (see ``pattern_key``).

    >>> predict_key("R.R|0.0|||").numbers
    (2, 1, 1, 2)
    """
    from gapoc.synth.patterns import parse_key

    try:
        pattern = parse_key(key)
    except (ValueError, IndexError) as error:
        raise NotationError(f"cannot read the pattern key {key!r}: {error}; expected "
                            f"'kinds|classes|perpendicular|concurrent|coaxial'") from None
    return predict_poc(pattern)
