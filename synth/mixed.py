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

Assembly of mixed legs (:class:`MixedAssembly`): the symmetric search's
vocabulary (:mod:`gapoc.synth.assembly`) applied leg by leg against one
common direction d and one common point o.  Each leg's addressable classes
(its rotation classes; P directions and Pa pivots too when the target has
fewer than three translations) are each general, ⊥ d or ∥ d, and each of its
concurrent groups passes through o or not (:func:`leg_options`, which
leaves out choices that would give the leg a relation of its own: two
classes ∥ d, a class ∥ d with one ⊥ d, three ⊥ d, two groups through o).
A combination whose conditions say nothing (one leg ∥ d alone, two legs
each ⊥ d, one leg through o: :func:`states_only_relations`) is the
combination without them, and legs of one branch type take their choices
in order (swapping them gives the same mechanism).  Options are tried
weakest first; :func:`is_weaker_mixed` skips those every instance of which
is an instance of an accepted one, and minimality by geometry
(:mod:`gapoc.synth.minimality`) the rest.

Pruned by the intersection rules (:mod:`gapoc.synth.mixed_rules`): before
any instance is built, a multiset is dropped when the dimension bound rules
it out (the intersection of subspaces of dimensions ``d_i`` in a
6-dimensional space has dimension at least ``Σ d_i − 6 (n − 1)``), and leg
by leg an option is dropped when the intersection of the legs' rotation
sets has fewer than ``b`` dimensions or that of their independent
translations fewer than ``a``.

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
from itertools import combinations_with_replacement, product
from typing import NamedTuple

from gapoc.errors import GapocError
from gapoc.notation import Structure, format_structure
from gapoc.structure import SYMBOL
from gapoc.structure import Assembly as Condition
from gapoc.structure import merge_conditions

from .assembly import (CONDITION_RANK, DIRECTION_CONDITIONS, AssemblyChoice, condition_text,
                       direction_classes, rotation_classes)
from .patterns import axis_numbers, parse_key

