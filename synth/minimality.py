"""Minimality by geometry: is one assembly's instance weaker than another's?

Assembly conditions are compared on the relations that hold in their
instances, not on their labels: :func:`geometry` is the set the one
genericity check measures (:func:`gapoc.genericity.relations_holding`, the
implied relations included, as they hold in the instance), and
:func:`is_weaker_geometry` says whether every relation of one instance holds
in the other too, counting the relations a stronger one implies (two parallel
directions are coplanar with any third; two coaxial lines meet).  Two label
sets with one geometry (``Pa⊥P∥U`` with ``[1∥d, 2⊥d2]`` and ``[1⊥d, 2∥d2]``)
are one row; a row is kept only when no accepted row is weaker.

Examples
--------
>>> from gapoc.notation import build_mechanism
>>> free = geometry(build_mechanism("3-{-R-P-}", seed=1))
>>> normal = geometry(build_mechanism("3-{-R-P-}[1⊥d]", seed=1))
>>> parallel = geometry(build_mechanism("3-{-R-P-}[1∥d]", seed=1))
>>> is_weaker_geometry(free, normal), is_weaker_geometry(normal, parallel)
(True, True)
>>> is_weaker_geometry(parallel, normal), is_weaker_geometry(normal, normal)
(False, False)
"""

from __future__ import annotations

from gapoc.genericity import implies, relations_holding

__all__ = ["geometry", "is_weaker_geometry", "same_geometry", "relate", "implies",
           "lost_options"]


def geometry(mechanism) -> frozenset:
    """The relations that hold in an instance (every kind of the vocabulary)."""
    return relations_holding(mechanism)


def _within(a: frozenset, b: frozenset) -> bool:
    """Every relation of ``a`` holds where ``b``'s do (those in ``b`` itself need no test)."""
    return all(implies(b, r) for r in a - b)


def is_weaker_geometry(a: frozenset, b: frozenset) -> bool:
    """Whether the instance with relations ``a`` is strictly more general than ``b``'s."""
    return _within(a, b) and not _within(b, a)


def same_geometry(a: frozenset, b: frozenset) -> bool:
    """Whether the two instances have the same relations (up to what each implies)."""
    return _within(a, b) and _within(b, a)


def relate(a: frozenset, b: frozenset):
    """``"same"``, ``"weaker"`` (``a`` is more general than ``b``), ``"stronger"`` or None:
    :func:`same_geometry` and :func:`is_weaker_geometry` both ways, each inclusion tested once."""
    below, above = _within(a, b), _within(b, a)
    if below and above:
        return "same"
    if below:
        return "weaker"
    if above:
        return "stronger"
    return None


def lost_options(full, pruned, instance) -> list:
    """The ``(key, option)`` of ``full`` with no option of ``pruned`` of the same or a
    weaker geometry for the same key: what a pruned search loses of an unpruned one.

    ``full``, ``pruned``: accepted ``(key, option)`` pairs; ``instance(key,
    option)``: the first instance the search builds (None if it cannot), whose
    geometry is compared.  One geometry written with other labels is one row.

    >>> from gapoc.notation import build_mechanism
    >>> def instance(key, option):
    ...     return build_mechanism(f"3-{{-R-P-}}{option}", seed=1)
    >>> lost_options([("RP", "[1∥d]")], [("RP", "[1⊥d]")], instance)
    []
    >>> lost_options([("RP", "[1⊥d]")], [("RP", "[1∥d]")], instance)
    [('RP', '[1⊥d]')]
    """
    kept = {}
    for key, option in pruned:
        kept.setdefault(key, []).append(option)

    def shape(key, option):
        mechanism = instance(key, option)
        return None if mechanism is None else geometry(mechanism)

    out = []
    for key, option in full:
        if option in kept.get(key, ()):
            continue
        mine = shape(key, option)
        others = [shape(key, o) for o in kept.get(key, ())]
        if mine is None or not any(g is not None and (same_geometry(g, mine) or
                                                      is_weaker_geometry(g, mine))
                                   for g in others):
            out.append((key, option))
    return out
