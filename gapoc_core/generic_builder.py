"""Generic instances of structures: exact rational geometry, checked exactly.

:func:`build_mechanism` draws the directions and points of a :class:`~gapoc.structure.Structure`
and keeps a draw only when no relation holds that was not stated
(:func:`gapoc.genericity.unstated_relations`, the one genericity check, measured on the built
mechanism); relations the stated ones force (every one of :data:`_EVIDENCE` independent draws
shows them, up to what each draw's own relations imply) are accepted and named in the
mechanism's ``notes``.  It is the one generic-instance builder: the synthesiser builds its
branches and mechanisms with it too.  :mod:`gapoc.notation` says what "generic" covers.

Examples
--------
>>> m = build_mechanism("R-R; 1⊥2", seed=2)
>>> a, b = (j.axis for j in m.branches[0].joints)
>>> sum(x * y for x, y in zip(a, b))
Fraction(0, 1)
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from fractions import Fraction
from typing import NamedTuple

from .direction_draw import cross, direction_order, draw_directions
from .errors import NotationError
from .exact import null_space
from .mechanism import Branch, Joint, Mechanism
from .notation_parser import parse_structure
from .notation_printer import format_structure
from .genericity import DIRECTION_KINDS, describe, implies, relations_holding, unstated_relations
from .structure import JOINT_AXES, Conflict, Structure, joint_name, plan_structure

__all__ = ["build_mechanism", "clean_draw_shows", "draw_instance"]

#: draws of the whole geometry before giving up on a generic instance
_ATTEMPTS = 60
#: draws that must all show a direction relation before it is taken as implied
_EVIDENCE = 4
#: direction orders tried at most, draws per order, and orders compared when
#: some relations are forced
_ORDERS = 8
_DRAWS_PER_ORDER = 10
_ORDERS_WHEN_FORCED = 3
_POSITION_BOUND = 9


def _point_entities(plan):
    """Common points and S centres: ``[(line roots, S joints (b, j))]``.

    A common point has two or more lines, or S centres placed there by an
    ``@`` condition; every other S centre is a point of its own.
    """
    resolved = plan.resolved
    entities = [[set(point), []] for point in resolved.points if len(point) >= 2]
    for line_keys, s_joints in plan.s_points:
        roots = {resolved.line[k] for k in line_keys}
        entity = next((e for e in entities if roots & e[0]), None)
        if entity is None:
            entities.append([roots, list(s_joints)])
        else:
            entity[0] |= roots
            entity[1] += list(s_joints)
    placed = {s for _, joints in entities for s in joints}
    for b, pattern in enumerate(plan.structure.branches):
        for j, letter in enumerate(pattern.joints):
            if letter == "S" and (b, j) not in placed:
                entities.append([set(), [(b, j)]])
    return [(frozenset(lines), tuple(joints)) for lines, joints in entities]


def _draw_positions(plan, directions, rng):
    """Exact points: a random solution of the linear incidence conditions.

    The unknowns are the common points (a line through one is based there);
    a line through two or more of them ties them (``(P2 − P1) × d = 0``), and
    only then is a linear system solved.  Every other line gets a random base.
    """
    resolved = plan.resolved
    lines = sorted(resolved.lines)
    entities = _point_entities(plan)
    through = {root: [e for e, (point, _) in enumerate(entities) if root in point]
               for root in lines}
    ncols = 3 * len(entities)
    rows = []
    for root in lines:
        d = directions[resolved.direction[root]]
        first = through[root][:1]
        for e in through[root][1:]:
            # (P_e − P_first) × d = 0, one row per component
            for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
                row = [0] * ncols
                for var, sign in ((3 * e, 1), (3 * first[0], -1)):
                    row[var + j] += sign * d[k]
                    row[var + k] -= sign * d[j]
                rows.append(row)
    if rows:
        values = [Fraction(0)] * ncols
        for vector in null_space(rows, ncols):
            c = rng.randint(-_POSITION_BOUND, _POSITION_BOUND)
            if c:
                values = [x + c * y for x, y in zip(values, vector)]
    else:
        values = [rng.randint(-_POSITION_BOUND, _POSITION_BOUND) for _ in range(ncols)]
    points = [tuple(values[3 * e:3 * e + 3]) for e in range(len(entities))]
    free = {root: tuple(rng.randint(-_POSITION_BOUND, _POSITION_BOUND) for _ in range(3))
            for root in lines if not through[root]}
    # a line through a common point is based there: the same line, simpler numbers
    bases = {root: points[through[root][0]] if through[root] else free[root] for root in lines}
    if rows:
        # one homothety about the origin makes every coordinate a small integer
        used = [x for p in list(bases.values()) + points for x in p]
        denominator = math.lcm(*(Fraction(x).denominator for x in used)) if used else 1
        common = math.gcd(*(int(x * denominator) for x in used)) if used else 1
        factor = Fraction(denominator, common or 1)
        bases = {root: tuple(int(x * factor) for x in p) for root, p in bases.items()}
        points = [tuple(int(x * factor) for x in p) for p in points]
    return bases, entities, points


def _accidental(plan, geometry, pitches) -> dict:
    """Every relation one draw has that was not stated: ``{relation: (level, relation to
    describe)}`` (empty: the draw is clean).

    The check is :func:`gapoc.genericity.unstated_relations`, measured on the
    draw's joints (:func:`_joint_values` on its integers, as the built
    mechanism has them), plus one relation of the plan alone: a named
    direction no axis follows (every axis ⊥ it) parallel to an axis group
    or another named direction would state more than asked.
    """
    measured = _Measured(tuple(_MeasuredBranch(tuple(_MeasuredJoint(letter, **values)
                                                      for letter, _, values in joints))
                               for joints in _joint_values(plan, *geometry, pitches)))
    found = {relation: (level, relation)
             for relation, level in unstated_relations(plan, measured).items()}
    directions = geometry.directions
    for r in sorted(plan.virtual):
        for k in sorted(plan.resolved.groups):
            if k != r and not any(cross(directions[r], directions[k])):
                found.setdefault(("∥named", r, k), ("direction", ("∥", r, k)))
    return found


class _Measured(NamedTuple):
    """A draw as the genericity check reads a mechanism: its branches."""

    branches: tuple


class _MeasuredBranch(NamedTuple):
    joints: tuple


class _MeasuredJoint(NamedTuple):
    """A joint of a draw with its integer geometry (the attributes of
    :class:`~gapoc.mechanism.Joint` the genericity check reads)."""

    type: str
    axis: tuple = None
    axes: tuple = ()
    point: tuple = None
    crank: tuple = None
    pitch: object = None


def _joint_values(plan, directions, cranks, bases, entities, points, pitches):
    """Each branch's joints of a draw: ``[(letter, label, {field: integer value})]``, the
    fields of :class:`~gapoc.mechanism.Joint` (a pitch is its Fraction)."""
    resolved, structure = plan.resolved, plan.structure

    def line_point(key):
        root = resolved.line[key]
        for e, (point, _) in enumerate(entities):
            if root in point:
                return tuple(points[e])
        return tuple(bases[root])

    def direction(key):
        return tuple(directions[resolved.direction[key]])

    s_centres = {s: tuple(points[e]) for e, (_, s_joints) in enumerate(entities)
                 for s in s_joints}
    out = []
    for b, pattern in enumerate(structure.branches):
        joints, axis = [], 1
        for j, letter in enumerate(pattern.joints):
            key = ("a", b, axis)
            if letter in ("R", "C"):
                values = {"axis": direction(key), "point": line_point(key)}
            elif letter == "H":
                values = {"axis": direction(key), "point": line_point(key),
                          "pitch": pitches[(b, j)]}
            elif letter == "P":
                values = {"axis": direction(key)}
            elif letter == "Pa":
                values = {"axis": direction(key), "crank": tuple(cranks[("crank", b, j)])}
            elif letter == "U":
                second = ("a", b, axis + 1)
                both = {resolved.line[key], resolved.line[second]}
                centre = next(points[e] for e, (point, _) in enumerate(entities)
                              if both <= point)
                values = {"axes": (direction(key), direction(second)), "point": tuple(centre)}
            else:
                values = {"point": s_centres[(b, j)]}
            joints.append((letter, joint_name(structure, b, j), values))
            axis += JOINT_AXES[letter]
        out.append(joints)
    return out


def _mechanism(plan, directions, cranks, bases, entities, points, pitches, name):
    """The mechanism of one draw: :func:`_joint_values` with exact (Fraction) coordinates."""
    parallel = plan.structure.is_parallel

    def exact(v):
        return tuple(Fraction(x) for x in v)

    branches = []
    for b, joints in enumerate(_joint_values(plan, directions, cranks, bases, entities, points,
                                             pitches)):
        built = []
        for letter, label, values in joints:
            values = {field: value if field == "pitch" else
                      tuple(exact(v) for v in value) if field == "axes" else exact(value)
                      for field, value in values.items()}
            built.append(Joint(letter, label, **values))
        branches.append(Branch(f"leg {b + 1}" if parallel else "chain", tuple(built)))
    return Mechanism(name, tuple(branches))


def build_mechanism(text_or_structure, *, seed: int = 0, name: str | None = None) -> Mechanism:
    """A generic instance of a structure, with exact rational geometry.

    Directions and points are small integers drawn from
    ``random.Random(seed)``: parallel groups share one direction, a
    direction that must be ⊥ others is drawn in their orthogonal complement,
    common points and coaxial lines come from an exact solution of the
    incidence conditions.  The instance is then checked exactly for any
    relation that was not asked for (see the module docstring) and drawn
    again if it has one; direction relations the stated ones force are
    accepted and listed in ``notes``.  ``reference_point`` is left ``None``.

    Parameters
    ----------
    text_or_structure : str or Structure
    seed : int, optional
        The same seed gives the same mechanism.
    name : str, optional
        The mechanism's name; by default the canonical structure text.

    Raises
    ------
    NotationError
        When the text cannot be read, or the relations cannot all hold in
        space, or every draw has an unstated relation among positions (the
        relations force it, or the builder cannot draw them: three lines
        meeting pairwise at three different points, say).

    Examples
    --------
    >>> m = build_mechanism("3-{-R-R-R-; concurrent(1,2,3)}[all@o]", seed=3)
    >>> len({j.point for b in m.branches for j in b.joints})
    1
    >>> m = build_mechanism("U-P-U; 1∥5, 2∥4")
    >>> u1, p, u2 = m.branches[0].joints
    >>> u1.axes == (u2.axes[1], u2.axes[0]), [j.name for j in (u1, p, u2)]
    (True, ['U1', 'P2', 'U3'])
    """
    if isinstance(text_or_structure, str):
        structure = parse_structure(text_or_structure)
    elif isinstance(text_or_structure, Structure):
        structure = text_or_structure
    else:
        raise TypeError(f"build_mechanism expects notation text or a Structure, "
                        f"got {type(text_or_structure).__name__}")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if name is not None and not isinstance(name, str):
        raise TypeError(f"name must be a string or None, got {name!r}")
    try:
        plan = plan_structure(structure)
    except Conflict as conflict:
        raise NotationError(f"contradictory relations: {conflict}") from None
    text = format_structure(structure)
    rng = random.Random(seed)
    pitches = _draw_pitches(structure, rng)
    mechanism, found, problems = _search(plan, rng, pitches)
    if mechanism is None:
        worst = max(problems, key=problems.get)
        count = problems[worst]
        worst = worst if isinstance(worst, str) else describe(plan, worst)
        if worst.startswith("the perpendicular relations"):
            advice = "change the relations"
        else:
            advice = ("the stated relations may force it (then state it), or ask for lines the "
                      "builder cannot draw (such as three lines meeting pairwise at three "
                      "points)")
        raise NotationError(f"cannot build a generic instance of {text!r}: in {count} "
                            f"of {_ATTEMPTS} draws {worst}; {advice}")
    mechanism = replace(mechanism, name=text if name is None else name)
    return replace(mechanism, notes=_implied_note(plan, mechanism, found))


def _one_draw(structure: Structure, seed: int):
    """``(plan, geometry, pitches)`` of the one draw ``seed`` makes of ``structure``'s
    geometry (the first direction order), or None when its relations cannot all hold."""
    try:
        plan = plan_structure(structure)
    except Conflict:
        return None
    rng = random.Random(seed)
    pitches = _draw_pitches(structure, rng)
    directions, cranks, problem = draw_directions(plan, direction_order(plan), rng)
    if problem is not None:
        return None
    return plan, _Geometry(directions, cranks, *_draw_positions(plan, directions, rng)), pitches


def draw_instance(structure: Structure, seed: int = 0, clean: bool = True) -> Mechanism | None:
    """One draw of ``structure``'s geometry, for screens: no redraws, no numbers checked.

    The stated relations hold exactly; with ``clean``, no other relation of the
    vocabulary may (the genericity check on this one draw): one can put the draw on
    another component of the stated relations, with higher ranks than a generic
    instance's (``[2∥d2, 1⊥d]`` with d ∥ d2 frees the pivots d × d2 fixes).  A clean
    draw's ranks (a leg's twists, the closure) are at most a generic instance's.  None
    when the relations cannot all hold, the first order gets stuck, or not clean.

    >>> a, b = (j.axis for j in draw_instance(parse_structure("R-R; 1⊥2"), 2).branches[0].joints)
    >>> sum(x * y for x, y in zip(a, b))
    Fraction(0, 1)
    """
    drawn = _one_draw(structure, seed)
    if drawn is None:
        return None
    plan, geometry, pitches = drawn
    if not clean:
        return _mechanism(plan, *geometry, pitches, "draw")
    return None if _accidental(plan, geometry, pitches) else \
        _mechanism(plan, *geometry, pitches, "instance")


def clean_draw_shows(structure: Structure, seed: int, test) -> bool:
    """Whether the bare draw :func:`draw_instance` makes of ``structure`` (``seed``) is clean
    and ``test(draw)`` holds: ``draw_instance(structure, seed) is not None and test(it)``,
    with the genericity check (the costly part) made only when the test holds.

    >>> ranked = lambda m: len(m.branches) == 1
    >>> clean_draw_shows(parse_structure("R-R; 1⊥2"), 2, ranked)
    True
    """
    drawn = _one_draw(structure, seed)
    if drawn is None:
        return False
    plan, geometry, pitches = drawn
    if not test(_mechanism(plan, *geometry, pitches, "draw")):
        return False
    return not _accidental(plan, geometry, pitches)


class _Geometry(NamedTuple):
    """One draw: directions of the parallel groups and Pa cranks, line bases, common
    points (their entities and coordinates)."""

    directions: dict    # group root -> integer direction
    cranks: dict        # ("crank", b, j) -> integer direction
    bases: dict         # line root -> integer point on the line
    entities: list      # [(line roots, S joints)] of each common point or S centre
    points: list        # integer coordinates of each entity


def _search(plan, rng, pitches):
    """Draw until an instance has no unstated relation, or only forced ones.

    Returns ``(mechanism, implied relations, problems seen)``; ``mechanism`` is
    None when every draw had a relation that was not stated and not forced.
    Draws use one direction order at a time (:func:`direction_order`, then
    randomised ones); when relations are forced, a few orders are compared
    and the instance with the fewest implied relations is kept.
    """
    problems, best, draws = {}, None, 0
    costs = {}      # id of a draw's relations: (them, their cost), kept so no id is reused

    def cost(found):
        if id(found) not in costs:
            costs[id(found)] = (found, _cost(plan, found))
        return costs[id(found)][1]

    for k in range(_ORDERS):
        order = direction_order(plan, rng if k > 1 else None, named_first=k == 1)
        evidence = []
        while draws < _ATTEMPTS and len(evidence) < _DRAWS_PER_ORDER:
            draws += 1
            directions, cranks, problem = draw_directions(plan, order, rng)
            if problem is not None:
                # the perpendicular relations got stuck in this order: try another
                problems[problem] = problems.get(problem, 0) + 1
                break
            geometry = _Geometry(directions, cranks, *_draw_positions(plan, directions, rng))
            found = _accidental(plan, geometry, pitches)
            if not found:
                return _mechanism(plan, *geometry, pitches, "instance"), {}, problems
            evidence.append((found, geometry))
            implied = set(_implied([f for f, _ in evidence]))
            # any draw so far whose relations are all implied (the others had accidents too)
            clean = [(f, g) for f, g in evidence if implied and set(f) <= implied]
            if clean:
                found, geometry = min(clean, key=lambda fg: cost(fg[0]))
                if best is None or cost(found) < cost(best[1]):
                    best = (geometry, found)
                break
            for _, relation in found.values():
                problems[relation] = problems.get(relation, 0) + 1
        if draws >= _ATTEMPTS or (best is not None and k + 1 >= _ORDERS_WHEN_FORCED
                                  and not cost(best[1])[0]):
            break
    if best is not None:
        return _mechanism(plan, *best[0], pitches, "instance"), best[1], problems
    return None, None, problems


def _draw_pitches(structure, rng):
    """A pitch for every H, no two equal (equal pitches on parallel H lose a translation)."""
    pitches, used = {}, set()
    for b, pattern in enumerate(structure.branches):
        for j, letter in enumerate(pattern.joints):
            if letter == "H":
                pitch = None
                while pitch is None or pitch in used:
                    pitch = Fraction(rng.choice((-1, 1)) * rng.randint(1, 9), rng.randint(1, 4))
                used.add(pitch)
                pitches[(b, j)] = pitch
    return pitches


def _collapsed(plan, found):
    """The relations found, one per relation between parallel groups (or lines): the
    measured relations are between axes, and a relation of two groups holds between
    every axis of one and every axis of the other.  ``{group relation: message}``."""
    out = {}
    for relation in sorted(found, key=repr):
        key = _group_relation(plan, relation)
        if key not in out:
            out[key] = describe(plan, found[relation][1])
    return out


def _group_relation(plan, relation):
    """The relation between parallel groups (or lines) that an axis relation is of."""
    resolved, kind = plan.resolved, relation[0]
    roots = resolved.direction if kind in ("∥", "⊥", "coplanar", "∥named") else resolved.line
    return (kind,) + tuple(sorted({roots.get(k, k) for k in relation[1:]}, key=repr))


def _cost(plan, found):
    """How special an instance with implied relations is: first the named directions
    parallel to something (two names mean two directions: ``[1∥d, 2⊥d2]`` where d2 ∥ d
    would also solve the relations), then the number of relations between groups."""
    return (sum(1 for key in found if key[0] == "∥named"),
            len({_group_relation(plan, relation) for relation in found}))


def _implied_note(plan, mechanism, found):
    """The mechanism's note on implied relations, one per relation between groups.

    Left out as consequences of the others: a right angle of an axis implied
    parallel to one at that right angle (``x ∥ z``, ``z ⊥ y``), and coplanar
    directions all ⊥ one direction.
    """
    if not found:
        return ()
    holds = relations_holding(mechanism)
    parallel = {}
    for relation in found:
        if relation[0] == "∥":
            parallel.setdefault(relation[1], set()).add(relation[2])
            parallel.setdefault(relation[2], set()).add(relation[1])
    perpendicular = {}
    for relation in holds:
        if relation[0] == "⊥":
            perpendicular.setdefault(relation[1], set()).add(relation[2])
            perpendicular.setdefault(relation[2], set()).add(relation[1])

    def explained(relation):
        kind, keys = relation[0], relation[1:]
        if kind == "⊥":
            x, y = keys
            return bool(parallel.get(x, set()) & perpendicular.get(y, set()) or
                        parallel.get(y, set()) & perpendicular.get(x, set()))
        if kind == "coplanar":
            return bool(set.intersection(*(perpendicular.get(k, set()) for k in keys)))
        return False

    shown = {r: v for r, v in found.items() if not explained(r)} or found
    return ("relations implied by the structure, true in every instance: " +
            "; ".join(_collapsed(plan, shown).values()),)


def _implied(evidence):
    """Direction relations found in every one of enough independent draws: forced ones.

    A relation among directions that the stated ones do not force holds at a
    random draw with small probability, so one that holds in every one of
    :data:`_EVIDENCE` draws is taken as implied (the random-evaluation test
    of a polynomial identity).  Relations involving positions are never
    taken as implied: drawing directions before positions can itself force
    them.
    """
    if len(evidence) < _EVIDENCE:
        return ()
    candidates = set().union(*evidence)
    return tuple(sorted((r for r in candidates
                         if (r[0] in DIRECTION_KINDS or r[0] in ("∥named", "offset coplanar"))
                         and all(implies(found, r) for found in evidence)), key=repr))
