"""The synthesiser's catalogue as seen by the brute force: its files, not its code.

Reads ``catalogue.csv`` (columns by name) and every row's ``gapoc.mechanism/1`` file
with plain ``json``, and turns each branch into the brute force's legs of R/P joints
(``geometry``): a C is an R and a P on its axis, a U two R's through its point, an S
three R's through its centre (with generic directions of their own, drawn per leg: any
three independent axes make the same joint).  Pa and H are outside the vocabulary.

Examples
--------
>>> joint = {"type": "C", "axis": [0, 0, 1], "point": ["1/2", 0, 0]}
>>> expand_joint(joint, 0)
[('R', (0, 0, 1), (Fraction(1, 2), 0, 0)), ('P', (0, 0, 1), None)]
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import random
from fractions import Fraction
from pathlib import Path

import geometry

__all__ = ["read_catalogue", "expand_joint", "legs_of"]


def _number(x):
    value = Fraction(str(x)) if not isinstance(x, float) else Fraction(x)
    return int(value) if value.denominator == 1 else value


def _vector(v):
    return tuple(_number(x) for x in v)


def _integer_direction(v):
    """A direction as an integer vector (denominators cleared)."""
    v = [Fraction(str(x)) if not isinstance(x, float) else Fraction(x) for x in v]
    scale = math.lcm(*(x.denominator for x in v))
    return tuple(int(x * scale) for x in v)


def expand_joint(joint, leg_index: int):
    """The R/P joints of one joint of a mechanism file (raises OutsideVocabulary)."""
    kind = joint["type"]
    if kind == "R":
        return [("R", _integer_direction(joint["axis"]), _vector(joint["point"]))]
    if kind == "P":
        return [("P", _integer_direction(joint["axis"]), None)]
    if kind == "C":
        s, p = _integer_direction(joint["axis"]), _vector(joint["point"])
        return [("R", s, p), ("P", s, None)]
    if kind == "U":
        p = _vector(joint["point"])
        return [("R", _integer_direction(a), p) for a in joint["axes"]]
    if kind == "S":
        return _s_axes(_vector(joint["point"]), random.Random(1000 + leg_index), ())
    raise geometry.OutsideVocabulary(f"joint type {kind}")


def _s_axes(centre, rng, others):
    """Three R's through ``centre`` whose directions carry no relation: none parallel or
    perpendicular to each other or to an axis of ``others`` (the leg's other joints), and
    every R of ``others`` meets all three or none (it meets them all when it passes
    through the centre).  An S has no axes of its own: a right angle between a drawn
    axis and another joint would be a relation of the reader's drawing, not of the row
    (and differ from leg to leg: "legs with different in-leg relations")."""
    while True:
        axes = [tuple(rng.randint(-9, 9) for _ in range(3)) for _ in range(3)]
        if geometry.rank(axes) == 3 and _generic(centre, axes, others):
            return [("R", a, centre) for a in axes]


def _generic(centre, axes, others) -> bool:
    for a, b in itertools.combinations(axes, 2):
        if geometry.dot(a, b) == 0:
            return False
    for kind, s, p in others:
        for a in axes:
            if geometry.parallel(a, s) or geometry.dot(a, s) == 0:
                return False
        if kind == "R":
            meets = {geometry.dot(geometry.sub(p, centre), geometry.cross(a, s)) == 0
                     for a in axes}
            if len(meets) > 1:
                return False
    return True


def legs_of(document):
    """The legs (tuples of R/P joints) of a parsed ``gapoc.mechanism/1`` document.

    The three axes of an S are drawn last, generic against the leg's other joints
    (:func:`_s_axes`)."""
    legs = []
    for k, branch in enumerate(document["branches"]):
        parts = [None if joint["type"] == "S" else expand_joint(joint, k)
                 for joint in branch["joints"]]
        rng = random.Random(1000 + k)
        for i, joint in enumerate(branch["joints"]):
            if joint["type"] == "S":
                others = [j for part in parts if part for j in part]
                parts[i] = _s_axes(_vector(joint["point"]), rng, others)
        legs.append(tuple(j for part in parts for j in part))
    return tuple(legs)


def read_catalogue(directory):
    """Rows of ``catalogue.csv``: the CSV fields plus ``legs`` (or ``outside``, why not).

    Only accepted rows are returned (a ``status`` column, when present, says so).
    """
    directory = Path(directory)
    rows = []
    with open(directory / "catalogue.csv", encoding="utf-8", newline="") as handle:
        for record in csv.DictReader(handle):
            if record.get("status", "accepted") != "accepted":
                continue
            row = dict(record)
            document = json.loads((directory / record["mechanism_file"]).read_text("utf-8"))
            try:
                row["legs"] = legs_of(document)
                row["outside"] = ""
            except geometry.OutsideVocabulary as error:
                row["legs"], row["outside"] = None, str(error)
            rows.append(row)
    return rows
