"""Branch POCs for the synthesiser: one small record per canonical pattern key.

Work is sent to workers as pattern keys (short strings) and comes back as
:class:`BranchRecord` tuples; a worker rebuilds the pattern from its key.
Every number is an exact rank: the instance has integer geometry and the
reference point integer coordinates, so the joint vectors are integer and
:func:`gapoc.exact.integer_rank` decides.

Examples
--------
>>> record = branch_record("R.R.R|0.0.0|||")
>>> record.dim, record.rotations, record.translations, record.translation_span
(3, 1, 2, 2)
>>> record.persistent
True
"""

from __future__ import annotations

import random
import zlib
from dataclasses import dataclass

from gapoc.exact import cross, integer_rank, is_zero, sub
from gapoc.mechanism import branch_pairs, integer_twist, twist, whole

from .instances import build_branch, relations_broken_by_float_motion, relations_broken_each
from .patterns import parse_key

__all__ = ["BranchRecord", "branch_record", "branch_records", "instance_seed", "branch_numbers",
           "branch_poc_text",
           "generic_reference_point", "weaker_keys", "weaker_relations", "fixed_sides"]


@dataclass(frozen=True)
class BranchRecord:
    """The POC numbers of one branch pattern (``dim`` is 0 when no instance exists)."""

    key: str
    freedom: int
    dim: int
    rotations: int
    translations: int
    translation_span: int
    persistent: bool
    conditional: bool
    text: str = ""

    @property
    def degenerate(self) -> bool:
        return self.dim < self.freedom

    @property
    def numbers(self):
        return (self.dim, self.rotations, self.translations, self.translation_span)


def instance_seed(key: str, salt: int = 0) -> int:
    """A seed that depends on the key only (stable across runs and machines)."""
    return zlib.crc32(f"{key}#{salt}".encode())


def generic_reference_point(branches, start: int = 1) -> tuple[int, int, int]:
    """An integer point on no joint axis of the given branches."""
    # the lines on ints where the geometry is whole (a generic instance's is): no Fractions
    lines = [(whole(p.point) or p.point, whole(p.direction) or p.direction)
             for b in branches for p in branch_pairs(b) if p.point is not None]
    for k in range(start, start + 200):
        candidate = (7 * k + 3, -5 * k - 2, 11 * k + 1)
        if not any(is_zero(cross(sub(candidate, point), direction)) for point, direction in lines):
            return candidate
    raise AssertionError("no generic reference point")  # unreachable: finitely many lines


def branch_numbers(branch) -> tuple[int, int, int, int]:
    """Exact (dim, rotations, translations, translation_span) of a branch at a generic o′."""
    pairs = branch_pairs(branch)
    o = generic_reference_point([branch])
    rows = [integer_twist(p, o) for p in pairs]
    dim = integer_rank(rows)
    rotations = integer_rank([r[:3] for r in rows])
    # translation_span is the one number o′ can lower (on a special line or plane):
    # read it at a second point and keep the larger
    other = generic_reference_point([branch], start=37)
    span = max(integer_rank([r[3:] for r in rows]),
               integer_rank([integer_twist(p, other)[3:] for p in pairs]))
    return dim, rotations, dim - rotations, span


def branch_poc_text(branch) -> str:
    """The qualified POC of a branch, its axes named A1, A2, … from the base.

    Two patterns with the same numbers can differ here: ``R⊥P-S`` has
    ``t^2(⊥A1)``, its translations tied to the R axis, ``R-P-S`` only ``t^2``.
    Rotations and independent translations do not depend on o′, so neither
    do the qualifiers.
    """
    from gapoc.poc import read_poc
    from gapoc.subspace import Subspace

    pairs = branch_pairs(branch)
    o = generic_reference_point([branch])
    names = [(f"A{i + 1}", p.kind, p.direction) for i, p in enumerate(pairs)]
    return read_poc(Subspace.span([twist(p, o) for p in pairs], 6), names).text


def fixed_sides(pattern, locked=()):
    """Axes whose direction stays fixed to the base, and those fixed to the platform.

    Only rotations turn directions (a P or a Pa translates its link): axis i
    keeps its direction relative to the base iff every R/H before it is
    parallel to it, relative to the platform iff every R/H after it is.
    Joints in ``locked`` (held still by the PM) turn nothing.

    >>> fixed_sides(parse_key("R.R.R.R|0.0.1.0|||"))     # R∥R-R-R; 4∥1
    ({0, 1}, {3})
    >>> fixed_sides(parse_key("P.R.P|0.1.2|||"))
    ({0, 1}, {1, 2})
    >>> fixed_sides(parse_key("P.R.P|0.1.2|||"), locked=(1,))
    ({0, 1, 2}, {0, 1, 2})
    """
    def fixed(i, others):
        return all(pattern.classes[j] == pattern.classes[i] for j in others
                   if pattern.kinds[j] in ("R", "H") and j not in locked)

    n = pattern.size
    return ({i for i in range(n) if fixed(i, range(i))},
            {i for i in range(n) if fixed(i, range(i + 1, n))})


