"""Assembly conditions: how the branches of a parallel mechanism are placed.

For every class of parallel axes of a branch pattern (a group of parallel
R or H axes, and, for targets with fewer than three translations, a group
of P directions or Pa pivots) the vocabulary offers three conditions across
the branches, from weak to strong: ``general`` (independent directions),
``normal`` (every branch's axis perpendicular to one common direction d) and
``parallel`` (every branch's axis parallel to one common direction d).  For every
concurrent group: ``general`` or ``common`` (one common point o for all
branches); for targets with fewer than three translations also one R axis
outside the groups through a common point (:func:`centre_groups`: the R
axes of every branch through one point, or on one line when that class is
also ∥ d).  An assembly is weaker than another when each of its conditions
is weaker or equal.

An :class:`AssemblyChoice` is one choice per class and group; the
conditions it states are the notation's own values
(:class:`gapoc.structure.Assembly`, by :func:`stated_conditions`), which the
bracket text, the words and the structure column are printed from.

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> rps = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")
>>> len(assembly_options(rps, prismatic=False)), len(assembly_options(rps))   # the P too
(12, 40)
>>> len(assembly_options(rps, prismatic=False, lines=False))  # R1 never through a point
6
>>> len([o for o in assembly_options(rps) if o.shared])      # R1 and P2 ⊥ one d
4
>>> a = AssemblyChoice(((0, "normal"),), ((0, "general"),))
>>> assembly_text(rps, a), assembly_words(rps, a)
('[1⊥d]', 'axis 1 (R) of every branch ⊥ one common direction d')
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from itertools import combinations, product

from gapoc.axis_pattern import AxisPattern
from gapoc.mechanism import Mechanism

from gapoc.notation_printer import format_structure
from gapoc.structure import SYMBOL, Structure, merge_conditions
from gapoc.structure import Assembly as Condition

from .patterns import axis_numbers

__all__ = ["AssemblyChoice", "assembly_options", "is_weaker", "stated_conditions",
           "condition_text", "assembly_text", "assembly_words", "build_parallel_mechanism",
           "build_mixed_mechanism", "structure_notation", "structure_value",
           "DIRECTION_CONDITIONS", "CONDITION_RANK", "rotation_classes", "centre_groups"]

DIRECTION_CONDITIONS = ("general", "normal", "parallel")
_CENTRE_CONDITIONS = ("general", "common")
#: how strong each condition is (weakest 0); sorts options weakest first
CONDITION_RANK = {"general": 0, "normal": 1, "parallel": 2, "common": 1}
_LEG_ATTEMPTS = 20


@dataclass(frozen=True)
class AssemblyChoice:
    """One choice of the vocabulary for each class and concurrent group of a pattern.

    ``directions``: ((class, condition), ...); ``centres``: ((centre, condition), ...),
    by the index of :func:`centre_groups`; ``shared``: the ``normal`` classes are ⊥
    one and the same direction d (else each class has a direction of its own).
    :func:`stated_conditions` gives the assembly conditions it states.
    """

    directions: tuple
    centres: tuple
    shared: bool = False

    @property
    def is_general(self) -> bool:
        return all(c == "general" for _, c in self.directions + self.centres)


def rotation_classes(pattern: AxisPattern) -> list[int]:
    """Classes of R or H axes that an assembly condition can address.

    The axes of an S are left out: an S has no axes of its own to align.
    """
    s_axes = {i for g in pattern.concurrent if len(g) == 3 and len(g) < pattern.size for i in g}
    return sorted({c for i, (k, c) in enumerate(zip(pattern.kinds, pattern.classes))
                   if k in ("R", "H") and i not in s_axes})


def direction_classes(pattern: AxisPattern) -> list[int]:
    """Every class of axes an assembly condition can address: rotation classes and the
    classes of prismatic directions (P, Pa pivots), not the axes of an S."""
    s_axes = {i for g in pattern.concurrent if len(g) == 3 and len(g) < pattern.size for i in g}
    return sorted({c for i, c in enumerate(pattern.classes) if i not in s_axes})


def centre_groups(pattern: AxisPattern) -> list[tuple]:
    """The axes a common-point condition can address, by centre index: the concurrent
    groups (``pattern.concurrent``), then every R axis outside them, alone.

    >>> from gapoc.synth.patterns import parse_key
    >>> centre_groups(parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|"))
    [(2, 3, 4), (0,)]
    """
    grouped = {i for g in pattern.concurrent for i in g}
    return list(pattern.concurrent) + [(i,) for i, k in enumerate(pattern.kinds)
                                       if k == "R" and i not in grouped]


def assembly_options(pattern: AxisPattern, prismatic: bool = True,
                     lines: bool = True, shared: bool = True) -> list[AssemblyChoice]:
    """Every assembly of the vocabulary for a symmetric mechanism of ``pattern``.

    ``prismatic=False`` leaves classes of prismatic directions (P, Pa pivots
    with no R or H) general, and ``lines=False`` every R axis outside the
    concurrent groups free of a common point: when every branch already has
    all three translations (a target with 3T), aligning translations
    changes nothing, and neither does where an axis lies (the branch's twist
    space holds every translation, so the moments of its axes add nothing).
    With ``lines``, at most one R axis outside the groups goes through a
    common point (one line through a point; several would each need a point
    of their own).  With ``shared``, also every set of two or more classes ⊥
    one and the same direction d, the other classes general (``3-{-R-P⊥R⊥P-}``
    is 1T2R with ``[1⊥d, 3⊥d, 1@o]``, 1T0R with ``[1⊥d, 3⊥d2, 1@o]``); a class
    ∥ d already puts the classes ⊥ it ⊥ d.
    """
    classes = direction_classes(pattern) if prismatic else rotation_classes(pattern)
    groups = range(len(pattern.concurrent))
    singles = range(len(pattern.concurrent), len(centre_groups(pattern))) if lines else ()
    centre_choices = []
    for cents in product(_CENTRE_CONDITIONS, repeat=len(groups)):
        for chosen in (None,) + tuple(singles):
            single = tuple((g, "common" if g == chosen else "general") for g in singles)
            centre_choices.append(tuple(zip(groups, cents)) + single)
    direction_choices = [(tuple(zip(classes, dirs)), False)
                         for dirs in product(DIRECTION_CONDITIONS, repeat=len(classes))]
    if shared:
        for size in range(2, len(classes) + 1):
            for normal in combinations(classes, size):
                direction_choices.append((tuple((c, "normal" if c in normal else "general")
                                                for c in classes), True))
    return [AssemblyChoice(dirs, cents, one) for dirs, one in direction_choices
            for cents in centre_choices]


def is_weaker(a: AssemblyChoice, b: AssemblyChoice) -> bool:
    """Whether ``a`` asks strictly less than ``b`` (same pattern).

    A shared direction asks more than one direction per class: ``a`` shared is weaker
    only than ``b`` shared (a class ∥ d in ``b`` would need the others ⊥ it).

    >>> one = AssemblyChoice(((0, "normal"), (1, "normal")), ())
    >>> both = AssemblyChoice(((0, "normal"), (1, "normal")), (), shared=True)
    >>> is_weaker(one, both), is_weaker(both, one)
    (True, False)
    """
    if a.shared and not b.shared:
        return False
    pairs = list(zip(a.directions, b.directions)) + list(zip(a.centres, b.centres))
    ranks = [(CONDITION_RANK[x[1]], CONDITION_RANK[y[1]]) for x, y in pairs]
    weaker_or_equal = all(
        x[1] == y[1] or x[1] == "general" or (x[1] == "normal" and y[1] == "parallel")
        for x, y in pairs)
    return weaker_or_equal and (any(p != q for p, q in ranks) or b.shared > a.shared)


def stated_conditions(pattern: AxisPattern, assembly: AssemblyChoice) -> list[Condition]:
    """The non-general choices as the notation's assembly conditions (every branch).

    Directions are named d, d2, … and points o, o2, … in the order of the
    classes and groups; the axis of a class is its first axis.

    >>> from gapoc.synth.patterns import parse_key
    >>> rps = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")
    >>> stated_conditions(rps, AssemblyChoice(((0, "normal"), (1, "parallel")), ((0, "common"),)))
    [Assembly(kind='perpendicular', target='d', axes=(1,), every=False, branches=()), \
Assembly(kind='parallel', target='d2', axes=(2,), every=False, branches=()), \
Assembly(kind='through', target='o', axes=(3, 4, 5), every=False, branches=())]
    """
    numbers = axis_numbers(pattern)
    out = []
    directions = [(c, cond) for c, cond in assembly.directions if cond != "general"]
    for count, (c, condition) in enumerate(directions, start=1):
        out.append(Condition("parallel" if condition == "parallel" else "perpendicular",
                             "d" if count == 1 or assembly.shared else f"d{count}",
                             (numbers[pattern.classes.index(c)],)))
    points = [g for g, cond in assembly.centres if cond == "common"]
    groups = centre_groups(pattern)
    for count, g in enumerate(points, start=1):
        out.append(Condition("through", "o" if count == 1 else f"o{count}",
                             tuple(numbers[a] for a in groups[g])))
    return out


def condition_text(condition: Condition) -> str:
    """One condition as the notation writes it in a bracket: ``1⊥d``, ``3,4,5@o``."""
    return ",".join(map(str, condition.axes)) + SYMBOL[condition.kind] + condition.target


def assembly_text(pattern: AxisPattern, assembly: AssemblyChoice) -> str:
    """The conditions in the notation's bracket form, e.g. ``[1⊥d, 4∥d2, 3,4,5@o]``.

    In the order of :func:`stated_conditions` (the text also seeds the instances).
    """
    parts = [condition_text(c) for c in stated_conditions(pattern, assembly)]
    return f"[{', '.join(parts)}]" if parts else ""


def assembly_words(pattern: AxisPattern, assembly: AssemblyChoice) -> str:
    """The conditions in words; ``general`` when there are none."""
    numbers = axis_numbers(pattern)
    parts = []
    for condition in stated_conditions(pattern, assembly):
        axes, name = condition.axes, condition.target
        if condition.kind == "through" and len(axes) == 1:
            parts.append(f"axis {axes[0]} (R) of every branch through one common point {name}")
        elif condition.kind == "through":
            parts.append(f"axes {','.join(map(str, axes))} of every branch through one common "
                         f"point {name}")
        else:
            kind = pattern.kinds[numbers.index(axes[0])]
            parts.append(f"axis {axes[0]} ({kind}) of every branch {SYMBOL[condition.kind]} "
                         f"one common direction {name}")
    return "; ".join(parts) if parts else "general: no relation between branches"


def structure_notation(pattern: AxisPattern, branches: int, assembly: AssemblyChoice) -> str:
    """``3-{-R∥R∥R-R∥R-}`` plus the assembly bracket: the notation's one printer
    (:func:`gapoc.notation.format_structure`) of :func:`structure_value`.

    >>> from gapoc.synth.patterns import parse_key
    >>> delta = parse_key("R.R.Pa.R|0.0.1.0|0-1||")
    >>> structure_notation(delta, 3, AssemblyChoice(((0, "general"), (1, "general")), ()))
    '3-{-R∥R⊥Pa⊥R-; 4∥1}'
    """
    return format_structure(structure_value(pattern, branches, assembly))


def structure_value(pattern: AxisPattern, branches: int, assembly: AssemblyChoice) -> Structure:
    """The notation's :class:`~gapoc.structure.Structure` of a symmetric mechanism.

    What :func:`gapoc.notation.parse_structure` reads from
    :func:`structure_notation` (the tests check it), built without the text.

    >>> from gapoc.synth.patterns import parse_key
    >>> rps = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")
    >>> s = structure_value(rps, 3, AssemblyChoice(((0, "normal"),), ((0, "general"),)))
    >>> str(s)
    '3-{-R-P-S-}[1⊥d]'
    """
    return Structure((pattern.as_branch(),) * branches,
                     merge_conditions(stated_conditions(pattern, assembly), branches))


def build_parallel_mechanism(pattern: AxisPattern, branches: int, assembly: AssemblyChoice,
                             seed: int, name: str = "mechanism",
                             expected=None) -> Mechanism | None:
    """A generic instance: ``branches`` copies of ``pattern`` placed as ``assembly`` says.

    The notation's one builder on :func:`structure_value`
    (:func:`gapoc.generic_builder.build_mechanism`, its check
    :func:`gapoc.genericity.unstated_relations` on every leg and across
    legs).  ``expected`` are the branch's generic POC numbers (dim,
    rotations, translations, translation_span); an instance with a leg short
    of them is drawn again.  Returns None when the conditions cannot be met
    together (or only with every leg on the same lines: one leg repeated).
    """
    structure = structure_value(pattern, branches, assembly)
    return _build(structure, seed, name, expected and [expected] * branches)


#: instances drawn before a leg short of its generic numbers means the conditions force it
_DRAWS = 4


def _build(structure, seed, name, expected):
    """The first instance of ``structure`` whose legs have the ``expected`` numbers.

    Seeds are ``seed`` and then numbers drawn from ``random.Random(seed)``:
    a pure function of the caller's seed.
    """
    from gapoc.errors import NotationError
    from gapoc.generic_builder import build_mechanism

    from .branches import branch_numbers

    seeds = random.Random(seed)
    for attempt in range(_DRAWS):
        try:
            mechanism = build_mechanism(structure, seed=seed if attempt == 0
                                        else seeds.getrandbits(63), name=name)
        except NotationError:
            return None
        if expected is None or all(branch_numbers(b) == tuple(e)
                                   for b, e in zip(mechanism.branches, expected)):
            break
    else:
        return None
    if _legs_coincide(mechanism.branches):
        return None
    return mechanism


def _line_key(pair):
    """A leg axis as a normalised exact line (R, H) or direction (P, Pa pivot)."""
    from gapoc.exact import cross, primitive

    direction = primitive(pair.direction)
    if pair.point is None:
        return (pair.kind, direction)
    point = tuple(x.numerator if getattr(x, "denominator", 1) == 1 else x for x in pair.point)
    return (pair.kind, direction, primitive(cross(point, direction) + direction))


def _legs_coincide(branches) -> bool:
    """Whether two legs have every axis on the same line: one leg repeated."""
    from gapoc.mechanism import branch_pairs

    keys = [tuple(_line_key(p) for p in branch_pairs(b)) for b in branches]
    return len(set(keys)) < len(keys)


def build_mixed_mechanism(patterns, seed: int, expected=None, name: str = "mechanism",
                          assembly=None) -> Mechanism | None:
    """A generic instance with one leg per pattern.

    ``assembly`` is a :class:`gapoc.synth.mixed.MixedAssembly` (None:
    general, no relation between the legs): each leg's classes ∥ or ⊥ one
    common direction d, its concurrent groups through one common point o.
    Built as :func:`build_parallel_mechanism` builds, on
    :func:`gapoc.synth.mixed.mixed_structure_value`.  Returns None when the
    conditions cannot be met.
    """
    from .mixed import MixedAssembly, mixed_structure_value

    structure = mixed_structure_value(patterns, assembly or MixedAssembly())
    return _build(structure, seed, name, expected)
