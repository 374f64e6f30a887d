"""Mixed mechanisms: legs of different branch types.

The platform's POC set is the intersection of the legs' POC sets, and the
DOF is Yang's ``Σ f_i − Σ ξ_j`` where each ``ξ_j`` is the dimension of a
union of POC sets: both depend on the legs' POC sets and on how their
qualifying axes are placed, not on which branch structure produces them.
Legs are therefore grouped into *POC classes* (:func:`poc_class`: freedom,
numbers, the qualified POC text with its axes renamed in order of
appearance, and the number of rotation classes and concurrent groups the
assembly conditions address), and the mixed search runs over every
multiset of ``n`` classes.  Each multiset is tried with representative legs:
every class its simplest member (fewest joints, then key), once per use;
a multiset of one class takes the class's second member for its last leg
(``2-{-A-}+{-A′-}``), and is skipped when the class has a single member,
which the symmetric search already covers.  A row stands for every
mechanism whose legs are drawn from the same classes under the same
assembly (its ``leg_classes`` column says how many branch types each class
has); the tests build such substitutes and check that they give the same
answer.

Assembly of mixed legs (:class:`MixedAssembly`), weakest first: ``general``
(no relation between legs); every rotation class of every leg ``normal``
(⊥) or ``parallel`` (∥) to one common direction d; every concurrent group
of every leg through one common point o (``common``).  The conditions are
uniform over the legs because legs of different structures have no axes in
common to name one by one; ``parallel`` needs legs with at most one
rotation class, ``common`` legs with at most one concurrent group.

A multiset is dropped before any instance is built when the dimension
bound rules it out: the intersection of subspaces of dimensions ``d_i`` in a
6-dimensional space has dimension at least ``Σ d_i − 6 (n − 1)``.

Examples
--------
>>> from gapoc.synth.branches import branch_record
>>> poc_class(branch_record("R.R.R.P|0.0.0.0|||")) == poc_class(branch_record("P.R.R.R|0.0.0.0|||"))
True
>>> poc_class(branch_record("R.R.R.P|0.0.0.0|||"))
PocClass(freedom=4, numbers=(4, 1, 3, 3), text='[t^3; r^1(∥a1)]', rotation_classes=1, \
concurrent_groups=0)
>>> len(list(class_multisets(["x", "y", "z"], 3)))
10
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import combinations_with_replacement
from typing import NamedTuple

from gapoc.notation import Structure, format_structure
from gapoc.structure import Assembly as Condition
from gapoc.structure import merge_conditions

from .assembly import CONDITION_RANK, AssemblyChoice, condition_text, is_weaker, rotation_classes
from .patterns import axis_numbers, parse_key

__all__ = ["PocClass", "poc_class", "class_members", "class_multisets", "mixed_leg_sets",
           "leg_classes_text", "MixedAssembly", "mixed_assembly_options", "is_weaker_mixed",
           "leg_conditions", "mixed_structure", "mixed_structure_value", "mixed_assembly_symbols",
           "mixed_assembly_words"]

_AXIS = re.compile(r"A\d+")


class PocClass(NamedTuple):
    """What a mixed mechanism's answer depends on in one leg (see the module docstring)."""

    freedom: int
    numbers: tuple          # (dim, rotations, translations, translation_span)
    text: str               # the qualified POC, its axes renamed a1, a2, … in order
    rotation_classes: int   # what the mixed assembly conditions address
    concurrent_groups: int


def poc_class(record, pattern=None) -> PocClass:
    """The :class:`PocClass` of a branch record (``pattern``: its pattern, if at hand)."""
    names = {}

    def rename(match):
        return names.setdefault(match.group(0), f"a{len(names) + 1}")

    pattern = pattern or parse_key(record.key)
    return PocClass(record.freedom, record.numbers, _AXIS.sub(rename, record.text),
                    len(rotation_classes(pattern)), len(pattern.concurrent))


def _simplicity(key):
    return len(parse_key(key).kinds), key


def class_members(records, keys) -> dict:
    """``{class: [keys, simplest first]}`` (fewest joints, then key order)."""
    members = {}
    for key in keys:
        members.setdefault(poc_class(records[key]), []).append(key)
    return {c: sorted(ks, key=_simplicity) for c, ks in members.items()}


def class_multisets(classes, n: int):
    """Every multiset of ``n`` classes, in the given order."""
    return combinations_with_replacement(classes, n)


def _legs(combo, members):
    """Each class's simplest member once per use; a single class takes its second for
    the last leg.  None when that leaves every leg the same branch type."""
    legs = [members[c][0] for c in combo]
    if len(set(combo)) == 1:
        if len(members[combo[0]]) < 2:
            return None
        legs[-1] = members[combo[0]][1]
    return tuple(legs)


def leg_classes_text(combo, members) -> str:
    """``3×[t^3; r^1(∥a1)] (167 types) + 1×[t^3; r^0] (8 types)``."""
    counts = {}
    for c in combo:
        counts[c] = counts.get(c, 0) + 1
    return " + ".join(f"{k}×{c.text} ({len(members[c])} type{'s' if len(members[c]) > 1 else ''})"
                      for c, k in counts.items())