def _conditional_ok(pattern, broken, locked=()) -> bool:
    """Relations the leg's motion breaks may only tie base-fixed to platform-fixed axes.

    Every axis of a broken parallel class or right angle must keep its
    direction relative to the base or to the platform (:func:`fixed_sides`,
    with the ``locked`` joints still): the platform's motion can then keep
    the relation, which the full-cycle verification of the PM decides.  A
    broken concurrency is never kept.

    >>> rrrr = parse_key("R.R.R.R|0.0.1.0|||")
    >>> _conditional_ok(rrrr, {("parallel", 0)})
    True
    >>> _conditional_ok(parse_key("R.R.R.R|0.1.0.2|||"), {("parallel", 0)})   # axis 3 turns
    False
    """
    base, platform = fixed_sides(pattern, locked)
    members = {}
    for i, c in enumerate(pattern.classes):
        members.setdefault(c, []).append(i)
    for kind, what in broken:
        if kind == "concurrent":
            return False
        axes = members[what] if kind == "parallel" else members[what[0]] + members[what[1]]
        if any(i not in base and i not in platform for i in axes):
            return False
    return True


def _conditional(pattern, branch, broken) -> bool:
    """Whether the platform's motion can keep the relations the leg's motion breaks.

    Decided by which links rotate (:func:`_conditional_ok`), with every
    joint moving or with one joint held still: a joint that the PM's motion
    never moves (an inactive joint: the third joint of ``R-R-R-R; meet(1,2),
    meet(1,4), meet(2,4)``, whose fourth axis meets the centre only while the
    third stays still).
    """
    if _conditional_ok(pattern, broken):
        return True
    lockings = [(j,) for j in range(pattern.size)]
    return any(_conditional_ok(pattern, still, locked=locked) for locked, still in
               zip(lockings, relations_broken_each(pattern, branch, lockings)))


def branch_record(key: str) -> BranchRecord:
    """The exact POC numbers of the pattern ``key`` at two generic instances.

    Usable records also carry the qualified POC text (:func:`branch_poc_text`).
    """
    pattern = parse_key(key)
    best = None
    for salt in (0, 1):
        branch = build_branch(pattern, random.Random(instance_seed(key, salt)))
        if branch is None:
            continue
        numbers = branch_numbers(branch)
        if best is None or numbers > best[0]:
            best = (numbers, branch)
    if best is None:
        return BranchRecord(key, pattern.size, 0, 0, 0, 0, False, False)
    numbers, branch = best
    persistent, conditional = True, False
    if numbers[0] == pattern.size:
        broken = relations_broken_by_float_motion(pattern, branch)
        persistent = not broken
        conditional = not persistent and _conditional(pattern, branch, broken)
    text = branch_poc_text(branch) if (persistent or conditional) and \
        numbers[0] == pattern.size else ""
    return BranchRecord(key, pattern.size, *numbers, persistent, conditional, text)


def branch_records(keys) -> list[BranchRecord]:
    """Records for a chunk of keys (the unit of parallel work)."""
    return [branch_record(k) for k in keys]


def weaker_keys(key: str) -> list[str]:
    """Keys of the patterns with one relation fewer that must change the POC.

    Every parallelism is tried (an axis split off its class), every
    perpendicular pair and the concurrency of a spherical chain, but not
    what the literature's families use as design choices or what acts only
    through the assembly: a P parallel to rotation axes (``P∥R∥R∥R``),
    coaxiality (a C), and the concurrent axes of a U or an S (the S of a
    3-RPS leg changes nothing in the leg's own POC, everything in the PM's).
    """
    return sorted(weaker_relations(key))


def weaker_relations(key: str) -> dict:
    """:func:`weaker_keys` with the classes (of ``key``) of the relation each one drops.

    >>> weaker_relations("P.R.P|0.1.2|0-1,1-2||")
    {'P.R.P|0.1.2|0-1||': frozenset({1, 2}), 'P.R.P|0.1.2|1-2||': frozenset({0, 1})}
    """
    from .patterns import canonical, pattern_key

    pattern = parse_key(key)
    out = {}

    def add(weaker, dropped):
        name = pattern_key(weaker)
        out[name] = out.get(name, frozenset()) | frozenset(dropped)

    classes = list(pattern.classes)
    members = {}
    for i, c in enumerate(classes):
        members.setdefault(c, []).append(i)
    fresh = max(classes) + 1
    for c, axes in members.items():
        if len(axes) < 2:
            continue
        kinds = [pattern.kinds[i] for i in axes]
        rotational = [k for k in kinds if k in ("R", "H")]
        for axis in axes:
            kind = pattern.kinds[axis]
            if kind == "P" and rotational:
                continue  # P ∥ R: a design choice
            if kind in ("R", "H") and len(rotational) == 1 and "P" in kinds \
                    and all(k in ("R", "H", "P") for k in kinds):
                continue  # the same P ∥ R seen from the R
            split = classes.copy()
            split[axis] = fresh
            coax = [p for p in pattern.coaxial if axis not in p]
            add(canonical(pattern.kinds, split, pattern.perpendicular, pattern.concurrent, coax),
                {c})
    for pair in pattern.perpendicular:
        add(canonical(pattern.kinds, classes, pattern.perpendicular - {pair},
                      pattern.concurrent, pattern.coaxial), pair)
    for group in pattern.concurrent:
        if len(group) < pattern.size:
            continue  # a U or an S: what it does shows only in the assembly (3-RPS)
        add(canonical(pattern.kinds, classes, pattern.perpendicular,
                      [g for g in pattern.concurrent if g != group], pattern.coaxial),
            {classes[i] for i in group})
    return dict(sorted(out.items()))
