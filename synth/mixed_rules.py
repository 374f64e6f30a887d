"""Yang's intersection rules on mixed legs: which assemblies cannot give the target.

The platform's motion is the intersection of the legs' motion subspaces
``V_i`` of G^6 (SPEC §1).  Two of its numbers are bounded by subspaces of
R³ that depend only on the legs' directions (YANG.md, intersection rules):

* rotations: the platform's rotations lie in ``∩ R_i``, ``R_i`` the span of
  leg i's rotation directions (the rotation part of ``V_i``);
* translations: the platform's independent translations are exactly
  ``∩ T_i``, ``T_i = V_i ∩ {pure translations}`` (leg i's independent
  translations).

So a choice of assembly conditions cannot give ``aTbR`` when
``dim ∩ R_i < b`` or ``dim ∩ T_i < a``; the dimension bound
(``Σ dim V_i − 6 (n − 1) ≤ a + b``) is applied to the class multisets in
:func:`gapoc.synth.mixed.mixed_leg_sets`.

``R_i`` and ``T_i`` are drawn symbolically, with no instance: each class of
parallel axes gets an exact integer direction that honours the leg's right
angles and its conditions against the one common direction d (∥ d is d,
⊥ d a vector of the plane ⊥ d), and ``T_i`` is the span of one generic
vector of each of the named subspaces Yang's union rules give the leg's
translations (:mod:`gapoc.rules.translation_atoms`: a line ∥ a class, the
plane ⊥ a class, …).  Intersections of subspaces drawn at random are
never smaller than the generic ones (a special draw can only make them
larger), so a draw can keep a hopeless choice but never drop a good one.
A leg whose draw does not reproduce its exact numbers (the rules are unsure
of it, or the draw failed) bounds nothing (``R³``).  The check mode
(``prune=False`` of :func:`gapoc.synth.mixed_search.evaluate_mixed`, the tests)
runs every option and confirms that the dropped ones all fail.

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> from gapoc.synth.mixed import MixedAssembly
>>> legs = [parse_key("R.R.R.P|0.0.0.1|||"), parse_key("P.R.R.R|0.1.1.1|||")] * 2
>>> numbers = [(4, 1, 3, 3)] * 4
>>> screen = IntersectionScreen(legs, numbers, 3, 1, seed=1)
>>> screen.allows(MixedAssembly.uniform(legs, "parallel")), screen.allows(MixedAssembly())
(True, False)
"""

from __future__ import annotations

import random
from typing import NamedTuple

from gapoc.exact import cross, primitive
from gapoc.subspace import Subspace

__all__ = ["LegSpaces", "draw_directions", "leg_spaces", "IntersectionScreen"]

_WHOLE = Subspace.whole(3)
_REDRAWS = 3


class LegSpaces(NamedTuple):
    """A leg's rotation directions ``R`` and independent translations ``T`` (in R³)."""

    rotations: Subspace
    translations: Subspace


def _random_in(space: Subspace, rng: random.Random):
    """A random nonzero integer vector of ``space`` (None when it is zero): the primitive
    vector along a combination of its reduced basis with weights in [-20, 20].

    The basis is taken scaled by one integer (:meth:`~gapoc.subspace.Subspace.integer_basis`,
    the same direction for every weights), the weights by ``rng.choice`` of the range (what
    ``rng.randint(-20, 20)`` draws).
    """
    if space.dim == 0:
        return None
    basis, weights_range = space.integer_basis(), range(-20, 21)
    while True:
        weights = [rng.choice(weights_range) for _ in basis]
        vector = tuple(sum(w * b[k] for w, b in zip(weights, basis)) for k in range(3))
        if any(vector):
            return primitive(vector)


def _orthogonal(vectors) -> Subspace:
    vectors = [v for v in vectors if v is not None]
    return Subspace.span(vectors, 3).complement() if vectors else _WHOLE


def draw_directions(pattern, choice, d, rng: random.Random) -> dict | None:
    """Exact directions of the pattern's classes under ``choice`` (an AssemblyChoice).

    A class ∥ d is d; every other class is drawn in the plane (or line) ⊥
    the classes it is declared ⊥ that have been drawn, and ⊥ d when its
    condition says so.  None when a draw leaves no direction.  ``d`` is one
    vector, or a dict giving each conditioned class its own (a symmetric
    assembly's direction per class, :mod:`gapoc.synth.assembly_rules`).

    >>> from gapoc.synth.patterns import parse_key
    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> rrp = parse_key("R.R.P|0.0.1|0-1||")                  # R∥R⊥P
    >>> dirs = draw_directions(rrp, AssemblyChoice(((0, "parallel"),), ()), (1, 2, 3),
    ...                        random.Random(1))
    >>> dirs[0], sum(a * b for a, b in zip(dirs[1], (1, 2, 3)))
    ((1, 2, 3), 0)
    """
    conditions = dict(choice.directions)
    classes = sorted(set(pattern.classes))
    order = [c for c in classes if conditions.get(c) == "parallel"] + \
        [c for c in classes if conditions.get(c) != "parallel"]
    out = {}
    for c in order:
        stated = conditions.get(c) in ("parallel", "normal")
        target = tuple(d[c] if isinstance(d, dict) else d) if stated else None
        if conditions.get(c) == "parallel":
            out[c] = target
            continue
        against = [out[x] for x in out if tuple(sorted((c, x))) in pattern.perpendicular]
        if conditions.get(c) == "normal":
            against.append(target)
        vector = _random_in(_orthogonal(against), rng)
        if vector is None:
            return None
        out[c] = vector
    for x, y in pattern.perpendicular:            # a ∥ d class drawn before its partner
        if sum(a * b for a, b in zip(out[x], out[y])) != 0:
            return None
    return out


