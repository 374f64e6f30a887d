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
(4, (4, 1, 3, 3), '[t^3; r^1(∥a1)]', 1, 0)
>>> len(list(class_multisets(["x", "y", "z"], 3)))
10
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import combinations_with_replacement

from .assembly import CONDITION_RANK, Assembly, is_weaker, rotation_classes
from .patterns import axis_numbers, parse_key, structure_text

__all__ = ["poc_class", "class_members", "class_multisets", "mixed_leg_sets", "leg_classes_text",
           "MixedAssembly", "mixed_assembly_options", "is_weaker_mixed", "mixed_structure",
           "mixed_assembly_symbols", "mixed_assembly_words"]

_AXIS = re.compile(r"A\d+")


def poc_class(record, pattern=None):
    """``(freedom, numbers, text, rotation classes, concurrent groups)`` of a branch.

    The text is the qualified POC with its axes renamed a1, a2, … in order;
    the last two count what the mixed assembly conditions address.
    """
    names = {}

    def rename(match):
        return names.setdefault(match.group(0), f"a{len(names) + 1}")

    pattern = pattern or parse_key(record.key)
    return (record.freedom, record.numbers, _AXIS.sub(rename, record.text),
            len(rotation_classes(pattern)), len(pattern.concurrent))


def _simplicity(key):
    return len(parse_key(key).kinds), key


def class_members(records, keys):
    """``{class: [keys, simplest first]}`` (fewest joints, then key order)."""
    members = {}
    for key in keys:
        members.setdefault(poc_class(records[key]), []).append(key)
    return {c: sorted(ks, key=_simplicity) for c, ks in members.items()}


def class_multisets(classes, n):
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


def leg_classes_text(combo, members):
    """``3×[t^3; r^1(∥a1)] (167 types) + 1×[t^3; r^0] (8 types)``."""
    counts = {}
    for c in combo:
        counts[c] = counts.get(c, 0) + 1
    return " + ".join(f"{k}×{c[2]} ({len(members[c])} type{'s' if len(members[c]) > 1 else ''})"
                      for c, k in counts.items())


def mixed_leg_sets(records, keys, n, a, b):
    """Representative leg sets of every class multiset that the dimension bound allows.

    Returns ``([(leg keys, leg classes text)], number of classes)``; the legs
    of a set are ordered by their classes' representatives.
    """
    members = class_members(records, keys)
    order = sorted(members, key=lambda c: _simplicity(members[c][0]))
    sets = []
    for combo in class_multisets(order, n):
        if sum(c[1][0] for c in combo) - 6 * (n - 1) > a + b:
            continue
        legs = _legs(combo, members)
        if legs is not None:
            sets.append((legs, leg_classes_text(combo, members)))
    return sets, len(order)


@dataclass(frozen=True)
class MixedAssembly:
    """``direction``: general, normal or parallel; ``centre``: general or common."""

    direction: str = "general"
    centre: str = "general"

    @property
    def is_general(self) -> bool:
        return self.direction == "general" and self.centre == "general"


def mixed_assembly_options(patterns):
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
        return Assembly(((0, m.direction),), ((0, m.centre),))

    return is_weaker(as_assembly(a), as_assembly(b))


def _leg_conditions(pattern, assembly):
    """``[(axis numbers, symbol, name)]`` of one leg: ``((1,), "∥", "d")``, ``((3, 4, 5), "@", "o")``."""
    numbers = axis_numbers(pattern)
    out = []
    if assembly.direction != "general":
        symbol = "∥" if assembly.direction == "parallel" else "⊥"
        for c in rotation_classes(pattern):
            out.append(((numbers[pattern.classes.index(c)],), symbol, "d"))
    if assembly.centre == "common":
        for group in pattern.concurrent:
            out.append((tuple(numbers[a] for a in group), "@", "o"))
    return out


def mixed_structure(patterns, assembly: MixedAssembly) -> str:
    """Yang-style text of a mixed mechanism, its conditions as clauses of each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2 + [parse_key("P.R.R.R|0.1.1.1|||")]
    >>> mixed_structure(legs, MixedAssembly("parallel"))
    '2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}'
    """
    from gapoc.notation import Assembly, Structure, format_structure, parse_structure

    legs, conditions = [], []
    kinds = {"∥": "parallel", "⊥": "perpendicular", "@": "through"}
    for b, pattern in enumerate(patterns):
        legs.append(parse_structure(structure_text(pattern)).branches[0])
        conditions += [Assembly(kinds[symbol], name, axes, False, (b,))
                       for axes, symbol, name in _leg_conditions(pattern, assembly)]
    return format_structure(Structure(tuple(legs), tuple(conditions)))


def mixed_assembly_symbols(patterns, assembly: MixedAssembly) -> str:
    """The conditions leg by leg, ``" | "`` between legs: ``1∥d | 1∥d | 2∥d``; empty if general."""
    if assembly.is_general:
        return ""
    return " | ".join(", ".join(",".join(map(str, axes)) + symbol + name
                                for axes, symbol, name in _leg_conditions(p, assembly)) or "-"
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
