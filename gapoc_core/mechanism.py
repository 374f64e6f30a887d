"""The mechanism model: plain values with exact geometry, and their joint vectors.

A :class:`Mechanism` is a tuple of branches, each a tuple of :class:`Joint`
listed from the base to the output link.  Compound joints (C, U, S) are
expanded into one-degree-of-freedom :class:`Pair` values; a pair's joint
vector in G^6, measured at the reference point o′, is its :func:`twist`
(SPEC §1): ``R = s·(e1,e2,e3) + ((p − o′) × s)·(e4,e5,e6)``.

Examples
--------
>>> r = Joint("R", "R1", axis=(0, 0, 1), point=(1, 0, 0))
>>> [str(x) for x in twist(pairs_of(r)[0], (0, 0, 0))]
['0', '0', '1', '0', '-1', '0']
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

from .exact import add, cross, scale, sub
from .integer_linalg import integer_row

__all__ = [
    "JOINT_TYPES",
    "JOINT_FREEDOM",
    "Joint",
    "Branch",
    "Mechanism",
    "Pair",
    "pairs_of",
    "twist",
    "integer_twist",
    "whole",
    "branch_pairs",
    "direction_names",
]

#: degrees of freedom of every joint type gapoc knows
JOINT_FREEDOM = {"R": 1, "P": 1, "H": 1, "Pa": 1, "C": 2, "U": 2, "S": 3}
JOINT_TYPES = tuple(JOINT_FREEDOM)

_S_AXES = ((Fraction(1), Fraction(0), Fraction(0)),
           (Fraction(0), Fraction(1), Fraction(0)),
           (Fraction(0), Fraction(0), Fraction(1)))


@dataclass(frozen=True)
class Joint:
    """One joint, with exact geometry in the base frame at the configuration described.

    Fields not used by a type are ``None``: ``axis`` (R, P, H, C, Pa),
    ``point`` (R, H, C, U, S), ``axes`` (U: base side first), ``pitch`` (H),
    ``crank`` (Pa: proximal to distal pivot, ⊥ axis).
    """

    type: str
    name: str
    axis: tuple | None = None
    point: tuple | None = None
    axes: tuple | None = None
    pitch: Fraction | None = None
    crank: tuple | None = None
    actuated: bool = False

    @property
    def freedom(self) -> int:
        return JOINT_FREEDOM[self.type]


@dataclass(frozen=True)
class Branch:
    name: str
    joints: tuple

    @property
    def freedom(self) -> int:
        return sum(j.freedom for j in self.joints)


@dataclass(frozen=True)
class Mechanism:
    """A serial chain (one branch) or a parallel mechanism (two or more)."""

    name: str
    branches: tuple
    reference_point: tuple | None = None
    notes: tuple = field(default=())

    @property
    def is_parallel(self) -> bool:
        return len(self.branches) > 1

    def with_reference_point(self, point) -> "Mechanism":
        return replace(self, reference_point=tuple(point))


@dataclass(frozen=True)
class Pair:
    """A one-degree-of-freedom pair: ``kind`` is R, P, H or Pa.

    ``label`` names it in reports (``R11``; ``U21a`` for the first axis of a
    U); ``joint`` is the index of its joint in the branch, ``order`` its
    position among the branch's pairs (0 at the base).  ``direction`` is the
    axis (the pivot direction for Pa); ``crank`` is used by Pa only.
    """

    kind: str
    label: str
    direction: tuple
    point: tuple | None
    pitch: Fraction
    joint: int
    order: int
    actuated: bool
    crank: tuple | None = None


def pairs_of(joint: Joint, joint_index: int = 0, first_order: int = 0):
    """The one-degree-of-freedom pairs a joint is made of, base side first."""
    zero = Fraction(0)

    def pair(kind, label, direction, point=None, pitch=zero, k=0, actuated=False):
        return Pair(kind, label, tuple(direction), None if point is None else tuple(point),
                    pitch, joint_index, first_order + k, actuated)

    t, name = joint.type, joint.name
    if t == "R":
        return (pair("R", name, joint.axis, joint.point, actuated=joint.actuated),)
    if t == "P":
        return (pair("P", name, joint.axis, actuated=joint.actuated),)
    if t == "H":
        return (pair("H", name, joint.axis, joint.point, joint.pitch, actuated=joint.actuated),)
    if t == "Pa":
        return (Pair("Pa", name, tuple(joint.axis), None, zero, joint_index,
                     first_order, joint.actuated, tuple(joint.crank)),)
    if t == "C":
        return (pair("R", name + "r", joint.axis, joint.point, k=0),
                pair("P", name + "p", joint.axis, k=1))
    if t == "U":
        a, b = joint.axes
        return (pair("R", name + "a", a, joint.point, k=0),
                pair("R", name + "b", b, joint.point, k=1))
    if t == "S":
        return tuple(pair("R", name + "xyz"[k], _S_AXES[k], joint.point, k=k) for k in range(3))
    raise ValueError(f"unknown joint type {t!r}")


def branch_pairs(branch: Branch):
    """All pairs of a branch, in order from the base."""
    out = []
    for index, joint in enumerate(branch.joints):
        out.extend(pairs_of(joint, index, len(out)))
    return tuple(out)


def twist(pair: Pair, reference_point) -> tuple:
    """The joint vector of a pair in G^6, measured at ``reference_point``.

    For ``Pa`` the vector is the distal bar's translation velocity ``n × c``
    (pivot direction ``n``, crank ``c``).
    """
    zero = (Fraction(0),) * 3
    if pair.kind == "P":
        return zero + tuple(pair.direction)
    if pair.kind == "Pa":
        return zero + cross(pair.direction, pair.crank)
    moment = cross(sub(pair.point, reference_point), pair.direction)
    if pair.kind == "H":
        moment = add(moment, scale(pair.pitch, pair.direction))
    return tuple(pair.direction) + moment


def direction_names(mechanism: Mechanism, branch_pairs_list=None, directions=None):
    """Named directions for POC qualifiers: ``[(label, kind, vector), ...]``.

    R, H and C axes, U axes and P directions give their own direction; a Pa
    gives its pivot direction.  S joints give none (their axes are arbitrary).
    ``directions`` (per branch, aligned with the pairs) replaces the pairs'
    own directions, for a pose reached by numerical motion.
    """
    names = []
    if branch_pairs_list is None:
        branch_pairs_list = [branch_pairs(b) for b in mechanism.branches]
    if directions is None:
        directions = [[p.direction for p in pairs] for pairs in branch_pairs_list]
    for branch, pairs, vectors in zip(mechanism.branches, branch_pairs_list, directions):
        for pair, vector in zip(pairs, vectors):
            joint = branch.joints[pair.joint]
            if joint.type == "S" or (joint.type == "C" and pair.kind == "P"):
                continue
            label = joint.name if joint.type == "C" else pair.label
            names.append((label, pair.kind, vector))
    return names


def whole(vector) -> list[int] | None:
    """``vector`` as ints when every entry is a whole number (int or Fraction), else None.

    >>> whole((Fraction(3), -2, Fraction(0))), whole((Fraction(1, 2), 0, 0))
    ([3, -2, 0], None)
    """
    out = []
    for x in vector:
        if type(x) is int:
            out.append(x)
        elif type(x) is Fraction and x.denominator == 1:
            out.append(x.numerator)
        else:
            return None
    return out


def integer_twist(pair: Pair, reference_point) -> list[int]:
    """``integer_row(twist(pair, reference_point))``: the joint vector as a row of ints
    (a positive multiple of it), computed on ints when the geometry is whole, as a
    generic instance's is (the same row, with no Fraction arithmetic).

    >>> r = pairs_of(Joint("R", "R1", axis=(0, 0, 2), point=(1, 0, 0)))[0]
    >>> integer_twist(r, (0, 0, 0)) == integer_row(twist(r, (0, 0, 0))) == [0, 0, 2, 0, -2, 0]
    True
    """
    d = whole(pair.direction)
    if d is not None:
        if pair.kind == "P":
            return [0, 0, 0] + d
        if pair.kind == "Pa":
            c = whole(pair.crank)
            if c is not None:
                return [0, 0, 0] + list(cross(d, c))
        elif pair.kind == "R":
            p, o = whole(pair.point), whole(reference_point)
            if p is not None and o is not None:
                return d + list(cross((p[0] - o[0], p[1] - o[1], p[2] - o[2]), d))
    return integer_row(twist(pair, reference_point))
