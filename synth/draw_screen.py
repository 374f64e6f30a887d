"""One exact draw that rules out an assembly with too little motion, before it is built.

Building an assembly's generic instance (:func:`gapoc.generic_builder.build_mechanism`:
redraws until no relation is unstated, each leg's numbers confirmed) costs many
times one bare draw of its geometry (:func:`gapoc.generic_builder.draw_instance`:
one draw, kept only when it is clean, with no relation of the vocabulary beyond
the stated ones).  Most mixed assemblies the intersection rules leave are rigid
or too little mobile, and one clean draw shows it, exactly:

* a clean draw is generic for the vocabulary: each of its ranks (a leg's twists,
  the loops' closure) is at most a generic instance's.  A draw that only
  satisfies the stated relations is not enough: they can have two components,
  and a draw on the other one can move less (``3-{-Pa⊥R-R-P-; 4∥2}[2∥d2, 1⊥d,
  2@o]`` with d ∥ d2 frees the pivots d × d2 fixes: DOF 2 against the generic 3);
* with each leg's twist rank at its generic value ``dim V_i`` (checked), the
  platform's motion has ``dim ∩ V_i = Σ dim V_i − rank(closure)`` and the DOF
  is ``Σ f_i − rank(closure)``: both can only be higher than generic.

So when the draw's legs keep their ranks and its DOF or platform dimension is
below the target's dimension, no generic instance reaches it and the
assembly is refused; any other draw (not clean, a leg's rank lower, no draw)
refuses nothing.  Ranks are exact (integer elimination on the draw's integer twists).
The mixed and the symmetric search use it after their intersection rules; their
check mode (``prune=False``, ``--check-rules``) builds every option without it.

Examples
--------
>>> from gapoc.notation import parse_structure
>>> rigid = parse_structure("3-{-R-R-R-}")              # 3 × 3 freedoms, three loops of 6
>>> mobility_short_of(rigid, 1, [3, 3, 3], 3)
True
>>> planar = parse_structure("3-{-R∥R∥R-}[1∥d]")        # 2T1R: the target is reached
>>> mobility_short_of(planar, 1, [3, 3, 3], 3)
False
"""

from __future__ import annotations

from gapoc.exact import integer_rank
from gapoc.generic_builder import clean_draw_shows, draw_instance
from gapoc.mechanism import branch_pairs, integer_twist

__all__ = ["DRAW_SALT", "draw_ranks", "mobility_short_of", "option_screen"]

#: the seed salt of the bare draw that screens an option (apart from the instances' salts)
DRAW_SALT = 1009
_ORIGIN = (0, 0, 0)


def draw_ranks(mechanism) -> tuple[list[int], int, int]:
    """``(rank of each leg's twists, rank of the loop closure, number of freedoms)``.

    The closure's rows are the freedoms: leg 1's twist in every one of the
    ``n − 1`` blocks, leg i's (i > 1) negated in block ``i − 1``; its null
    space is the mechanism's first-order motion.  Ranks do not depend on the
    point the twists are measured at (the origin here).

    >>> from gapoc.notation import parse_structure
    >>> draw_ranks(draw_instance(parse_structure("2-{-P-P-}"), seed=1))
    ([2, 2], 3, 4)
    """
    legs = [[integer_twist(p, _ORIGIN) for p in branch_pairs(b)]
            for b in mechanism.branches]
    blocks = len(legs) - 1
    rows = [t * blocks for t in legs[0]]
    for i, leg in enumerate(legs[1:]):
        rows += [[0] * (6 * i) + [-x for x in t] + [0] * (6 * (blocks - i - 1)) for t in leg]
    return [integer_rank(leg) for leg in legs], integer_rank(rows) if blocks else 0, len(rows)


def mobility_short_of(structure, seed: int, leg_dims, dimension: int) -> bool:
    """Whether no generic instance of ``structure`` reaches DOF and platform dimension
    ``dimension``.

    ``leg_dims``: each leg's generic twist rank (its POC dim).  True only when
    one draw (``seed``) proves it; False when it does not (a draw that
    cannot be made or whose legs lose rank proves nothing).  The draw's
    cleanness is checked only when its ranks would refuse
    (:func:`~gapoc.generic_builder.clean_draw_shows`).
    """
    def short(mechanism):
        ranks, closure, freedoms = draw_ranks(mechanism)
        return ranks == list(leg_dims) and (freedoms - closure < dimension
                                            or sum(ranks) - closure < dimension)

    return clean_draw_shows(structure, seed, short)


def option_screen(structure_of, seed_of, leg_dims, dimension: int, before=None, counts=None):
    """A test of assembly options for the searches: False for an option ``before``
    refuses (when given) or whose bare draw shows too little motion.

    ``structure_of(option)`` and ``seed_of(option)`` give the draw's structure and
    seed; ``counts["options_drawn_out"]`` (when given) counts the options the draw
    refuses.

    >>> from gapoc.notation import parse_structure
    >>> counts = {"options_drawn_out": 0}
    >>> test = option_screen(parse_structure, lambda option: 1, [3, 3, 3], 3, counts=counts)
    >>> test("3-{-R-R-R-}"), test("3-{-R∥R∥R-}[1∥d]"), counts
    (False, True, {'options_drawn_out': 1})
    """
    def allows(option):
        if before is not None and not before(option):
            return False
        short = mobility_short_of(structure_of(option), seed_of(option), leg_dims, dimension)
        if counts is not None:
            counts["options_drawn_out"] += short
        return not short

    return allows
