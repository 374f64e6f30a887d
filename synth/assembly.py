"""Assembly conditions: how the branches of a parallel mechanism are placed.

For every class of parallel axes of a branch pattern (a group of parallel
R or H axes, and, for targets with fewer than three translations, a group
of P directions or Pa pivots) the vocabulary offers three conditions across
the branches, from weak to strong: ``general`` (independent directions),
``normal`` (every branch's axis perpendicular to one common direction d) and
``parallel`` (every branch's axis parallel to one common direction d).  For every
concurrent group: ``general`` or ``common`` (one common point o for all
branches).  An assembly is weaker than another when each of its conditions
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
(6, 18)
>>> a = AssemblyChoice(((0, "normal"),), ((0, "general"),))
>>> assembly_text(rps, a), assembly_words(rps, a)
('[1⊥d]', 'axis 1 (R) of every branch ⊥ one common direction d')
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import NamedTuple
from itertools import combinations, product

from gapoc.axis_pattern import AxisPattern
from gapoc.exact import cross, is_zero
from gapoc.mechanism import Mechanism, branch_pairs

from gapoc.notation_printer import format_structure
from gapoc.structure import SYMBOL, Structure, merge_conditions
from gapoc.structure import Assembly as Condition

from .instances import build_branch, random_direction
from .patterns import axis_numbers

__all__ = ["AssemblyChoice", "LegPlacement", "assembly_options", "is_weaker", "stated_conditions",
           "condition_text", "assembly_text", "assembly_words", "build_parallel_mechanism",
           "build_mixed_mechanism", "structure_notation", "structure_value",
           "DIRECTION_CONDITIONS", "CONDITION_RANK", "rotation_classes"]

DIRECTION_CONDITIONS = ("general", "normal", "parallel")
_CENTRE_CONDITIONS = ("general", "common")
#: how strong each condition is (weakest 0); sorts options weakest first
CONDITION_RANK = {"general": 0, "normal": 1, "parallel": 2, "common": 1}
_LEG_ATTEMPTS = 20


@dataclass(frozen=True)
class AssemblyChoice:
    """One choice of the vocabulary for each class and concurrent group of a pattern.

    ``directions``: ((class, condition), ...); ``centres``: ((group, condition), ...).
    :func:`stated_conditions` gives the assembly conditions it states.
    """

    directions: tuple
    centres: tuple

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


def assembly_options(pattern: AxisPattern, prismatic: bool = True) -> list[AssemblyChoice]:
    """Every assembly of the vocabulary for a symmetric mechanism of ``pattern``.

    ``prismatic=False`` leaves classes of prismatic directions (P, Pa pivots
    with no R or H) general: when every branch already has all three
    translations (a target with 3T), aligning them changes nothing.
    """
    classes = direction_classes(pattern) if prismatic else rotation_classes(pattern)
    groups = range(len(pattern.concurrent))
    options = []
    for dirs in product(DIRECTION_CONDITIONS, repeat=len(classes)):
        for cents in product(_CENTRE_CONDITIONS, repeat=len(groups)):
            options.append(AssemblyChoice(tuple(zip(classes, dirs)), tuple(zip(groups, cents))))
    return options


def is_weaker(a: AssemblyChoice, b: AssemblyChoice) -> bool:
    """Whether ``a`` asks strictly less than ``b`` (same pattern)."""
    pairs = list(zip(a.directions, b.directions)) + list(zip(a.centres, b.centres))
    ranks = [(CONDITION_RANK[x[1]], CONDITION_RANK[y[1]]) for x, y in pairs]
    weaker_or_equal = all(
        x[1] == y[1] or x[1] == "general" or (x[1] == "normal" and y[1] == "parallel")
        for x, y in pairs)
    return weaker_or_equal and any(p != q for p, q in ranks)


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
                             "d" if count == 1 else f"d{count}",
                             (numbers[pattern.classes.index(c)],)))
    points = [g for g, cond in assembly.centres if cond == "common"]
    for count, g in enumerate(points, start=1):
        out.append(Condition("through", "o" if count == 1 else f"o{count}",
                             tuple(numbers[a] for a in pattern.concurrent[g])))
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
        if condition.kind == "through":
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

    ``expected`` are the branch's generic POC numbers (dim, rotations,
    translations, translation_span); a leg that falls short of them (an
    accidentally special instance, e.g. three coplanar P) is drawn again.
    So is the whole mechanism when its legs are related in a way the
    assembly does not state (:func:`unstated_across_legs`), unless every
    draw shows it (the stated conditions force it).  Returns None when the
    conditions cannot be met together.
    """
    rng = random.Random(seed)
    common_direction = {c: random_direction(rng) for c, cond in assembly.directions
                        if cond != "general"}
    common_point = {g: tuple(rng.randint(-6, 6) for _ in range(3))
                    for g, cond in assembly.centres if cond == "common"}
    directions = {c: common_direction[c] for c, cond in assembly.directions
                  if cond == "parallel"}
    normal_to = {c: common_direction[c] for c, cond in assembly.directions if cond == "normal"}
    stated = {c: cond for c, cond in assembly.directions}
    common = {g for g, cond in assembly.centres if cond == "common"}

    def fixed_normals(c):
        """How many common directions a class is held ⊥ to in every leg (its own d, or
        the d of a class it is ⊥ to that is ∥ d)."""
        held = sum(1 for a, b in pattern.perpendicular if c in (a, b)
                   and stated.get(b if a == c else a) == "parallel")
        return held + (stated.get(c) == "normal")

    def stated_parallel(c):
        if stated.get(c) == "parallel" or fixed_normals(c) >= 2:
            return ("class", c)
        return None

    def ranks(c):
        if stated.get(c) == "parallel":
            return 1
        return min(branches, max(1, 3 - fixed_normals(c)))

    built = None
    for _ in range(_ASSEMBLY_ATTEMPTS):
        built = _draw_legs([pattern] * branches, rng, expected and [expected] * branches,
                           lambda b: LegPlacement(directions, normal_to, common_point))
        if built is None:
            return None
        if not unstated_across_legs([pattern] * branches, built,
                                    lambda b, c: stated_parallel(c),
                                    lambda b, g: ("group", g) if g in common else None, ranks):
            break
    if _legs_coincide(built):
        return None
    return Mechanism(name, tuple(built))


