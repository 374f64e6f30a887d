"""Reading a POC set from the subspace of the output link's motion (SPEC §1).

The read-out works on exact :class:`~gapoc.subspace.Subspace` and on
:class:`~gapoc.floating.FloatSubspace` alike.  Every number is a rank and
every qualifier a subspace relation (a joint direction lies in, spans or is
normal to a subspace), so a change of frame cannot change an answer.

Examples
--------
>>> from gapoc.subspace import Subspace
>>> # three parallel R axes along z, o′ at the origin (serial R∥R∥R)
>>> space = Subspace.span([(0, 0, 1, 0, -1, 0), (0, 0, 1, -2, 0, 0), (0, 0, 1, 1, 1, 0)])
>>> poc = read_poc(space, [("R1", "R", (0, 0, 1)), ("R2", "R", (0, 0, 1))])
>>> poc.type, poc.text
('2T1R', '[t^2(⊥R1); r^1(∥R1)]')
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, fields
from itertools import combinations

__all__ = ["POC", "read_poc", "motion_type", "ROTATIONAL_KINDS", "InconsistentRecordError",
           "record_problems", "check_record"]

ROTATIONAL_KINDS = ("R", "H")
_ROTATION = (0, 1, 2)
_TRANSLATION = (3, 4, 5)


@dataclass(frozen=True)
class POC:
    """The numbers and the Yang notation of one POC set."""

    dim: int
    rotations: int
    translations: int
    translation_span: int
    derived: int
    type: str
    text: str

    @property
    def poc(self) -> str:
        """The Yang notation, under its name in the JSON report (``platform.poc``)."""
        return self.text

    def as_dict(self) -> dict:
        out = asdict(self)
        out["poc"] = out.pop("text")
        return out

    @classmethod
    def from_dict(cls, data) -> "POC":
        """The inverse of :meth:`as_dict` (extra keys of ``data`` that are fields are read too).

        >>> record = POC(3, 0, 3, 3, 0, "3T0R", "[t^3; r^0]")
        >>> POC.from_dict(record.as_dict()) == record, record.poc
        (True, '[t^3; r^0]')
        """
        names = [f.name for f in fields(cls)]
        values = {name: data["poc" if name == "text" else name] for name in names
                  if name in data or name == "text"}
        return cls(**values)


class InconsistentRecordError(RuntimeError):
    """A POC record whose parts disagree: a bug in gapoc, never a user's mistake."""


_PIECE = re.compile(r"^(t|r)\^(\d+)(\(.*\))?$")


def _shown_counts(text):
    """``(t, derived, r)`` as the Yang text shows them, or None if it cannot be read."""
    if not (text.startswith("[") and text.endswith("]")) or "; " not in text:
        return None
    left, right = text[1:-1].rsplit("; ", 1)
    shown = {"t": 0, "derived": 0, "r": 0}
    for piece in left.split(" ∪ ") + [right]:
        match = _PIECE.match(piece)
        if match is None:
            return None
        kind = "derived" if match.group(3) == "(derived)" else match.group(1)
        shown[kind] += int(match.group(2))
    return shown["t"], shown["derived"], shown["r"]


def record_problems(record) -> list:
    """What is wrong with a POC record (a :class:`POC` or its ``as_dict``); empty if nothing.

    The laws of SPEC §1: ``dim = translations + rotations``, ``derived =
    translation_span − translations`` with ``0 ≤ derived ≤ rotations``, every
    count within 0..3, the type ``aTbR`` and the Yang text naming the same
    counts.

    >>> record_problems({"dim": 3, "rotations": 1, "translations": 3, "translation_span": 3,
    ...                  "derived": 0, "type": "3T1R", "poc": "[t^3; r^1]"})
    ['dim 3 is not translations 3 + rotations 1']
    """
    if isinstance(record, POC):
        record = record.as_dict()
    dim, r, t = record["dim"], record["rotations"], record["translations"]
    span, derived = record["translation_span"], record["derived"]
    problems = []
    if dim != t + r:
        problems.append(f"dim {dim} is not translations {t} + rotations {r}")
    if not (0 <= r <= 3 and 0 <= t <= 3 and 0 <= span <= 3):
        problems.append(f"a count outside 0..3 (t {t}, r {r}, span {span})")
    if derived != span - t or not 0 <= derived <= r:
        problems.append(f"derived {derived} is not translation_span {span} − translations {t} "
                        f"within 0..rotations {r}")
    if record["type"] != motion_type(t, r):
        problems.append(f"type {record['type']} is not {motion_type(t, r)}")
    shown = _shown_counts(record["poc"])
    if shown is None:
        problems.append(f"notation {record['poc']!r} cannot be read")
    elif shown != (t, derived, r):
        problems.append(f"notation {record['poc']!r} does not show t^{t}, "
                        f"{derived} derived, r^{r}")
    return problems


