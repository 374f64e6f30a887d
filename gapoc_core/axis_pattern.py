"""Branch patterns in canonical axis form: the synthesiser's and the union rules' model.

An :class:`AxisPattern` lists the one-freedom joints of a branch from the
base (``R``, ``P``, ``Pa``, ``H``) and the relations among their axes (a
Pa's axis is its pivot direction):

* ``classes`` — a restricted growth string: axes with the same number are
  parallel, axes with different numbers are not;
* ``perpendicular`` — pairs of classes whose directions are perpendicular;
* ``concurrent`` — groups of R axes through one point (consecutive: a U for
  two, an S for three, a spherical chain when the group is the whole branch;
  not consecutive: a ``concurrent`` clause, axes 1, 2, 4 of ``R-R-R-R``);
* ``coaxial`` — an R followed by a P on one line (a C joint).

It is the canonical form of a :class:`gapoc.structure.BranchPattern` (the
notation's model, whose joints may be C, U and S): class numbers grow from
the base, so two patterns that differ only by relabelling are the same
value, and :func:`pattern_key` is a stable text key, the key of the
synthesiser's caches and seeds.  :meth:`AxisPattern.as_branch` gives the
notation's value; :func:`structure_text` prints the branch as the
synthesiser's catalogue columns have it.  Enumeration and the networkx view
are in :mod:`gapoc.synth.patterns`; Yang's rules on this form in
:mod:`gapoc.rules.union`.

Examples
--------
>>> delta = AxisPattern(("R", "R", "Pa", "R"), (0, 0, 1, 0), frozenset({(0, 1)}), (), ())
>>> structure_text(delta)
'R∥R⊥Pa⊥R; 4∥1'
>>> pattern_key(delta)
'R.R.Pa.R|0.0.1.0|0-1||'
>>> parse_key(pattern_key(delta)) == delta
True
>>> tsai = AxisPattern(("R", "R", "P", "R", "R"), (0, 1, 2, 1, 0), frozenset(),
...                    ((0, 1), (3, 4)), ())
>>> structure_text(tsai)
'U-P-U; 5∥1, 4∥2'
>>> from gapoc.notation import format_structure, Structure
>>> format_structure(Structure((tsai.as_branch(),)))
'{-U-P-U-; 5∥1, 4∥2}'
"""

from __future__ import annotations

from dataclasses import dataclass

from .structure import BranchPattern, Relation, make_pattern

__all__ = [
    "AxisPattern",
    "PRISMATIC",
    "freedom",
    "canonical",
    "pattern_key",
    "parse_key",
    "elements",
    "axis_numbers",
    "structure_text",
    "branch_pattern",
]

#: the joint kinds whose axis is a direction only
PRISMATIC = ("P", "Pa")


@dataclass(frozen=True)
class AxisPattern:
    """A branch pattern in canonical axis form (see the module docstring).

    ``kinds`` one letter per one-freedom axis from the base (R, P, Pa, H);
    ``classes`` a restricted growth string (same number: parallel);
    ``perpendicular`` class pairs; ``concurrent`` groups of axis indices
    through one point; ``coaxial`` (R, P) index pairs on one line.
    """

    kinds: tuple
    classes: tuple
    perpendicular: frozenset
    concurrent: tuple
    coaxial: tuple

    @property
    def size(self) -> int:
        return len(self.kinds)

    def as_branch(self) -> AxisPattern:
        """The same branch as a :class:`gapoc.structure.BranchPattern` (C, U, S as joints).

        Equal to reading :func:`structure_text` back with
        :func:`gapoc.notation.parse_structure`, built without the text.

        >>> parse_key("R.R.P.R.R|0.1.2.1.0||0-1,3-4|").as_branch().joints
        ('U', 'P', 'U')
        """
        return branch_pattern(self)


def freedom(pattern: AxisPattern) -> int:
    """The number of one-freedom joints (the branch's f)."""
    return len(pattern.kinds)


def canonical(kinds, classes, perpendicular, concurrent, coaxial) -> AxisPattern:
    """The canonical pattern: classes renumbered in order of first appearance."""
    renumber = {}
    for c in classes:
        renumber.setdefault(c, len(renumber))
    perp = frozenset(tuple(sorted((renumber[a], renumber[b]))) for a, b in perpendicular)
    return AxisPattern(tuple(kinds), tuple(renumber[c] for c in classes), perp,
                         tuple(sorted(tuple(sorted(g)) for g in concurrent)),
                         tuple(sorted(tuple(p) for p in coaxial)))