__all__ = ["PocClass", "poc_class", "class_members", "class_multisets", "mixed_leg_sets",
           "leg_options", "named_classes", "states_only_relations",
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
    """Representative leg sets of every class multiset that the dimension bounds allow.

    The platform's motion (dimension ``a + b``) is at least ``Σ dim_i − 6 (n − 1)``
    dimensional, and its independent translations (exactly ``∩ T_i``, ``a`` of
    them) at least ``Σ t_i − 3 (n − 1)``, whatever the assembly.

    Returns ``([(leg keys, leg classes text)], number of classes)``; the legs
    of a set are ordered by their classes' representatives.
    """
    members = class_members(records, keys)
    order = sorted(members, key=lambda c: _simplicity(members[c][0]))
    sets = []
    for combo in class_multisets(order, n):
        if sum(c.numbers[0] for c in combo) - 6 * (n - 1) > a + b:
            continue
        if sum(c.numbers[2] for c in combo) - 3 * (n - 1) > a:   # ∩ T_i in R³, exact
            continue
        legs = _legs(combo, members)
        if legs is not None:
            sets.append((legs, leg_classes_text(combo, members)))
    return sets, len(order)


@dataclass(frozen=True)
class MixedAssembly:
    """One assembly of legs of different patterns (see the module docstring).

    ``legs``: one :class:`~gapoc.synth.assembly.AssemblyChoice` per leg, its
    classes against the one common direction d (``general``, ``normal``: ⊥ d,
    ``parallel``: ∥ d) and its concurrent groups against the one common point
    o (``general``, ``common``: through o).  ``()`` is the general assembly.
    :func:`leg_conditions` gives the assembly conditions it states on each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.R.R.R|0.1.1.1|||")]
    >>> both = MixedAssembly.uniform(legs, "parallel")
    >>> both.is_general, both.text, MixedAssembly().is_general
    (False, '0∥|1∥', True)
    """

    legs: tuple = ()

    @classmethod
    def uniform(cls, patterns, direction: str = "general", centre: str = "general",
                prismatic: bool = False) -> "MixedAssembly":
        """Every addressable class of every leg ``direction``, every group ``centre``."""
        return cls(tuple(AssemblyChoice(
            tuple((c, direction) for c in _addressable(p, prismatic)),
            tuple((g, centre) for g in range(len(p.concurrent)))) for p in patterns))

    def leg(self, index: int) -> AssemblyChoice:
        """The choice of leg ``index`` (general when none is stored)."""
        return self.legs[index] if index < len(self.legs) else AssemblyChoice((), ())

    @property
    def is_general(self) -> bool:
        return all(choice.is_general for choice in self.legs)

    @property
    def text(self) -> str:
        """A compact key of the choice (seeds instances): ``class∥|class⊥,group@``."""
        def one(choice):
            return ",".join([f"{c}{_MARK[x]}" for c, x in choice.directions if x != "general"]
                            + [f"{g}@" for g, x in choice.centres if x == "common"])
        return "|".join(one(c) for c in self.legs) if not self.is_general else ""


_MARK = {"normal": "⊥", "parallel": "∥"}


def _addressable(pattern, prismatic: bool) -> list:
    """The classes an assembly condition can address (P, Pa too with ``prismatic``)."""
    return direction_classes(pattern) if prismatic else rotation_classes(pattern)


def named_classes(pattern, text: str) -> set:
    """The classes whose axes qualify the leg's POC text (``A3`` is axis 3's class).

    Yang's intersection depends on the legs' POC sets with their qualifiers:
    a condition on a class no qualifier names leaves every leg's POC set and
    their relations as they are, so it cannot change the answer.

    >>> from gapoc.synth.patterns import parse_key
    >>> named_classes(parse_key("P.R.R.R|0.1.2.3|0-1,0-2,0-3,1-2|1-2|"),
    ...               "[t^2(⊥A4) ∪ t^1(derived); r^2(∥◇(A2,A3))]")
    {1, 2, 3}
    """
    return {pattern.classes[int(m.group(0)[1:]) - 1] for m in _AXIS.finditer(text)}


def leg_options(pattern, prismatic: bool = False, named=None) -> list[AssemblyChoice]:
    """One leg's conditions against the one common d and o, weakest first.

    The symmetric vocabulary (each addressable class general, ⊥ d or ∥ d;
    each concurrent group through o or not) less the choices that would give
    the leg a relation its pattern does not have, or state one it has:

    * at most one class ∥ d (two would be parallel), and then no class ⊥ d
      (it would be ⊥ the ∥ class: a new right angle, or one the pattern
      already has, which the choice without it states as well);
    * at most two classes ⊥ d (three would be coplanar);
    * at most one concurrent group through o (two would share a centre).

    >>> from gapoc.synth.patterns import parse_key
    >>> [c.directions for c in leg_options(parse_key("R.R.R.P|0.0.0.1|||"))]
    [((0, 'general'),), ((0, 'normal'),), ((0, 'parallel'),)]
    >>> len(leg_options(parse_key("R.P.R.R|0.1.2.2|||"), prismatic=True))   # 3 classes
    10

    ``named``: only these classes take conditions (:func:`named_classes`).
    """
    classes = [c for c in _addressable(pattern, prismatic) if named is None or c in named]
    groups = range(len(pattern.concurrent))
    out = []
    for dirs in product(DIRECTION_CONDITIONS, repeat=len(classes)):
        parallel, normal = dirs.count("parallel"), dirs.count("normal")
        if parallel > 1 or (parallel and normal) or normal > 2:
            continue
        for cents in product(("general", "common"), repeat=len(groups)):
            if cents.count("common") > 1:
                continue
            out.append(AssemblyChoice(tuple(zip(classes, dirs)), tuple(zip(groups, cents))))
    return sorted(out, key=_rank)


def _rank(choice) -> int:
    return sum(CONDITION_RANK[c] for _, c in choice.directions + choice.centres)


def _direction_weight(choice) -> int:
    """How much of d a leg's conditions fix: 2 (a class ∥ d, or two ⊥ d), 1 or 0."""
    conditions = [c for _, c in choice.directions]
    return 2 if "parallel" in conditions or conditions.count("normal") >= 2 else \
        conditions.count("normal")


def _through(choice) -> bool:
    return any(c == "common" for _, c in choice.centres)


def states_only_relations(choices) -> bool:
    """Whether every condition of the leg choices says something about the legs.

    d is a free direction (two parameters): conditions that fix no more than
    that (one class ∥ d, two classes ⊥ d, one class ⊥ d in each of two legs)
    can always be met and say nothing; o is a free point: one leg through it
    says nothing.  A choice with such a part is the choice without it (the
    general one when nothing else is stated) and is not an option of its own.

    >>> from gapoc.synth.assembly import AssemblyChoice as A
    >>> states_only_relations([A(((0, "parallel"),), ()), A(((0, "general"),), ())])
    False
    >>> states_only_relations([A(((0, "parallel"),), ()), A(((0, "normal"),), ())])
    True
    >>> states_only_relations([A(((0, "general"),), ())] * 2)
    True
    """
    weight = sum(_direction_weight(c) for c in choices)
    through = sum(_through(c) for c in choices)
    return (weight == 0 or weight >= 3) and (through == 0 or through >= 2)


def mixed_assembly_options(patterns, prismatic: bool = False, screen=None,
                           same=None, counts=None, named=None) -> list[MixedAssembly]:
    """Every assembly of the per-leg vocabulary for these legs, weakest first.

    Each leg takes one of its :func:`leg_options` (its own conditions
    against the one common d and o); the general assembly comes first.
    Choices with a condition that says nothing (:func:`states_only_relations`)
    are left out, and legs of one branch type (``same``: a key per leg) take
    their choices in order, since swapping them gives the same mechanism.
    ``screen`` (:class:`gapoc.synth.mixed_rules.IntersectionScreen`) drops,
    leg by leg, the choices that Yang's intersection rules show cannot give
    the target, and ``named`` (a set of classes per leg, :func:`named_classes`)
    leaves the classes no POC qualifier names general.  ``counts`` (a dict)
    receives ``options_vocabulary`` (every combination of leg options),
    ``options_pruned`` (partial choices dropped by the rules) and ``options``
    (returned).

    >>> from gapoc.synth.patterns import parse_key
    >>> from gapoc.synth.mixed_rules import IntersectionScreen
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.P.P|0.1.2|||")]
    >>> [o.text for o in mixed_assembly_options(legs)]      # one leg alone says nothing
    ['']
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.R.R.R|0.1.1.1|||")] * 2
    >>> counts = {}
    >>> [o.text for o in mixed_assembly_options(legs, counts=counts)][:3], counts
    (['', '0∥|1⊥||', '0∥||0⊥|'], \
{'options_vocabulary': 81, 'options_pruned': 0, 'options': 67})
    >>> screen = IntersectionScreen(legs, [(4, 1, 3, 3)] * 4, 3, 1, seed=1)     # 3T1R
    >>> [o.text for o in mixed_assembly_options(legs, screen=screen, counts=counts)], counts
    (['0∥|1∥|0∥|1∥'], {'options_vocabulary': 81, 'options_pruned': 12, 'options': 1})
    """
    per_leg = [leg_options(p, prismatic, None if named is None else named[i])
               for i, p in enumerate(patterns)]
    same = list(same) if same is not None else list(range(len(patterns)))
    found, pruned = [], [0]

    def walk(index, chosen, state, floor):
        if index == len(per_leg):
            if states_only_relations(chosen):
                found.append(tuple(chosen))
            return
        start = floor if index and same[index] == same[index - 1] else 0
        for k in range(start, len(per_leg[index])):
            choice = per_leg[index][k]
            if screen is not None:
                after = screen.extend(state, index, choice)
                if after is None:
                    pruned[0] += 1
                    continue
            else:
                after = state
            walk(index + 1, chosen + [choice], after, k)

    walk(0, [], screen.start() if screen is not None else None, 0)
    options = [MixedAssembly(c) for c in found]
    options.sort(key=lambda o: (sum(_rank(c) for c in o.legs), o.text))
    if counts is not None:
        total = 1
        for options_of_leg in per_leg:
            total *= len(options_of_leg)
        counts.update({"options_vocabulary": total, "options_pruned": pruned[0],
                       "options": len(options)})
    return options


def is_weaker_mixed(a: MixedAssembly, b: MixedAssembly) -> bool:
    """Whether ``a`` asks strictly less than ``b``: every instance of ``b`` is one of ``a``.

    With one common d this holds when ``a`` states a part of ``b``'s
    conditions (the others general), or when every condition of ``b`` is ∥ d
    and ``a`` asks ⊥ of some of those classes (they are ⊥ any direction ⊥ d).
    A ⊥ is not weaker than a ∥ in general: ``1⊥d | 1∥d`` (the axes ⊥) is no
    case of ``1∥d | 1∥d`` (the axes ∥).  Other pairs are left to the geometry
    (:mod:`gapoc.synth.minimality`).

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 3
    >>> normal, parallel = (MixedAssembly.uniform(legs, x) for x in ("normal", "parallel"))
    >>> is_weaker_mixed(normal, parallel), is_weaker_mixed(parallel, normal)
    (True, False)
    >>> A = AssemblyChoice
    >>> mixed = MixedAssembly((A(((0, "normal"),), ()),) + parallel.legs[1:])
    >>> is_weaker_mixed(mixed, parallel), is_weaker_mixed(MixedAssembly(), mixed)
    (False, True)
    """
    n = max(len(a.legs), len(b.legs))
    pairs = [(x, y) for i in range(n) for x, y in _aligned(a.leg(i), b.leg(i))]
    if all(x == y for x, y in pairs):
        return False
    if all(x == y or x == "general" for x, y in pairs):
        return True
    # b: only ∥ d (and centres); a: only ⊥ some of those classes (and a part of the centres)
    return all(y != "normal" and x != "parallel" for x, y in pairs) and \
        all(x in ("general", y) or (x == "normal" and y == "parallel") for x, y in pairs)


def _aligned(x: AssemblyChoice, y: AssemblyChoice):
    """``(condition in x, condition in y)`` for every class and group either names."""
    out = []
    for mine, theirs in ((x.directions, y.directions), (x.centres, y.centres)):
        one, two = dict(mine), dict(theirs)
        out += [(one.get(k, "general"), two.get(k, "general")) for k in sorted(set(one) | set(two))]
    return out


def leg_conditions(pattern, assembly: MixedAssembly, leg: int = 0) -> list[Condition]:
    """The conditions of one leg (index ``leg``) as the notation's assembly conditions.

    >>> from gapoc.synth.patterns import parse_key
    >>> leg = parse_key("P.R.R.R|0.1.1.1|||")
    >>> [(c.kind, c.axes, c.target) for c in
    ...  leg_conditions(leg, MixedAssembly.uniform([leg], "parallel"))]
    [('parallel', (2,), 'd')]
    """
    numbers = axis_numbers(pattern)
    choice = assembly.leg(leg) if assembly is not None else AssemblyChoice((), ())
    out = []
    for c, condition in choice.directions:
        if condition != "general":
            kind = "parallel" if condition == "parallel" else "perpendicular"
            out.append(Condition(kind, "d", (numbers[pattern.classes.index(c)],),
                                 branches=(leg,)))
    for g, condition in choice.centres:
        if condition == "common":
            out.append(Condition("through", "o",
                                 tuple(numbers[a] for a in pattern.concurrent[g]),
                                 branches=(leg,)))
    return out


def mixed_structure(patterns, assembly: MixedAssembly) -> str:
    """Yang-style text of a mixed mechanism, its conditions as clauses of each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||")] * 2 + [parse_key("P.R.R.R|0.1.1.1|||")]
    >>> mixed_structure(legs, MixedAssembly.uniform(legs, "parallel"))
    '2-{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}'
    """
    return format_structure(mixed_structure_value(patterns, assembly))


def mixed_structure_value(patterns, assembly: MixedAssembly) -> Structure:
    """The notation's :class:`~gapoc.structure.Structure` of a mixed mechanism: each leg's
    :meth:`~gapoc.axis_pattern.AxisPattern.as_branch` and the conditions of each leg.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.P.P|0.1.2|||")]
    >>> mixed_structure_value(legs, MixedAssembly.uniform(legs, "normal")).assembly
    (Assembly(kind='perpendicular', target='d', axes=(1,), every=False, branches=(0,)),)
    """
    _check_assembly(patterns, assembly)
    legs = tuple(pattern.as_branch() for pattern in patterns)
    conditions = [condition for b, pattern in enumerate(patterns)
                  for condition in leg_conditions(pattern, assembly, b)]
    return Structure(legs, merge_conditions(conditions, len(legs)))


def _check_assembly(patterns, assembly):
    """Refuse an assembly that does not fit the legs, naming what is wrong."""
    if assembly is None or not assembly.legs:
        return
    if len(assembly.legs) != len(patterns):
        raise GapocError(f"assembly: {len(assembly.legs)} leg choices for {len(patterns)} legs")
    for b, (pattern, choice) in enumerate(zip(patterns, assembly.legs)):
        classes, groups = set(pattern.classes), range(len(pattern.concurrent))
        for c, condition in choice.directions:
            if c not in classes or condition not in DIRECTION_CONDITIONS:
                raise GapocError(f"assembly, leg {b + 1}: class {c!r} with condition "
                                 f"{condition!r}; the leg has classes {sorted(classes)}, "
                                 f"conditions are {', '.join(DIRECTION_CONDITIONS)}")
        for g, condition in choice.centres:
            if g not in groups or condition not in ("general", "common"):
                raise GapocError(f"assembly, leg {b + 1}: concurrent group {g!r} with "
                                 f"condition {condition!r}; the leg has {len(groups)} "
                                 f"group(s), conditions are general, common")


def mixed_assembly_symbols(patterns, assembly: MixedAssembly) -> str:
    """The conditions leg by leg, ``" | "`` between legs: ``1∥d | 1∥d | 2∥d``;
    empty if general."""
    if assembly is None or assembly.is_general:
        return ""
    return " | ".join(", ".join(condition_text(c) for c in leg_conditions(p, assembly, b))
                      or "-" for b, p in enumerate(patterns))


def mixed_assembly_words(patterns, assembly: MixedAssembly) -> str:
    """The conditions in words, leg by leg; ``general`` when there are none.

    >>> from gapoc.synth.patterns import parse_key
    >>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.R.R.R|0.1.1.1|||")]
    >>> mixed_assembly_words(legs, MixedAssembly.uniform(legs, "parallel"))
    'leg 1: axis 1 (R) ∥ d; leg 2: axis 2 (R) ∥ d (one common direction d)'
    """
    if assembly is None or assembly.is_general:
        return "general: no relation between branches"
    parts, kinds = [], set()
    for b, pattern in enumerate(patterns):
        numbers = axis_numbers(pattern)
        words = []
        for c in leg_conditions(pattern, assembly, b):
            kinds.add(c.target)
            if c.kind == "through":
                words.append(f"axes {','.join(map(str, c.axes))} through o")
            else:
                kind = pattern.kinds[numbers.index(c.axes[0])]
                words.append(f"axis {c.axes[0]} ({kind}) {SYMBOL[c.kind]} d")
        if words:
            parts.append(f"leg {b + 1}: {', '.join(words)}")
    common = [w for name, w in (("d", "one common direction d"), ("o", "one common point o"))
              if name in kinds]
    return "; ".join(parts) + f" ({' and '.join(common)})"
