"""Families, a practical score, filters and orderings of catalogue rows.

Every function works on plain row dicts, as the synthesiser makes them
(numbers as ints) or as :func:`gapoc.catalogue.csv_io.read_catalogue` reads
them back (every value a string): the same answers either way.

The **family** of a row is its leg structure (the ``branch_structures``
text: ``R∥R-Pa-R; 4∥1``; legs of a mixed row joined by `` + ``), so the rows
of one family differ by their assembly conditions.

The **score** (lower is better) weighs what makes a mechanism practical::

    score = 3·J + O + 2·κ + 2·A + 2·Pa

* J — one-freedom joints in the longest leg (a C or a U counts 2, an S 3:
  as ``--max-joints`` counts them);
* O — over-constraints; κ — the coupling degree (unknown counts as 3);
* A — how far the farthest actuator is from the base (0: every actuated
  joint is its leg's first joint; no valid actuation counts as 5);
* Pa — parallelograms in the leg that has most.

Inactive joints (the ``inactive_joints`` column) are flagged, not scored;
``no_inactive`` filters them out.  Rows
are ordered by score, then J, then structure text; :func:`sort_rows` with a
column orders by that column first (numbers as numbers, empty cells last).

Examples
--------
>>> row = {"structure": "3-{-R∥R-Pa-R-; 4∥1}", "branch_structures": "R∥R-Pa-R; 4∥1",
...        "over_constraints": 3, "coupling_degree": 1, "actuation": "R11, R21, R31"}
>>> family(row), joints_per_leg(row), actuator_distance(row), parallelograms(row)
('R∥R-Pa-R; 4∥1', 4, 0, 1)
>>> score(row)    # 3·4 + 3 + 2·1 + 2·0 + 2·1
19
>>> as_text = {k: str(v) for k, v in row.items()}
>>> score(as_text), base_actuated(as_text)
(19, True)
"""

from __future__ import annotations

import re
from dataclasses import replace

from gapoc.errors import GapocError
from gapoc.mechanism import JOINT_FREEDOM

__all__ = ["family", "leg_joints", "joints_per_leg", "parallelograms", "actuator_distance",
           "base_actuated", "has_inactive_joints", "score", "RANK_FIELDS", "SORT_COLUMNS", "ranked_row", "sort_rows",
           "filter_rows", "check_filters", "check_sort", "rank_result"]

#: the columns ranking adds to a row
RANK_FIELDS = ("family", "joints_per_leg", "score")

#: columns :func:`sort_rows` accepts
SORT_COLUMNS = ("score", "family", "joints_per_leg", "structure", "n_branches",
                "branch_structures", "branch_poc", "assembly", "assembly_symbols",
                "platform_poc", "dof", "xi", "over_constraints", "derived", "actuation",
                "coupling_degree", "known_mechanism", "leg_classes", "inactive_joints",
                "status")

_JOINT = re.compile(r"Pa|[RPHCUS]")
_LABEL = re.compile(r"^(?:Pa|[RPHCUS])(\d)(\d+)[a-z]?$")
_NO_ACTUATION = 5
_UNKNOWN_KAPPA = 3


def _number(value):
    """An int from an int or its text; ``None`` for an empty cell."""
    if value is None or value == "":
        return None
    return int(value)


def family(row) -> str:
    """The row's family: its leg structure text."""
    return str(row["branch_structures"])


def leg_joints(row):
    """The joint types of every leg of the family, base first.

    >>> leg_joints({"branch_structures": "R∥R∥C + P-U-S; 3⊥1"})
    [['R', 'R', 'C'], ['P', 'U', 'S']]
    """
    legs = []
    for text in str(row["branch_structures"]).split(" + "):
        chain = text.split(";", 1)[0]
        legs.append(_JOINT.findall(chain))
    return legs