def mixed_leg_sets(records, keys, n: int, a: int, b: int) -> tuple[list, int]:
    """Representative leg sets of every class multiset that the dimension bound allows.

    Returns ``([(leg keys, leg classes text)], number of classes)``; the legs
    of a set are ordered by their classes' representatives.
    """
    members = class_members(records, keys)
    order = sorted(members, key=lambda c: _simplicity(members[c][0]))
    sets = []
    for combo in class_multisets(order, n):
        if sum(c.numbers[0] for c in combo) - 6 * (n - 1) > a + b:
            continue
        legs = _legs(combo, members)
        if legs is not None:
            sets.append((legs, leg_classes_text(combo, members)))
    return sets, len(order)


@dataclass(frozen=True)
class MixedAssembly:
    """One uniform choice for legs of different patterns (see the module docstring).

    ``direction``: general, normal or parallel; ``centre``: general or common.
    :func:`leg_conditions` gives the assembly conditions it states on each leg.
    """

    direction: str = "general"
    centre: str = "general"

    @property
    def is_general(self) -> bool:
        return self.direction == "general" and self.centre == "general"


def mixed_assembly_options(patterns) -> list[MixedAssembly]:
    """The uniform conditions that apply to these legs, weakest first.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.P.P|0.1.2|||")]
    >>> [(a.direction, a.centre) for a in mixed_assembly_options(legs)]
    [('general', 'general'), ('normal', 'general'), ('parallel', 'general')]
    """
    classes = [len(rotation_classes(p)) for p in patterns]
    groups = [len(p.concurrent) for p in patterns]
    directions = ["general"] + (["normal"] if any(classes) else []) \
        + (["parallel"] if any(classes) and max(classes) == 1 else [])
    centres = ["general"] + (["common"] if any(groups) and max(groups) == 1 else [])
    options = [MixedAssembly(d, c) for d in directions for c in centres]
    return sorted(options, key=lambda a: CONDITION_RANK[a.direction] + CONDITION_RANK[a.centre])


def is_weaker_mixed(a: MixedAssembly, b: MixedAssembly) -> bool:
    """Whether ``a`` asks strictly less than ``b`` (:func:`~gapoc.synth.assembly.is_weaker`
    on their one direction condition and one centre condition)."""
    def as_assembly(m):
        return AssemblyChoice(((0, m.direction),), ((0, m.centre),))

    return is_weaker(as_assembly(a), as_assembly(b))


def leg_conditions(pattern, assembly: MixedAssembly, leg: int = 0) -> list[Condition]:
    """The conditions of one leg (index ``leg``) as the notation's assembly conditions.

    >>> from gapoc.synth.patterns import parse_key
    >>> [(c.kind, c.axes, c.target) for c in
    ...  leg_conditions(parse_key("P.R.R.R|0.1.1.1|||"), MixedAssembly("parallel"))]
    [('parallel', (2,), 'd')]
    """
    numbers = axis_numbers(pattern)
    out = []
    if assembly.direction != "general":
        kind = "parallel" if assembly.direction == "parallel" else "perpendicular"
        for c in rotation_classes(pattern):
            out.append(Condition(kind, "d", (numbers[pattern.classes.index(c)],),
                                 branches=(leg,)))
    if assembly.centre == "common":
        for group in pattern.concurrent:
            out.append(Condition("through", "o", tuple(numbers[a] for a in group),
                                 branches=(leg,)))
    return out


def mixed_structure(patterns, assembly: MixedAssembly) -> str:
    """Yang-style text of a mixed mechanism, its conditions as clauses of each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2 + [parse_key("P.R.R.R|0.1.1.1|||")]
    >>> mixed_structure(legs, MixedAssembly("parallel"))
    '2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}'
    """
    return format_structure(mixed_structure_value(patterns, assembly))


def mixed_structure_value(patterns, assembly: MixedAssembly) -> Structure:
    """The notation's :class:`~gapoc.structure.Structure` of a mixed mechanism: each leg's
    :meth:`~gapoc.axis_pattern.AxisPattern.as_branch` and the conditions of each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.P.P|0.1.2|||")]
    >>> mixed_structure_value(legs, MixedAssembly("normal")).assembly
    (Assembly(kind='perpendicular', target='d', axes=(1,), every=False, branches=(0,)),)
    """
    legs = tuple(pattern.as_branch() for pattern in patterns)
    conditions = [condition for b, pattern in enumerate(patterns)
                  for condition in leg_conditions(pattern, assembly, b)]
    return Structure(legs, merge_conditions(conditions, len(legs)))


def mixed_assembly_symbols(patterns, assembly: MixedAssembly) -> str:
    """The conditions leg by leg, ``" | "`` between legs: ``1∥d | 1∥d | 2∥d``; empty if general."""
    if assembly.is_general:
        return ""
    return " | ".join(", ".join(condition_text(c) for c in leg_conditions(p, assembly)) or "-"
                      for p in patterns)


def mixed_assembly_words(assembly: MixedAssembly) -> str:
    """The conditions in words; ``general`` when there are none."""
    parts = []
    if assembly.direction != "general":
        relation = "∥" if assembly.direction == "parallel" else "⊥"
        parts.append(f"every rotation axis (R, H) of every leg {relation} one common "
                     f"direction d")
    if assembly.centre == "common":
        parts.append("every concurrent group of every leg through one common point o")
    return "; ".join(parts) if parts else "general: no relation between branches"
