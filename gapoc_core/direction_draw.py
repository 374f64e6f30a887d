"""The directions of a generic instance: parallel groups and Pa cranks, drawn exactly.

Every direction is a small primitive integer vector, drawn at random in the
orthogonal complement of the directions it must be ⊥ to and drawn again (up
to :data:`LOCAL_TRIES` times) while it has an accidental relation with the
ones drawn before it: parallel, ⊥ or coplanar where nothing stated says so.
:mod:`gapoc.generic_builder` draws the points and checks the whole instance.

Examples
--------
>>> import random
>>> normal_basis([(0, 0, 2)])
((0, 1, 0), (1, 0, 0))
>>> v = random_vector(normal_basis([(0, 0, 1)]), random.Random(1), 5)
>>> v[2], v == primitive(v)
(0, True)
"""

from __future__ import annotations

from itertools import combinations

from .exact import integer_line, primitive
from .structure import JOINT_AXES

__all__ = ["Drawn", "cross", "direction_order", "draw_directions", "normal_basis", "random_vector"]

#: draws of one direction before keeping one that has an accidental relation
LOCAL_TRIES = 12
#: the largest absolute coefficient of a drawn direction in its basis
DIRECTION_BOUND = 5


def random_vector(basis, rng, bound):
    """A non-zero random integer combination of ``basis`` (independent integer
    vectors), primitive."""
    return _combination(_nonzero_coefficients(len(basis), rng, bound), basis)


def _combination(coefficients, basis):
    """The primitive integer vector ``Σ cᵢ bᵢ`` (not zero: some cᵢ is not, the bᵢ independent):
    :func:`~gapoc.exact.primitive` of the sum, on integers (:func:`~gapoc.exact.integer_line`).

    >>> _combination([2, -1], [(1, 0, 3), (0, 2, 0)])
    (1, -1, 3)
    """
    x = y = z = 0
    for c, (b0, b1, b2) in zip(coefficients, basis):
        x, y, z = x + c * b0, y + c * b1, z + c * b2
    return integer_line((x, y, z))


def _nonzero_coefficients(count, rng, bound):
    """``count`` random integers in ``[-bound, bound]``, drawn again until one is not 0
    (then their combination of independent vectors is not the zero vector).

    ``rng.choice`` of the range draws what ``rng.randint(-bound, bound)`` draws (both
    take one ``_randbelow(2 bound + 1)``), in a third less time.
    """
    values, choice = range(-bound, bound + 1), rng.choice
    while True:
        coefficients = [choice(values) for _ in range(count)]
        if any(coefficients):
            return coefficients



def normal_basis(rows):
    """An integer basis of the directions ⊥ every row (integer vectors): exact, no division.

    >>> normal_basis([(0, 0, 2)])
    ((0, 1, 0), (1, 0, 0))
    >>> normal_basis([(1, 0, 0), (0, 1, 0), (0, 0, 1)])
    ()
    """
    independent = []
    for r in rows:
        if not any(r):
            continue
        if not independent or (len(independent) == 1 and any(cross(independent[0], r))):
            independent.append(r)
        elif len(independent) == 2 and _det(independent[0], independent[1], r):
            return ()
    if not independent:
        return _IDENTITY
    if len(independent) == 2:
        return (integer_line(cross(*independent)),)
    normals = [cross(independent[0], e) for e in _IDENTITY]
    normals = [integer_line(n) for n in normals if any(n)]
    second = next(n for n in normals[1:] if any(cross(normals[0], n)))
    return (normals[0], second)


_IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


# integer vector helpers: every drawn direction and point is integral
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _det(a, b, c):
    return _dot(a, cross(b, c))


def _direction_entities(plan):
    """Direction-bearing entities to verify: real groups and Pa cranks, with their ⊥ sets."""
    resolved = plan.resolved
    neighbours = {r: set() for r in resolved.groups}
    for pair in resolved.perpendicular:
        a, b = tuple(pair)
        neighbours[a].add(b)
        neighbours[b].add(a)
    cranks = []
    for b, pattern in enumerate(plan.structure.branches):
        axis = 0
        for j, letter in enumerate(pattern.joints):
            axis += JOINT_AXES[letter]
            if letter == "Pa":
                key = ("crank", b, j)
                pivot = resolved.direction[("a", b, axis)]
                neighbours[key] = {pivot}
                cranks.append((key, pivot))
    return neighbours, cranks


class Drawn:
    """The directions drawn so far, with what :func:`_fits` asks of them kept.

    ``vectors`` maps every drawn key to its vector; the ones not virtual are
    also kept in draw order with, for every pair of them, the normal of their
    plane (a cross product, made once when the second is drawn) and the ⊥
    neighbours the pair shares: a new direction is tested against each pair
    with one dot product.

    >>> drawn = Drawn.of({"a": (1, 0, 0), "b": (0, 1, 0)}, {"a": set(), "b": set(), "c": set()})
    >>> drawn.pairs
    [((0, 0, 1), set())]
    """

    def __init__(self, neighbours, virtual=()):
        self.neighbours, self.virtual = neighbours, virtual
        self.vectors = {}
        self.solid = []         # (key, vector) of the directions not virtual, in draw order
        self.pairs = []         # (normal of the pair's plane, ⊥ neighbours both have)

    @classmethod
    def of(cls, vectors, neighbours, virtual=()):
        """The state after drawing ``vectors`` (a dict, in its order)."""
        drawn = cls(neighbours, virtual)
        for key, vector in vectors.items():
            drawn.add(key, vector)
        return drawn

    def add(self, key, vector):
        self.vectors[key] = vector
        if key in self.virtual:
            return
        mine = self.neighbours[key]
        self.pairs.extend((cross(v, vector), self.neighbours[k] & mine) for k, v in self.solid)
        self.solid.append((key, vector))