def pattern_key(pattern: AxisPattern) -> str:
    """A stable text key: kinds | classes | perpendicular pairs | concurrent | coaxial."""
    perp = ",".join(f"{a}-{b}" for a, b in sorted(pattern.perpendicular))
    conc = ",".join("-".join(map(str, g)) for g in pattern.concurrent)
    coax = ",".join(f"{a}-{b}" for a, b in pattern.coaxial)
    return "|".join([".".join(pattern.kinds), ".".join(map(str, pattern.classes)), perp, conc,
                     coax])


def parse_key(key: str) -> AxisPattern:
    """The inverse of :func:`pattern_key`."""
    kinds, classes, perp, conc, coax = key.split("|")

    def groups(text):
        return tuple(tuple(int(x) for x in g.split("-")) for g in text.split(",") if g)

    return AxisPattern(tuple(kinds.split(".")), tuple(int(c) for c in classes.split(".")),
                         frozenset(groups(perp)), groups(conc), groups(coax))


# --------------------------------------------------------------------------
# Yang-style text


def elements(pattern: AxisPattern) -> list[tuple[str, tuple[int, ...]]]:
    """The printed joints of a pattern: ``(letter, axes)`` with C, U and S grouped.

    >>> elements(parse_key("R.P.R.R|0.0.1.2||2-3|0-1"))
    [('C', (0, 1)), ('U', (2, 3))]
    """
    n = pattern.size
    by_start = {}
    for a, b in pattern.coaxial:
        by_start[a] = ("C", (a, b))
    whole = any(len(g) == n for g in pattern.concurrent)
    if not whole:
        for group in pattern.concurrent:
            letter = {2: "U", 3: "S"}.get(len(group))
            if letter and list(group) == list(range(group[0], group[0] + len(group))):
                by_start[group[0]] = (letter, group)
    out, i = [], 0
    while i < n:
        if i in by_start:
            letter, axes = by_start[i]
            out.append((letter, tuple(axes)))
            i = axes[-1] + 1
        else:
            out.append((pattern.kinds[i], (i,)))
            i += 1
    return out


def axis_numbers(pattern: AxisPattern) -> list[int]:
    """Printed axis number of every pattern axis: from 1, a C counting once.

    >>> axis_numbers(parse_key("R.R.P.R|0.0.0.0|||1-2"))
    [1, 2, 2, 3]
    """
    coaxial_second = {b for _, b in pattern.coaxial}
    numbers, current = [], 0
    for i in range(pattern.size):
        if i not in coaxial_second:
            current += 1
        numbers.append(current)
    return numbers


def structure_text(pattern: AxisPattern) -> str:
    """Yang-style text of a branch, with clauses for relations not shown inline.

    Axis numbers in clauses count axes from the base, from 1: one for each
    R, P, H, Pa and C, two for a U, three for an S (:func:`axis_numbers`).
    Printed by the notation's one printer
    (:func:`gapoc.notation_printer.branch_text` of :func:`branch_pattern`), so
    it reads back to the same branch and names every relation once.

    >>> structure_text(parse_key("R.R.R.P|0.1.0.0|||2-3"))       # a C parallel to axis 1
    'R-R-C; 3∥1'
    """
    from .notation_printer import branch_text

    return branch_text(branch_pattern(pattern))


def branch_pattern(pattern: AxisPattern) -> BranchPattern:
    """The notation's :class:`~gapoc.structure.BranchPattern` of an axis pattern.

    Joints are the printed ones (:func:`elements`: C, U, S grouped); every
    class becomes a parallel relation and every perpendicular class pair a
    perpendicular one on the classes' first axes (in the notation's axis
    numbers, :func:`axis_numbers`); a concurrent group that is not a U or an
    S becomes a ``concurrent`` relation.  The relations are then put in
    canonical form (:func:`gapoc.structure.make_pattern`).
    """
    printed = elements(pattern)
    number = axis_numbers(pattern)
    in_s = {a for letter, axes in printed if letter == "S" for a in axes}
    members = {}
    for i, c in enumerate(pattern.classes):
        if i not in in_s and number[i] not in members.setdefault(c, []):
            members[c].append(number[i])
    relations = [Relation("parallel", tuple(axes)) for axes in members.values() if len(axes) > 1]
    relations += [Relation("perpendicular", (members[a][0], members[b][0]))
                  for a, b in sorted(pattern.perpendicular)]
    joined = {axes for letter, axes in printed if letter in ("U", "S")}
    relations += [Relation("concurrent", tuple(number[a] for a in group))
                  for group in pattern.concurrent if tuple(group) not in joined]
    return make_pattern(tuple(letter for letter, _ in printed), relations)