#: whole-mechanism draws before a relation between legs is taken as forced
_ASSEMBLY_ATTEMPTS = 8


class LegPlacement(NamedTuple):
    """What the assembly fixes in one leg, as :func:`~gapoc.synth.instances.build_branch`
    takes it: class -> direction, class -> a direction it is ⊥ to, group -> centre."""

    directions: dict
    normal_to: dict
    centres: dict


def _draw_legs(patterns, rng, expected, conditions):
    """One leg per pattern; ``conditions(b)`` gives the :class:`LegPlacement` of leg b."""
    from .branches import branch_numbers

    built = []
    for b, pattern in enumerate(patterns, start=1):
        directions, normal_to, centres = conditions(b)
        for _ in range(_LEG_ATTEMPTS):
            branch = build_branch(pattern, rng, branch_number=b, directions=directions,
                                  normal_to=normal_to, centres=centres, name=f"leg {b}")
            if branch is None:
                return None
            if expected is None or branch_numbers(branch) == tuple(expected[b - 1]):
                break
        else:
            return None
        built.append(branch)
    return built


def unstated_across_legs(patterns, legs, parallel_tag, centre_tag, ranks=None) -> bool:
    """Whether the legs are related in a way the assembly does not state.

    Two direction classes of different legs (leg ``b``, class ``c``) must not
    be parallel unless ``parallel_tag(b, c)`` gives both the same tag (not
    None); two concurrent groups of different legs must not share their
    centre unless ``centre_tag(b, g)`` gives both the same tag; with
    ``ranks``, the directions of one class across the legs (symmetric legs)
    must span ``ranks(class)`` dimensions (three general directions in one
    plane would be a ``normal`` assembly).
    """
    from gapoc.exact import rank as exact_rank

    slots, centres = [], []
    for b, (pattern, branch) in enumerate(zip(patterns, legs)):
        pairs = branch_pairs(branch)
        for c in sorted(set(pattern.classes)):
            slots.append((b, c, pairs[pattern.classes.index(c)].direction))
        for g, group in enumerate(pattern.concurrent):
            centres.append((b, g, pairs[group[0]].point))
    for (b1, c1, d1), (b2, c2, d2) in combinations(slots, 2):
        if b1 != b2 and is_zero(cross(d1, d2)):
            tag = parallel_tag(b1, c1)
            if tag is None or tag != parallel_tag(b2, c2):
                return True
    for (b1, g1, p1), (b2, g2, p2) in combinations(centres, 2):
        if b1 != b2 and p1 == p2:
            tag = centre_tag(b1, g1)
            if tag is None or tag != centre_tag(b2, g2):
                return True
    if ranks is not None:
        for c in sorted(set(patterns[0].classes)):
            directions = [d for _, k, d in slots if k == c]
            if exact_rank(directions) < ranks(c):
                return True
    return False


def _line_key(pair):
    """A leg axis as a normalised exact line (R, H) or direction (P, Pa pivot)."""
    from gapoc.exact import cross, primitive

    direction = primitive(pair.direction)
    if pair.point is None:
        return (pair.kind, direction)
    return (pair.kind, direction, primitive(cross(pair.point, direction) + direction))


def _legs_coincide(branches) -> bool:
    """Whether two legs have every axis on the same line: one leg repeated."""
    from gapoc.mechanism import branch_pairs

    keys = [tuple(_line_key(p) for p in branch_pairs(b)) for b in branches]
    return len(set(keys)) < len(keys)


def build_mixed_mechanism(patterns, seed: int, expected=None, name: str = "mechanism",
                          assembly=None) -> Mechanism | None:
    """A generic instance with one leg per pattern.

    ``assembly`` is a :class:`gapoc.synth.mixed.MixedAssembly` (None:
    general, no relation between the legs): every rotation class of every
    leg ∥ or ⊥ one common direction d, every concurrent group through one
    common point o.  Legs related in a way the assembly does not state are
    drawn again, as in :func:`build_parallel_mechanism`.  Returns None when
    the conditions cannot be met.
    """
    rng = random.Random(seed)
    direction = getattr(assembly, "direction", "general")
    centre = getattr(assembly, "centre", "general")
    common_direction = random_direction(rng) if direction != "general" else None
    common_point = tuple(rng.randint(-6, 6) for _ in range(3)) if centre == "common" else None
    rotation = [set(rotation_classes(p)) for p in patterns]

    def conditions(b):
        classes = rotation[b - 1]
        fixed = {c: common_direction for c in classes} if direction == "parallel" else {}
        normal_to = {c: common_direction for c in classes} if direction == "normal" else {}
        centres = {g: common_point for g in range(len(patterns[b - 1].concurrent))} \
            if centre == "common" else {}
        return LegPlacement(fixed, normal_to, centres)

    built = None
    for _ in range(_ASSEMBLY_ATTEMPTS):
        built = _draw_legs(patterns, rng, expected, conditions)
        if built is None:
            return None
        if not unstated_across_legs(
                patterns, built,
                lambda b, c: "d" if direction == "parallel" and c in rotation[b] else None,
                lambda b, g: "o" if centre == "common" else None):
            break
    if _legs_coincide(built):
        return None
    return Mechanism(name, tuple(built))
