"""Yang's general DOF formula, loop by loop.

``F = Σ f_i − Σ_j ξ_Lj`` with ``ξ_Lj = dim((∩_{i≤j} M_bi) ∪ M_b(j+1))``, one
term per independent loop; the over-constraint degree is ``Σ_j (6 − ξ_Lj)``
and ``F − dim M_Pa`` counts the idle motions inside branches.

Examples
--------
>>> from gapoc.subspace import Subspace
>>> e = lambda i: tuple(int(i == k) for k in range(6))
>>> translations = [e(3), e(4), e(5)]
>>> delta_legs = [Subspace.span(translations + [(1, 0, 0, 0, 1, 2)]),
...               Subspace.span(translations + [(0, 1, 0, 3, 0, 1)]),
...               Subspace.span(translations + [(1, 1, 0, 0, 0, 5)])]
>>> loop_dimensions(delta_legs)
[5, 4]
>>> dof([4, 4, 4], delta_legs), over_constraints([5, 4])
(3, 3)
"""

from __future__ import annotations

from functools import reduce

__all__ = ["loop_dimensions", "loops_and_platform", "dof", "dof_from_loops", "over_constraints",
           "platform_space", "idle_motions"]


def loop_dimensions(spaces) -> list[int]:
    """ξ_Lj for the branches in the order given (empty for a serial chain)."""
    return loops_and_platform(spaces)[0]


def loops_and_platform(spaces):
    """``(loop_dimensions(spaces), platform_space(spaces))`` from one pass: the meets
    that give each ξ are the ones whose last is the platform's space.

    >>> from gapoc.subspace import Subspace
    >>> xi, platform = loops_and_platform([Subspace.span([(1, 0, 0), (0, 1, 0)]),
    ...                                    Subspace.span([(0, 1, 0), (0, 0, 1)])])
    >>> xi, platform.dim
    ([3], 1)
    """
    spaces = list(spaces)
    xi = []
    common = spaces[0] if spaces else None
    for space in spaces[1:]:
        xi.append(common.join(space).dim)
        common = common.meet(space)
    return xi, common


def platform_space(spaces):
    """The intersection of the branch motion spaces (the POC of the platform)."""
    return reduce(lambda a, b: a.meet(b), spaces)


def dof(freedoms, spaces) -> int:
    """Yang's DOF: ``Σ f − Σ ξ``."""
    return dof_from_loops(freedoms, loop_dimensions(spaces))


def dof_from_loops(freedoms, xi) -> int:
    """Yang's DOF from the branch freedoms and the loop dimensions already found.

    >>> dof_from_loops([4, 4, 4], [5, 4])
    3
    """
    return sum(freedoms) - sum(xi)


def over_constraints(xi) -> int:
    """``Σ (6 − ξ_Lj)``."""
    return sum(6 - x for x in xi)


def idle_motions(mobility: int, platform_dim: int) -> int:
    """``F − dim M_Pa``: motions inside branches that do not move the platform."""
    return mobility - platform_dim
