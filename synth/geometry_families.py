"""Twins and special cases judged on the geometry of the verified instances.

The normal form (:mod:`gapoc.synth.normal_form`) compares rows on what
their labels state.  An assembly can force relations its labels do not
state: in ``3-{-R-R-R⊥P-; 4⊥1, 4⊥2}[1∥d, 3∥d2, 2@o]`` the target forces
d2 ∥ d, so every leg has R3 ∥ R1 and the row is a special case of
``3-{-R-R-R⊥P-; 3∥1}[1∥d]``, which no label comparison sees.  Here rows are
compared on the relations that hold in their verified generic instances
(:func:`gapoc.synth.minimality.geometry`: the one genericity check's
vocabulary, implied relations included, as they hold in the instance).

Two symmetric rows are compared when their mechanisms have the same joint
word (the joint types of every leg, in order): then the relations name the
same axes.  Rows with the same geometry are one chain (the best by the
practical score stays, the other is a variant); a row whose geometry has
every relation of another's and more is a special case of it.  Mixed rows
and rows without a mechanism (read from a twin) are left to the labels.

Examples
--------
>>> from gapoc.notation import build_mechanism
>>> free = build_mechanism("3-{-R-P-}", seed=1)
>>> normal = build_mechanism("3-{-R-P-}[1⊥d]", seed=1)
>>> joint_word(free) == joint_word(normal)
True
>>> relate(geometry(free), geometry(normal)), relate(geometry(normal), geometry(free))
('weaker', 'stronger')
"""

from __future__ import annotations

from .minimality import geometry, relate

__all__ = ["joint_word", "relate", "geometry_relations", "geometry"]


def joint_word(mechanism) -> tuple:
    """The joint types of every leg, in order: rows with one word name the same axes."""
    return tuple(tuple(joint.type for joint in branch.joints) for branch in mechanism.branches)


def geometry_relations(entries, order):
    """``(twins, families)`` among ``entries`` (``(row, mechanism, legs)``, symmetric
    rows with a mechanism), by their instances' geometry.

    ``twins``: ``{id(row): [entries of the same geometry]}`` keyed by the best of each
    such group by ``order`` (the others are not in ``families``);
    ``families``: ``{id(row): [entries whose geometry is strictly weaker]}`` for every
    entry left.
    """
    by_word = {}
    for entry in sorted(entries, key=lambda e: order(e[0])):
        by_word.setdefault(joint_word(entry[1]), []).append((entry, geometry(entry[1])))
    twins, families = {}, {}
    for group in by_word.values():
        kept = []
        for entry, shape in group:
            same = next((k for k in kept if relate(k[1], shape) == "same"), None)
            if same is None:
                kept.append((entry, shape))
            else:
                twins.setdefault(id(same[0][0]), []).append(entry)
        for entry, shape in kept:
            families[id(entry[0])] = [other for other, other_shape in kept
                                      if other is not entry
                                      and relate(other_shape, shape) == "weaker"]
    return twins, families