def check_record(record) -> None:
    """Raise :class:`InconsistentRecordError` when the record's parts disagree.

    Every POC the analyser emits passes through here, so a record read from
    two different rank decisions cannot leave gapoc.

    >>> check_record({"dim": 3, "rotations": 2, "translations": 2, "translation_span": 2,
    ...               "derived": 0, "type": "2T2R", "poc": "[t^2; r^2]"})
    Traceback (most recent call last):
    ...
    gapoc.poc.InconsistentRecordError: inconsistent POC record: dim 3 is not translations 2 + rotations 2
    """
    problems = record_problems(record)
    if problems:
        raise InconsistentRecordError("inconsistent POC record: " + "; ".join(problems))


def motion_type(translations: int, rotations: int) -> str:
    """``aTbR`` from the numbers of independent translations and rotations."""
    return f"{translations}T{rotations}R"


def _nonzero(vector) -> bool:
    return any(abs(float(x)) > 0 for x in vector)


def _parallel_qualifier(space, names):
    for label, _, direction in names:
        if _nonzero(direction) and space.contains(direction):
            return f"∥{label}"
    return None


def _normal_qualifier(space, names):
    for label, _, direction in names:
        if _nonzero(direction) and space.orthogonal_to(direction):
            return f"⊥{label}"
    return None


def _fitting(space, directions, relation):
    """For each direction: nonzero, and in the space (``∥``) or normal to it (``⊥``)."""
    nonzero = [_nonzero(d) for d in directions]
    batch = getattr(space, "contains_each", None)
    if relation == "∥" and batch is not None:      # a float space: one batch of SVDs
        inside = iter(batch([d for d, keep in zip(directions, nonzero) if keep]))
        return [keep and next(inside) for keep in nonzero]
    test = space.contains if relation == "∥" else space.orthogonal_to
    return [keep and test(d) for d, keep in zip(directions, nonzero)]


def _pair_qualifier(space, names, relation):
    """``∥◇(X,Y)`` (two directions spanning the plane ``space``) or ``⊥◇(X,Y)``."""
    # each direction is tested against the space once, not once per pair
    fits = _fitting(space, [d for _, _, d in names], relation)
    span = type(space).span
    for (i, (la, _, a)), (j, (lb, _, b)) in combinations(enumerate(names), 2):
        if fits[i] and fits[j] and span([a, b], 3).dim == 2:
            return f"{relation}◇({la},{lb})"
    return None


def _rotation_qualifier(space, names):
    names = [n for n in names if n[1] in ROTATIONAL_KINDS]
    if space.dim == 1:
        return _parallel_qualifier(space, names)
    if space.dim == 2:
        return _pair_qualifier(space, names, "∥") or _normal_qualifier(space, names)
    return None


def _translation_qualifier(space, names):
    prismatic_first = [n for n in names if n[1] == "P"] + [n for n in names if n[1] != "P"]
    if space.dim == 1:
        return _parallel_qualifier(space, prismatic_first) or \
            _pair_qualifier(space, names, "⊥")
    if space.dim == 2:
        return _normal_qualifier(space, names) or _pair_qualifier(space, prismatic_first, "∥")
    return None


def read_poc(space, names=()) -> POC:
    """The POC of the motion subspace ``space`` of G^6 = (ω | v at o′).

    ``names`` lists ``(label, kind, direction)`` for the joints whose axes
    may qualify the set; qualifiers are given only where one describes the
    subspace exactly.
    """
    names = list(names)
    # one rank decision splits the space: r rotations, dim − r pure translations
    split = getattr(space, "split", None)
    rotation_space, translation_space = split(_ROTATION) if split else \
        (space.project(_ROTATION), space.zero_on(_ROTATION))
    velocity_space = space.project(_TRANSLATION)
    rotations = rotation_space.dim
    translations = translation_space.dim
    span = velocity_space.dim
    derived = span - translations
    t_part = f"t^{translations}"
    if translations:
        q = _translation_qualifier(translation_space, names)
        t_part += f"({q})" if q else ""
    r_part = f"r^{rotations}"
    if rotations:
        q = _rotation_qualifier(rotation_space, names)
        r_part += f"({q})" if q else ""
    pieces = []
    if translations or not derived:
        pieces.append(t_part)
    if derived:
        pieces.append(f"t^{derived}(derived)")
    text = f"[{' ∪ '.join(pieces)}; {r_part}]"
    poc = POC(space.dim, rotations, translations, span, derived,
              motion_type(translations, rotations), text)
    check_record(poc)
    return poc
