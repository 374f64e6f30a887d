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
    for g, condition in assembly.centres:
        if condition != "common":
            continue
        group = pattern.concurrent[g]
        centres = {_centre([(legs[i].direction, legs[i].point) for i in group[:2]])
                   for legs in pairs}
        if len(centres) != 1 or None in centres:
            return False
    return True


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
