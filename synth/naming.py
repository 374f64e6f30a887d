"""Which known mechanism (from :mod:`gapoc.catalogue`) a synthesised row is.

A row is named after a catalogue mechanism when that mechanism is an
instance of the row: the same number of branches and platform type, every
leg made of the same joints in the same order (C, U, S counted as joints),
every relation of the row's branch pattern holding in every leg, and every
assembly condition of the row holding across the legs.  A row with fewer
relations than the named mechanism is a family that contains it (a Delta
with Pa pivots ⊥ R is an instance of ``R∥R-Pa-R; 4∥1``).

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> from gapoc.synth.assembly import AssemblyChoice
>>> rps = parse_key("R.P.R.R.R|0.1.2.3.4||2-3-4|")
>>> known_name([rps] * 3, AssemblyChoice(((0, "normal"),), ((0, "general"),)), "1T2R")
'3-RPS'
>>> r_parallel_p = parse_key("R.P.R.R.R|0.0.1.2.3||2-3-4|")   # R∥P: not the 3-RPS
>>> known_name([r_parallel_p] * 3, AssemblyChoice(((0, "normal"),), ((0, "general"),)), "1T2R")
''
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

from gapoc.axis_pattern import elements
from gapoc.exact import cross, dot, is_zero, sub
from gapoc.mechanism import branch_pairs

from .assembly import centre_groups
from .instances import relations_hold

__all__ = ["known_name", "is_instance_of"]


@lru_cache(maxsize=1)
def _catalogue():
    from gapoc import catalogue

    return tuple((name, catalogue.load_named(name), catalogue.published(name)["type"])
                 for name in catalogue.names())


def _centre(lines):
    """The common point of lines (direction, point) that meet, else None."""
    (s1, p1), (s2, p2) = lines[0], lines[1]
    n = cross(s1, s2)
    if is_zero(n):
        return None
    t = Fraction(dot(cross(sub(p2, p1), s2), n), 1) / dot(n, n)
    return tuple(p + t * s for p, s in zip(p1, s1))


def _assembly_holds(pattern, assembly, mechanism) -> bool:
    pairs = [branch_pairs(b) for b in mechanism.branches]
    for c, condition in assembly.directions:
        if condition == "general":
            continue
        axis = pattern.classes.index(c)
        directions = [legs[axis].direction for legs in pairs]
        if condition == "parallel" and any(not is_zero(cross(directions[0], d))
                                           for d in directions[1:]):
            return False
        if condition == "normal" and len(directions) >= 3:
            normal = next((cross(directions[0], d) for d in directions[1:]
                           if not is_zero(cross(directions[0], d))), None)
            if normal is not None and any(dot(normal, d) != 0 for d in directions):
                return False
    if assembly.shared:               # the normal classes ⊥ one and the same direction
        normal = [legs[pattern.classes.index(c)].direction for legs in pairs
                  for c, condition in assembly.directions if condition == "normal"]
        if _rank(normal) > 2:
            return False
    groups = centre_groups(pattern)
    for g, condition in assembly.centres:
        if condition != "common":
            continue
        group = groups[g]
        if len(group) == 1:           # one R axis of every leg through one point
            lines = [(legs[group[0]].direction, legs[group[0]].point) for legs in pairs]
            if not _through_one_point(lines):
                return False
            continue
        centres = {_centre([(legs[i].direction, legs[i].point) for i in group[:2]])
                   for legs in pairs}
        if len(centres) != 1 or None in centres:
            return False
    return True


def _rank(vectors) -> int:
    nonzero = [v for v in vectors if not is_zero(v)]
    if not nonzero:
        return 0
    first = nonzero[0]
    crossing = next((cross(first, v) for v in nonzero if not is_zero(cross(first, v))), None)
    if crossing is None:
        return 1
    return 2 if all(dot(crossing, v) == 0 for v in nonzero) else 3


def _through_one_point(lines) -> bool:
    """Whether located lines (direction, point) all pass through one point (all on one
    line counts: any of its points)."""
    s1, p1 = lines[0]
    crossing = next((line for line in lines[1:] if not is_zero(cross(s1, line[0]))), None)
    if crossing is None:                  # all parallel: one point only if all coaxial
        return all(is_zero(cross(sub(p, p1), s1)) for _, p in lines)
    if dot(sub(crossing[1], p1), cross(s1, crossing[0])) != 0:
        return False
    centre = _centre([lines[0], crossing])
    return all(is_zero(cross(sub(centre, p), s)) for s, p in lines)


def is_instance_of(patterns, assembly, mechanism) -> bool:
    """Whether ``mechanism`` honours every relation of the row (patterns per leg, assembly)."""
    if len(mechanism.branches) != len(patterns):
        return False
    for pattern, branch in zip(patterns, mechanism.branches):
        letters = [letter for letter, _ in elements(pattern)]
        if letters != [j.type for j in branch.joints]:
            return False
        if not all(relations_hold(pattern, branch).values()):
            return False
    if len(set(patterns)) > 1:
        return assembly.is_general
    return _assembly_holds(patterns[0], assembly, mechanism)


def known_name(patterns, assembly, platform_type: str) -> str:
    """The first catalogue mechanism that is an instance of the row, or ``''``."""
    for name, mechanism, kind in _catalogue():
        if kind == platform_type and is_instance_of(patterns, assembly, mechanism):
            return name
    return ""