def _atom_vector(pattern, atom, directions, rng):
    kind = atom[0]
    if kind == "line":
        return directions[atom[1]]
    if kind == "space":
        return _random_in(_WHOLE, rng)
    ref = atom[1]
    if isinstance(ref, int):
        normal = directions[ref]
    elif ref[0] == "common":                       # the common direction of two U planes
        planes = [cross(*(directions[pattern.classes[i]] for i in pattern.concurrent[g][:2]))
                  for g in ref[1:]]
        normal = cross(*planes)
        normal = normal if any(normal) else None
    else:                                          # the line of two centres: generic
        normal = _random_in(_WHOLE, rng)
    return _random_in(_orthogonal([normal]), rng)


def _atoms(pattern):
    from gapoc.rules.translation_atoms import TRANSLATION_RULES

    return [a for _, rule in TRANSLATION_RULES for found, _ in rule(pattern) for a in found]


def leg_spaces(pattern, choice, d, rng: random.Random, numbers) -> LegSpaces:
    """``R`` and ``T`` of one leg under ``choice``; ``R³`` for a space the draw cannot
    reproduce with the leg's exact ``numbers`` (dim, rotations, translations, span).

    >>> from gapoc.synth.patterns import parse_key
    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> rrr = parse_key("R.R.R|0.0.0|||")
    >>> spaces = leg_spaces(rrr, AssemblyChoice(((0, "parallel"),), ()), (0, 0, 1),
    ...                     random.Random(2), (3, 1, 2, 2))
    >>> spaces.rotations.basis, spaces.translations.contains((1, 0, 0))
    (((Fraction(0, 1), Fraction(0, 1), Fraction(1, 1)),), True)
    """
    rotations = translations = _WHOLE
    if "H" in pattern.kinds:
        return LegSpaces(rotations, translations)
    atoms = _atoms(pattern)
    rotational = {c for k, c in zip(pattern.kinds, pattern.classes) if k == "R"}
    for _ in range(_REDRAWS):
        directions = draw_directions(pattern, choice, d, rng)
        if directions is None:
            continue
        r = Subspace.span([directions[c] for c in sorted(rotational)], 3)
        vectors = [_atom_vector(pattern, a, directions, rng) for a in atoms]
        t = Subspace.span([v for v in vectors if v is not None], 3)
        if rotations is _WHOLE and r.dim == numbers[1]:
            rotations = r
        if translations is _WHOLE and t.dim == numbers[2] and None not in vectors:
            translations = t
        if rotations is not _WHOLE and translations is not _WHOLE:
            break
    return LegSpaces(rotations, translations)


class IntersectionScreen:
    """Drops, leg by leg, the assembly choices whose ``∩ R_i`` or ``∩ T_i`` is too small.

    ``patterns`` and their exact ``numbers`` are the legs in order; ``a``,
    ``b`` the target; ``seed`` fixes d and every draw.  Used by
    :func:`gapoc.synth.mixed.mixed_assembly_options` through :meth:`start`
    and :meth:`extend` (the state is ``(∩ R, ∩ T)`` of the legs so far).
    """

    def __init__(self, patterns, numbers, a: int, b: int, seed: int):
        self.patterns, self.numbers = list(patterns), list(numbers)
        self.a, self.b, self.seed = a, b, seed
        rng = random.Random(seed)
        self.d = tuple(rng.randint(-20, 20) or 1 for _ in range(3))
        self._spaces = {}

    def spaces(self, index: int, choice) -> LegSpaces:
        """``R`` and ``T`` of leg ``index`` under ``choice`` (drawn once, kept)."""
        key = (index, choice)
        if key not in self._spaces:
            rng = random.Random(f"{self.seed}|{index}|{choice!r}")
            self._spaces[key] = leg_spaces(self.patterns[index], choice, self.d, rng,
                                           self.numbers[index])
        return self._spaces[key]

    def start(self):
        return (_WHOLE, _WHOLE)

    def extend(self, state, index: int, choice):
        """The state with leg ``index`` under ``choice`` added, or None if it cannot work."""
        spaces = self.spaces(index, choice)
        rotations = state[0].meet(spaces.rotations)
        translations = state[1].meet(spaces.translations)
        if rotations.dim < self.b or translations.dim < self.a:
            return None
        return (rotations, translations)

    def allows(self, assembly) -> bool:
        """Whether a whole :class:`~gapoc.synth.mixed.MixedAssembly` passes."""
        state = self.start()
        for index in range(len(self.patterns)):
            state = self.extend(state, index, assembly.leg(index))
            if state is None:
                return False
        return True
