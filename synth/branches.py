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
from gapoc.integer_linalg import integer_row
from gapoc.mechanism import branch_pairs, twist

from .instances import build_branch, relations_after_float_motion
from .patterns import PRISMATIC, parse_key

__all__ = ["BranchRecord", "branch_record", "branch_records", "instance_seed", "branch_numbers",
           "branch_poc_text",
           "generic_reference_point", "weaker_keys"]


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
    pairs = [p for b in branches for p in branch_pairs(b)]
    for k in range(start, start + 200):
        candidate = (7 * k + 3, -5 * k - 2, 11 * k + 1)
        if not any(p.point is not None and is_zero(cross(sub(candidate, p.point), p.direction))
                   for p in pairs):
            return candidate
    raise AssertionError("no generic reference point")  # unreachable: finitely many lines


def _integer_rows(twists):
    # each rational twist times the lcm of its denominators (no Fraction built per entry)
    return [integer_row(t) for t in twists]


def branch_numbers(branch) -> tuple[int, int, int, int]:
    """Exact (dim, rotations, translations, translation_span) of a branch at a generic o′."""
    pairs = branch_pairs(branch)
    o = generic_reference_point([branch])
    rows = _integer_rows([twist(p, o) for p in pairs])
    dim = integer_rank(rows)
    rotations = integer_rank([r[:3] for r in rows])
    # translation_span is the one number o′ can lower (on a special line or plane):
    # read it at a second point and keep the larger
    other = generic_reference_point([branch], start=37)
    span = max(integer_rank([r[3:] for r in rows]),
               integer_rank([r[3:] for r in _integer_rows([twist(p, other) for p in pairs])]))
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


def _sides(pattern):
    """Axes on the base side (before the first P/Pa) and the platform side (after the last)."""
    prismatic = [i for i, k in enumerate(pattern.kinds) if k in PRISMATIC]
    if not prismatic:
        return set(), set()
    return set(range(prismatic[0])), set(range(prismatic[-1] + 1, pattern.size))


def _conditional_ok(pattern):
    """Non-persistent parallel relations may only tie a base-side to a platform-side axis."""
    base, platform = _sides(pattern)
    members = {}
    for i, c in enumerate(pattern.classes):
        members.setdefault(c, []).append(i)
    for axes in members.values():
        if len(axes) < 2:
            continue
        inner = [i for i in axes if i not in base and i not in platform]
        if inner:
            return False
        if not (set(axes) & base and set(axes) & platform):
            return False
    return True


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
        survived = relations_after_float_motion(pattern, branch)
        persistent = all(survived.values())
        if not persistent:
            conditional = survived["perpendicular"] and survived["concurrent"] \
                and _conditional_ok(pattern)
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
    from .patterns import canonical, pattern_key

    pattern = parse_key(key)
    out = set()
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
            out.add(canonical(pattern.kinds, split, pattern.perpendicular, pattern.concurrent,
                              coax))
    for pair in pattern.perpendicular:
        out.add(canonical(pattern.kinds, classes, pattern.perpendicular - {pair},
                          pattern.concurrent, pattern.coaxial))
    for group in pattern.concurrent:
        if len(group) < pattern.size:
            continue  # a U or an S: what it does shows only in the assembly (3-RPS)
        out.add(canonical(pattern.kinds, classes, pattern.perpendicular,
                          [g for g in pattern.concurrent if g != group], pattern.coaxial))
    return sorted(pattern_key(p) for p in out)
