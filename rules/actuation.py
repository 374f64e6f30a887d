"""The actuation criterion: F actuated pairs are valid when locking them leaves F = 0.

Pairs are addressed as ``(branch, index)`` into per-branch lists of joint
twists.  Locking a pair removes its twist from its branch; the DOF of what
remains is Yang's formula again.  Valid actuations are the bases of a
linear matroid (the projection of the mechanism's motion onto the locked
coordinates must be injective), so the greedy choice in a fixed order finds
the first valid set in that order.

Examples
--------
>>> from gapoc.subspace import Subspace
>>> planar_2r = [[(0, 0, 1, 0, 0, 0), (0, 0, 1, 0, -1, 0)]]
>>> choose_actuation(planar_2r, Subspace.span)
((0, 0), (0, 1))
>>> check_actuation(planar_2r, Subspace.span, [(0, 0)])
(False, 'locking 1 pair(s) leaves F = 1, not 0')
"""

from __future__ import annotations

from .dof import dof_from_loops

__all__ = ["locked_dof", "choose_actuation", "check_actuation", "base_first_order"]


def locked_dof(branch_twists, span, locked=(), memo=None) -> int:
    """Yang's DOF of the mechanism with the ``locked`` pairs held still.

    ``memo`` (a dict kept by the caller across calls on the same twists)
    keeps each branch's span with its locked pairs and each loop's join and
    meet, so that locking one more pair recomputes only what it changes: the
    same spans and the same order of joins and meets, hence the same numbers.
    """
    memo = {} if memo is None else memo
    locked = set(locked)
    spaces, freedoms = [], []
    for b, twists in enumerate(branch_twists):
        here = tuple(k for k in range(len(twists)) if (b, k) in locked)
        if (b, here) not in memo:
            memo[b, here] = span([t for k, t in enumerate(twists) if k not in here], 6)
        spaces.append(memo[b, here])
        freedoms.append(len(twists) - len(here))
    return dof_from_loops(freedoms, _loop_dimensions(spaces, memo))


def _loop_dimensions(spaces, memo):
    """:func:`gapoc.rules.dof.loop_dimensions`, each prefix of spaces met once per memo."""
    xi, common, prefix = [], spaces[0] if spaces else None, (id(spaces[0]),) if spaces else ()
    for space in spaces[1:]:
        prefix += (id(space),)
        if prefix not in memo:      # the spaces live in the memo: their ids stay theirs
            memo[prefix] = (common.join(space).dim, common.meet(space))
        dimension, common = memo[prefix]
        xi.append(dimension)
    return xi


def base_first_order(branch_twists):
    """Every pair, nearest the base first, branch by branch at equal depth."""
    pairs = [(k, b) for b, twists in enumerate(branch_twists) for k in range(len(twists))]
    return tuple((b, k) for k, b in sorted(pairs))


def choose_actuation(branch_twists, span, candidates=None):
    """The first valid set of actuated pairs in ``candidates`` order (base first).

    Returns a tuple of ``(branch, index)``; empty when the mechanism is rigid.
    """
    if candidates is None:
        candidates = base_first_order(branch_twists)
    locked: list = []
    memo: dict = {}
    remaining = locked_dof(branch_twists, span, locked, memo)
    for candidate in candidates:
        if remaining == 0:
            break
        after = locked_dof(branch_twists, span, locked + [candidate], memo)
        if after < remaining:
            locked.append(candidate)
            remaining = after
    return tuple(sorted(locked, key=lambda p: (p[1], p[0]))) if remaining == 0 else None


def check_actuation(branch_twists, span, actuated):
    """``(valid, reason)`` for a given set of actuated pairs."""
    actuated = list(actuated)
    memo: dict = {}
    mobility = locked_dof(branch_twists, span, (), memo)
    if len(set(actuated)) != len(actuated):
        return False, "a pair is listed twice"
    left = locked_dof(branch_twists, span, actuated, memo)
    if left != 0:
        return False, f"locking {len(actuated)} pair(s) leaves F = {left}, not 0"
    if len(actuated) != mobility:
        return False, f"{len(actuated)} actuated pair(s) for F = {mobility}: " \
                      f"some actuators fight each other"
    return True, "locking them leaves F = 0"
