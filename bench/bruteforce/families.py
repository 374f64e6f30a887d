"""One key per kinematic chain, and the minimal rows (families) of a set of valid rows.

A row is a leg ``word`` (R/P) and the set of atoms that hold on it (see ``geometry``).
Two writings are one kinematic chain when they differ by the order of adjacent joints
that commute: two P's (translations commute), an R and a P parallel to it (a rotation
and a translation along its axis commute: the two are a C).  The home lines of every
joint are the same after the swap, so every atom carries over with its positions
renumbered.  :func:`normal_form` is the least writing of that orbit.

A networkx isomorphism test of the link graph does not see these swaps (the swapped
joints border a different middle link), so the orbit is enumerated directly; legs have
at most four joints.

A valid row is *not minimal* when another valid row of the same chain holds a proper
subset of its atoms (:func:`minimal`): the weaker relation set already gives the target.

Examples
--------
>>> normal_form(("P", "R"), [("par", 0, 1)]) == normal_form(("R", "P"), [("par", 0, 1)])
True
>>> normal_form(("P", "R"), []) == normal_form(("R", "P"), [])
False
>>> rows = [(("P", "P"), [("perp", 0, 1)]), (("P", "P"), [])]
>>> minimal(rows)
[1]
"""

from __future__ import annotations

__all__ = ["orbit", "normal_form", "minimal", "weaker_exists", "writing_index"]


def _swap(word, atoms, i):
    perm = list(range(len(word)))
    perm[i], perm[i + 1] = i + 1, i
    new_word = list(word)
    new_word[i], new_word[i + 1] = word[i + 1], word[i]
    out = set()
    for atom in atoms:
        if len(atom) == 3:
            a, b = perm[atom[1]], perm[atom[2]]
            out.add((atom[0], min(a, b), max(a, b)))
        else:
            out.add((atom[0], perm[atom[1]]))
    return tuple(new_word), frozenset(out)


def _commute(word, atoms, i) -> bool:
    pair = (word[i], word[i + 1])
    return pair == ("P", "P") or (set(pair) == {"R", "P"} and ("par", i, i + 1) in atoms)


def orbit(word, atoms):
    """Every writing of one chain: ``{(word, frozenset(atoms))}``.

    >>> len(orbit(("P", "P", "P"), []))
    1
    >>> sorted((w, sorted(a)) for w, a in orbit(("R", "P", "P"), [("par", 0, 1)]))
    [(('P', 'R', 'P'), [('par', 0, 1)]), (('R', 'P', 'P'), [('par', 0, 1)]), (('R', 'P', 'P'), [('par', 0, 2)])]
    """
    start = (tuple(word), frozenset(tuple(a) for a in atoms))
    seen, todo = {start}, [start]
    while todo:
        w, a = todo.pop()
        for i in range(len(w) - 1):
            if _commute(w, a, i):
                nxt = _swap(w, a, i)
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
    return seen


def normal_form(word, atoms):
    """The least writing of the chain: ``(word, sorted atoms)`` as a hashable tuple."""
    return min((w, tuple(sorted(a))) for w, a in orbit(word, atoms))


def writing_index(rows):
    """``{word: [atom sets]}`` over every writing of every row (``(word, atoms)`` pairs)."""
    index = {}
    for w, a in rows:
        for w2, a2 in orbit(w, a):
            index.setdefault(w2, set()).add(a2)
    return index


def weaker_exists(word, atoms, others) -> bool:
    """Whether a writing of one of ``others`` (``(word, atoms)`` pairs, or an index of
    :func:`writing_index`) has the same word as ``word`` and a proper subset of ``atoms``.

    >>> weaker_exists(("P", "R"), [("par", 0, 1), ("pard", 0)], [(("R", "P"), [("par", 0, 1)])])
    True
    """
    index = others if isinstance(others, dict) else writing_index(others)
    mine = frozenset(tuple(a) for a in atoms)
    return any(a < mine for a in index.get(tuple(word), ()))


def minimal(rows):
    """Indices of the rows (``(word, atoms)`` pairs) that no other row makes non-minimal."""
    index = writing_index(rows)
    return [i for i, (w, a) in enumerate(rows) if not weaker_exists(w, a, index)]