def joints_per_leg(row) -> int:
    """One-freedom joints in the longest leg (C and U count 2, S 3), as the
    synthesiser's ``max_joints`` counts them.

    >>> joints_per_leg({"branch_structures": "R∥R∥C + P-U-S; 3⊥1"})
    6
    """
    return max(sum(JOINT_FREEDOM[t] for t in leg) for leg in leg_joints(row))


def parallelograms(row) -> int:
    """Parallelogram (Pa) joints in the leg that has most."""
    return max(leg.count("Pa") for leg in leg_joints(row))


def actuator_distance(row):
    """Joints between the base and the farthest actuator (0: all on the base); ``None``
    when the row has no valid actuation.

    >>> actuator_distance({"actuation": "P11, R22, U31a"}), actuator_distance({"actuation": ""})
    (1, None)
    """
    labels = [x.strip() for x in str(row.get("actuation") or "").split(",") if x.strip()]
    if not labels:
        return None
    distances = []
    for label in labels:
        match = _LABEL.match(label)
        if match is None:
            raise GapocError(f"actuation: cannot read the joint label {label!r}")
        distances.append(int(match.group(2)) - 1)
    return max(distances)


def has_inactive_joints(row) -> bool:
    """Whether some joint of the row does not move in its full-cycle motion
    (the ``inactive_joints`` column is not empty).

    >>> has_inactive_joints({"inactive_joints": "R14, R24, R34"}), has_inactive_joints({})
    (True, False)
    """
    return bool(str(row.get("inactive_joints") or "").strip())


def base_actuated(row) -> bool:
    """Every actuated joint is the first joint of its leg."""
    return actuator_distance(row) == 0


def score(row) -> int:
    """The practical score of the module docstring (lower is better)."""
    kappa = _number(row.get("coupling_degree"))
    distance = actuator_distance(row)
    return (3 * joints_per_leg(row) + (_number(row.get("over_constraints")) or 0)
            + 2 * (_UNKNOWN_KAPPA if kappa is None else kappa)
            + 2 * (_NO_ACTUATION if distance is None else distance)
            + 2 * parallelograms(row))


def ranked_row(row) -> dict:
    """A copy of ``row`` with the :data:`RANK_FIELDS` filled in."""
    out = dict(row)
    out.update({"family": family(row), "joints_per_leg": joints_per_leg(row),
                "score": score(row)})
    return out


def _key_value(value):
    if isinstance(value, bool):
        return (0, int(value), "")
    if isinstance(value, int):
        return (0, value, "")
    text = "" if value is None else str(value)
    if text == "":
        return (2, 0, "")
    if re.fullmatch(r"-?\d+", text):
        return (0, int(text), "")
    return (1, 0, text)


def check_sort(column) -> None:
    """Refuse a column :func:`sort_rows` cannot order by (``None``: the score)."""
    if column is not None and column not in SORT_COLUMNS:
        raise GapocError(f"sort: unknown column {column!r}; choose among "
                         f"{', '.join(SORT_COLUMNS)}")


def sort_rows(rows, column: str | None = None):
    """The rows in catalogue order: by ``column`` first when given, then by score,
    joints per leg and structure.  Rows get the :data:`RANK_FIELDS` on the way.

    >>> rows = [{"structure": s, "branch_structures": b, "over_constraints": o,
    ...          "coupling_degree": 1, "actuation": "P11, P21, P31"}
    ...         for s, b, o in (("A", "P-P-Pa", 3), ("B", "P-P-P", 6), ("C", "P-P-P-P", 0))]
    >>> [(r["structure"], r["score"]) for r in sort_rows(rows)]
    [('C', 14), ('A', 16), ('B', 17)]
    >>> [r["structure"] for r in sort_rows(rows, "over_constraints")]
    ['C', 'A', 'B']
    >>> sort_rows(rows, "colour")
    Traceback (most recent call last):
    ...
    gapoc.errors.GapocError: sort: unknown column 'colour'; choose among score, family, ...
    """
    check_sort(column)
    ranked = [ranked_row(r) for r in rows]

    def key(row):
        first = _key_value(row[column]) if column else ()
        return first + (row["score"], row["joints_per_leg"], str(row["structure"]))

    return sorted(ranked, key=key)


