"""Yang's union rules for a single open chain, applied symbolically to a branch pattern.

:func:`predict_poc` reads a :class:`gapoc.axis_pattern.AxisPattern` (joint
kinds from the base, parallel classes, perpendicular class pairs, concurrent
groups, coaxial pairs) and predicts the POC numbers of a generic instance —
``dim``, ``rotations``, ``translations`` (independent) and
``translation_span`` (independent and derived) — with a trace of the rules
used and a Yang-style text.  Nothing here touches coordinates: every
decision is a rule on the pattern's relations, stated for generic position
(generic points, generic reference point o′, directions generic apart from
the stated relations), so comparing it with the GA engine
(:func:`gapoc.synth.branches.branch_record`) is an independent check.

The rules (numbered as in the project's notes, ``YANG.md``)
-----------------------------------------------------------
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
    lone axis when the base group is an S ({-S-R-}) or a U whose axes are
    coplanar with the lone one (R⊥P-U with P ⊥ all three: every axis but
    one through one centre, ``a (p − O) × s``); ⊥ the common direction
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
>>> from gapoc.axis_pattern import parse_key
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

from gapoc.axis_pattern import parse_key
from gapoc.errors import NotationError

from .translation_atoms import (KINDS, TRANSLATION_RULES, atom_inside, atom_rank, atom_text,
                                class_label, dependent_direction_atoms, direction_rank,
                                parallel_axis_atoms, prismatic_atoms, rotation_classes, span_dim)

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
    return not pitched and all(atom_inside(pattern, a, c) for a in atoms)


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
            return f"t^1(∥{class_label(pattern, lines[0][1], ('P',))})"
        return "t^1"
    for c in sorted(set(pattern.classes)):
        if all(atom_inside(pattern, a, c) for a in useful):
            return f"t^2(⊥{class_label(pattern, c, KINDS)})"
    lines = sorted({a[1] for a in useful if a[0] == "line"})
    if len(lines) == 2 and all(a[0] == "line" for a in useful):
        names = ",".join(class_label(pattern, c, ("P",)) for c in lines)
        return f"t^2(∥◇({names}))"
    return "t^2"


def _rotation_text(pattern, classes, r) -> str:
    if r == 1:
        return f"r^1(∥{class_label(pattern, classes[0])})"
    if r == 2:
        names = ",".join(class_label(pattern, c) for c in classes[:2])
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
    pattern : gapoc.axis_pattern.AxisPattern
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
    >>> from gapoc.axis_pattern import AxisPattern
    >>> rps = AxisPattern(("R", "P", "R", "R", "R"), (0, 1, 2, 3, 4), frozenset({(0, 1)}),
    ...                   ((2, 3, 4),), ())
    >>> poc = predict_poc(rps)
    >>> poc.numbers, poc.derived, poc.text
    ((5, 3, 2, 3), 1, '[t^2(⊥R1) ∪ t^1(derived); r^3]')
    """
    _validate(pattern)
    classes = rotation_classes(pattern)
    r = direction_rank(pattern, classes)
    trace = [f"rule 1: {len(classes)} rotation class{'es' if len(classes) != 1 else ''} → r^{r}"]
    atoms, after, spans = [], 0, {}     # no atoms: rank 0; the sums of subspaces met
    for _, rule in TRANSLATION_RULES:
        for new_atoms, note in rule(pattern):
            before = after          # the rank of the atoms so far, found on the last step
            atoms.extend(new_atoms)
            after = atom_rank(pattern, atoms, spans)
            if rule is not prismatic_atoms:
                trace.append(f"{note}, t → {after}")
            elif after > before:
                trace.append(f"rule {7 if before else 2}: {note} adds "
                             f"{atom_text(pattern, new_atoms[0])}, t → {after}")
            else:
                trace.append(f"rule 7: {note} {atom_text(pattern, new_atoms[0])} lies in "
                             f"the translations: adds nothing")
    t = after
    planar = t == 2 and _is_planar(pattern, atoms, classes)
    spherical = t == 0 and r == 3 and _is_spherical(pattern)
    span = translation_span_rule(r, t, planar=planar, spherical=spherical)
    if planar:
        trace.append(f"rule 3: planar, every translation ⊥{class_label(pattern, classes[0])} "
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
    try:
        pattern = parse_key(key)
    except (ValueError, IndexError) as error:
        raise NotationError(f"cannot read the pattern key {key!r}: {error}; expected "
                            f"'kinds|classes|perpendicular|concurrent|coaxial'") from None
    return predict_poc(pattern)
