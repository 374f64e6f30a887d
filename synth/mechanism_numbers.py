"""The POC numbers and DOF of a built mechanism at its own pose: exactly, and screened in floats.

The assembly stage builds generic instances and asks these numbers of each
(:mod:`gapoc.synth.search`): the float screen first, the exact numbers to
decide.

>>> from gapoc.synth.assembly import AssemblyChoice, build_parallel_mechanism
>>> from gapoc.synth.patterns import parse_key
>>> rpp = parse_key("R.P.P|0.0.1|||")
>>> option = AssemblyChoice(((0, "parallel"), (1, "general")), ((0, "general"),))
>>> mechanism = build_parallel_mechanism(rpp, 3, option, seed=1)
>>> exact = mechanism_numbers(mechanism)
>>> exact["translations"], exact["rotations"], exact["dof"], exact["xi"]
(1, 0, 1, [4, 4])
>>> screen = float_screen_numbers(mechanism)
>>> (screen["dim"], screen["dof"]) == (exact["dim"], exact["dof"])
True
"""

from __future__ import annotations

import numpy as np

from gapoc.floating import FloatSubspace, null_space_rows
from gapoc.mechanism import Mechanism, branch_pairs, integer_twist, twist
from gapoc.rules.dof import dof_from_loops, loops_and_platform
from gapoc.subspace import Subspace

from .branches import generic_reference_point

__all__ = ["mechanism_numbers", "float_screen_numbers"]


def mechanism_numbers(mechanism: Mechanism, span=Subspace.span) -> dict:
    """POC numbers and DOF of a mechanism at its own pose (generic o′).

    Exact by default (any subspace type with ``span`` works); assemblies are
    screened first with :func:`float_screen_numbers` and every acceptance is
    confirmed here, exactly (the tests compare the two).
    """
    o = generic_reference_point(mechanism.branches)
    # on ints where the geometry is whole (a positive multiple of each twist: the same spans)
    twists = integer_twist if span == Subspace.span else twist
    spaces = [span([twists(p, o) for p in branch_pairs(b)], 6) for b in mechanism.branches]
    xi, platform = loops_and_platform(spaces)
    rotations = platform.project((0, 1, 2)).dim
    mobility = dof_from_loops([b.freedom for b in mechanism.branches], xi)
    return {"dim": platform.dim, "rotations": rotations,
            "translations": platform.dim - rotations, "dof": mobility, "xi": xi}


def float_screen_numbers(mechanism: Mechanism) -> dict:
    """The same numbers as :func:`mechanism_numbers`, fast, in floats.

    One loop-closure matrix: its null space is the mechanism's motion (its
    size is the DOF) and branch 1's twists map it onto the platform's
    motion.  Ranks use :data:`gapoc.floating.RANK_TOLERANCE` on unit twists
    (moments scaled by the mechanism's size, then every twist to length 1:
    the exact builder's directions can be integers of 14 digits beside ones
    of 2, and a relative tolerance would take the short twists for zero).
    """
    o = generic_reference_point(mechanism.branches)
    size = float(max([1] + [abs(x - y) for b in mechanism.branches for j in b.joints
                            for v in (j.point, j.crank) if v is not None
                            for x, y in zip(v, o)]))
    blocks = []
    for branch in mechanism.branches:
        rows = np.array([[float(x) for x in twist(p, o)] for p in branch_pairs(branch)])
        rows[:, 3:] /= size
        rows /= np.linalg.norm(rows, axis=1)[:, None]   # directions of any length: unit twists
        blocks.append(rows.T)
    widths = [blk.shape[1] for blk in blocks]
    closure = np.zeros((6 * (len(blocks) - 1), sum(widths)))
    for i, blk in enumerate(blocks[1:], start=1):
        closure[6 * (i - 1):6 * i, :widths[0]] = blocks[0]
        start = sum(widths[:i])
        closure[6 * (i - 1):6 * i, start:start + widths[i]] = -blk
    motion = null_space_rows(closure)
    platform = FloatSubspace.span((blocks[0] @ motion[:, :widths[0]].T).T, 6) \
        if motion.size else FloatSubspace.zero(6)
    dim, rotations = platform.dim, platform.project((0, 1, 2)).dim
    return {"dim": dim, "rotations": rotations, "translations": dim - rotations,
            "dof": motion.shape[0], "xi": None}