def check_filters(*, max_joints_per_leg=None, max_over_constraints=None, max_kappa=None,
                  **_flags):
    """Refuse a negative limit, naming the parameter.

    >>> check_filters(max_kappa=-1)
    Traceback (most recent call last):
    ...
    gapoc.errors.GapocError: max_kappa must be a whole number at least 0, got -1
    """
    for name, value in (("max_joints_per_leg", max_joints_per_leg),
                        ("max_over_constraints", max_over_constraints), ("max_kappa", max_kappa)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)
                                  or value < 0):
            raise GapocError(f"{name} must be a whole number at least 0, got {value!r}")


def filter_rows(rows, *, max_joints_per_leg: int | None = None,
                max_over_constraints: int | None = None, max_kappa: int | None = None,
                base_actuated_only: bool = False, no_parallelogram: bool = False,
                no_inactive: bool = False):
    """The rows that pass every given filter, in their order.

    A row of unknown κ fails ``max_kappa``; ``no_inactive`` drops the rows with an
    ``inactive_joints`` entry (:func:`has_inactive_joints`).

    >>> rows = [{"branch_structures": "P-P-Pa", "over_constraints": "3", "coupling_degree": "1",
    ...          "actuation": "P11, P21, P31"},
    ...         {"branch_structures": "R∥R∥R-P", "over_constraints": "0", "coupling_degree": "2",
    ...          "actuation": "R12, R21, R31"}]
    >>> len(filter_rows(rows, max_kappa=1)), len(filter_rows(rows, no_parallelogram=True))
    (1, 1)
    >>> len(filter_rows(rows, base_actuated_only=True)), len(filter_rows(rows, max_joints_per_leg=3))
    (1, 1)
    >>> rows[0]["inactive_joints"] = "Pa13, Pa23, Pa33"
    >>> len(filter_rows(rows, no_inactive=True))
    1
    """
    check_filters(max_joints_per_leg=max_joints_per_leg,
                  max_over_constraints=max_over_constraints, max_kappa=max_kappa)

    def passes(row):
        if max_joints_per_leg is not None and joints_per_leg(row) > max_joints_per_leg:
            return False
        if max_over_constraints is not None and \
                (_number(row.get("over_constraints")) or 0) > max_over_constraints:
            return False
        if max_kappa is not None:
            kappa = _number(row.get("coupling_degree"))
            if kappa is None or kappa > max_kappa:
                return False
        if base_actuated_only and not base_actuated(row):
            return False
        if no_inactive and has_inactive_joints(row):
            return False
        return not (no_parallelogram and parallelograms(row) > 0)

    return [row for row in rows if passes(row)]


def rank_result(result):
    """A copy of a synthesis result in catalogue order, ids following that order.

    Accepted rows are ordered by :func:`sort_rows` (the score) and numbered
    ``<target>-0001`` on (so ``-0001`` is the best-ranked row), then the
    rejected rows, ordered the same way; each row's ``mechanism_file`` and the
    ``mechanisms`` map follow the new ids.  The order never depends on the
    ids, so ranking a ranked result changes nothing; an id names the same
    mechanism whatever order or filters a catalogue is shown with.
    """
    accepted = sort_rows(result.rows)
    rejected = sort_rows(result.rejected)
    mechanisms, out = {}, []
    for index, row in enumerate(accepted + rejected, start=1):
        new_id = f"{result.target}-{index:04d}"
        mechanisms[new_id] = result.mechanisms[row["id"]]
        row["id"], row["mechanism_file"] = new_id, f"mechanisms/{new_id}.json"
        out.append(row)
    return replace(result, rows=out[:len(accepted)], rejected=out[len(accepted):],
                   mechanisms=mechanisms)