def _fits(key, vector, drawn):
    """Does ``vector`` for ``key`` have no accidental relation with the directions
    ``drawn`` (a :class:`Drawn` without ``key``): parallel to one, ⊥ one that is not its
    stated neighbour, coplanar with two that share no ⊥ neighbour with it?"""
    if key in drawn.virtual:
        return True
    neighbours = drawn.neighbours
    mine = neighbours[key]
    x, y, z = vector
    for k, (a, b, c) in drawn.solid:
        if y * c == z * b and z * a == x * c and x * b == y * a:
            return False
        if x * a + y * b + z * c == 0 and k not in mine and key not in neighbours[k]:
            return False
    for (a, b, c), shared in drawn.pairs:
        if x * a + y * b + z * c == 0 and not (mine & shared):
            return False
    return True


def _doomed(key, basis, drawn):
    """Does every non-zero vector of ``basis``'s span fail :func:`_fits`?

    True when one of the relations :func:`_fits` refuses holds on the whole span
    (the relations drawn so far force it): parallel to a drawn direction (a
    one-vector span along it), ⊥ one, or coplanar with two.

    >>> _doomed("c", ((0, 0, 1),), Drawn.of({"a": (1, 0, 0)}, {"a": set(), "c": set()}))
    True
    >>> _doomed("c", ((0, 1, 0), (0, 0, 1)), Drawn.of({"a": (1, 1, 0)}, {"a": set(), "c": set()}))
    False
    """
    if key in drawn.virtual:
        return False
    neighbours = drawn.neighbours
    mine = neighbours[key]
    for k, v in drawn.solid:
        if len(basis) == 1 and not any(cross(basis[0], v)):
            return True
        if k not in mine and key not in neighbours[k] and all(_dot(b, v) == 0 for b in basis):
            return True
    for normal, shared in drawn.pairs:
        if not (mine & shared) and all(_dot(b, normal) == 0 for b in basis):
            return True
    return False


def _fitting_vector(key, basis, drawn, rng):
    """A random vector of ``basis``'s span that :func:`_fits` ``drawn`` (a :class:`Drawn`),
    in at most :data:`LOCAL_TRIES` draws (else the last one drawn).

    When the first draw fails and every vector of the span would
    (:func:`_doomed`), the other draws are only taken from ``rng``, not
    tested: the same stream and the same vector as testing each.
    """
    candidate = random_vector(basis, rng, DIRECTION_BOUND)
    if _fits(key, candidate, drawn):
        return candidate
    if _doomed(key, basis, drawn):
        for _ in range(LOCAL_TRIES - 1):
            coefficients = _nonzero_coefficients(len(basis), rng, DIRECTION_BOUND)
        return _combination(coefficients, basis)
    for _ in range(LOCAL_TRIES - 1):
        candidate = random_vector(basis, rng, DIRECTION_BOUND)
        if _fits(key, candidate, drawn):
            break
    return candidate


def direction_order(plan, rng=None, named_first=False):
    """The order to draw parallel groups in: maximum-cardinality search.

    Next is the group with the most ⊥ neighbours drawn already; among those,
    groups of axes before named directions (a named direction is only a
    carrier of conditions, best fitted to the axes), then the most ⊥
    neighbours in all, then the least key.  With ``rng`` every tie after the
    first rule is broken at random instead.  Drawing a group right after
    what it must be ⊥ to keeps the instance as general as the relations
    allow: in ``3-{-R⊥P-S-}[1⊥d]`` d comes second and the other R axes stay
    free in its normal plane.  ``named_first`` draws the named directions
    first, then the groups with the most ⊥ neighbours: in
    ``3-{-Pa⊥P∥U-}[1∥d, 2⊥d2]`` every P is ⊥ d and ⊥ d2, and drawing the P's
    before d2 would leave d2 no choice but d.
    """
    neighbours, _ = _direction_entities(plan)
    roots = sorted(plan.resolved.groups)
    rank = {r: i for i, r in enumerate(roots)}
    if rng is not None:
        tie = {r: rng.random() for r in roots}

        def priority(r):
            return (drawn[r], tie[r])
    else:
        def priority(r):
            if named_first:     # named directions, then the groups with most ⊥ neighbours
                return (r in plan.virtual, len(neighbours[r]), -rank[r])
            return (drawn[r], r not in plan.virtual, len(neighbours[r]), -rank[r])
    drawn = {r: 0 for r in roots}
    order, remaining = [], set(roots)
    while remaining:
        pick = max(remaining, key=priority)
        remaining.discard(pick)
        order.append(pick)
        for n in neighbours[pick]:
            if n in drawn:
                drawn[n] += 1
    return tuple(order)


def draw_directions(plan, order, rng):
    neighbours, cranks = _direction_entities(plan)
    drawn = Drawn(neighbours, plan.virtual)
    for root in order:
        rows = [drawn.vectors[n] for n in neighbours[root] if n in drawn.vectors]
        basis = normal_basis(rows)
        if not basis:
            return None, None, ("the perpendicular relations cannot all hold in space "
                                f"(nothing is left for {plan.name(root)})")
        drawn.add(root, _fitting_vector(root, basis, drawn, rng))
    directions = dict(drawn.vectors)
    crank_vectors = {}
    for key, pivot in cranks:
        basis = normal_basis([directions[pivot]])
        crank_vectors[key] = _fitting_vector(key, basis, drawn, rng)
        drawn.add(key, crank_vectors[key])
    return directions, crank_vectors, None
