"""Printing structure notation: the canonical text of a structure.

:func:`format_structure` is the inverse of
:func:`~gapoc.notation_parser.parse_structure`:
``parse_structure(format_structure(s)) == s`` for every structure.

Examples
--------
>>> from gapoc.notation_parser import parse_structure
>>> format_structure(parse_structure("R||R-P; 1_|_3"))
'{-R∥R⊥P-}'
"""

from __future__ import annotations

from .errors import NotationError
from .structure import (JOINT_AXES, SYMBOL, BranchPattern, Conflict, Structure, find,
                        format_joints, merge_conditions, normal_relations, union)

__all__ = ["format_structure", "branch_text"]

_ASCII = {"∥": "||", "⊥": "_|_"}


def _format_branch(pattern: BranchPattern, symbols=None, own=()) -> str:
    """``{-R∥R-P-; clauses}``; ``own`` are the branch's own assembly clauses (``1∥d``)."""
    text, clauses = _joints_and_clauses(pattern, symbols or {})
    clauses += list(own)
    return "{-" + text + "-" + ("; " + ", ".join(clauses) if clauses else "") + "}"


def branch_text(pattern: BranchPattern, *, ascii: bool = False) -> str:
    """One branch without braces: ``R∥R⊥Pa⊥R; 4∥1`` (the catalogue's ``branch_structures``).

    The same joints and clauses as :func:`format_structure` prints inside the braces.

    >>> from gapoc.notation_parser import parse_structure
    >>> branch_text(parse_structure("R-R-C; 3||1").branches[0])
    'R-R-C; 3∥1'
    >>> branch_text(parse_structure("U-P-U; 1||5, 2||4").branches[0], ascii=True)
    'U-P-U; 5||1, 4||2'
    """
    text, clauses = _joints_and_clauses(pattern, _ASCII if ascii else {})
    return text + ("; " + ", ".join(clauses) if clauses else "")


def _joints_and_clauses(pattern: BranchPattern, symbols) -> tuple[str, list]:
    joints = tuple(pattern.joints)
    try:
        relations = normal_relations(joints, pattern.relations)
    except Conflict as conflict:
        raise NotationError(f"branch {format_joints(joints)}: contradictory relations: "
                            f"{conflict}") from None
    group, perp = {}, set()
    for r in relations:
        if r.kind == "parallel":
            for a in r.axes:
                group[a] = r.axes[0]
    for r in relations:
        if r.kind == "perpendicular":
            perp.add(frozenset(r.axes))

    def root(a):
        return group.get(a, a)

    text, first_axis, shown_perp = joints[0], 1, set()
    links = {}
    for left, right in zip(joints, joints[1:]):
        last = first_axis + JOINT_AXES[left] - 1
        nxt = last + 1
        sep = "-"
        if "S" not in (left, right):
            if root(last) == root(nxt):
                sep = "∥"
                links[nxt] = last
            elif frozenset((root(last), root(nxt))) in perp:
                sep = "⊥"
                shown_perp.add(frozenset((root(last), root(nxt))))
        text += symbols.get(sep, sep) + right
        first_axis = nxt
    # axes already tied by a printed ∥ or by a coaxial clause need no ∥ clause
    shown = {a: a for a in group}
    for a, b in links.items():
        union(shown, a, b)
    for r in relations:
        if r.kind == "coaxial":
            for a, b in zip(r.axes, r.axes[1:]):
                union(shown, a, b)
    clauses = []
    for r in sorted((r for r in relations if r.kind == "parallel"), key=lambda r: r.axes):
        base, tied = r.axes[0], {find(shown, r.axes[0])}
        for a in r.axes[1:]:
            if find(shown, a) not in tied:
                tied.add(find(shown, a))
                clauses.append(f"{a}{symbols.get('∥', '∥')}{base}")
    for r in sorted((r for r in relations if r.kind == "perpendicular"), key=lambda r: r.axes):
        if frozenset(r.axes) not in shown_perp:
            clauses.append(f"{r.axes[1]}{symbols.get('⊥', '⊥')}{r.axes[0]}")
    for kind in ("coaxial", "concurrent"):
        for r in sorted((r for r in relations if r.kind == kind), key=lambda r: r.axes):
            clauses.append(f"{kind}({','.join(map(str, r.axes))})")
    return text, clauses


def format_structure(structure: Structure, *, ascii: bool = False) -> str:
    """The canonical text of a structure: ``parse_structure(format_structure(s)) == s``.

    Parameters
    ----------
    structure : Structure
    ascii : bool, optional
        Spell ∥ as ``||`` and ⊥ as ``_|_``.

    Examples
    --------
    >>> from gapoc.notation_parser import parse_structure
    >>> format_structure(parse_structure("U-P-U; 1||5, 2||4"))
    '{-U-P-U-; 5∥1, 4∥2}'
    >>> format_structure(parse_structure("3-{-R⊥P-S-}[1⊥d]"), ascii=True)
    '3-{-R_|_P-S-}[1_|_d]'
    >>> format_structure(parse_structure("{-R∥R∥R-}+{-R∥R∥R-}"))
    '2-{-R∥R∥R-}'
    """
    if not isinstance(structure, Structure):
        raise TypeError(f"format_structure expects a Structure, got {type(structure).__name__}")
    symbols = _ASCII if ascii else {}
    merged = merge_conditions(structure.assembly, len(structure.branches))
    own = [[] for _ in structure.branches]
    for c in merged:
        sym = SYMBOL[c.kind]
        for b in c.branches:
            own[b] += [f"{a}{symbols.get(sym, sym)}{c.target}" for a in c.axes]
    terms = []
    for pattern, clauses in zip(structure.branches, own):
        if terms and terms[-1][0] == (pattern, clauses):
            terms[-1][1] += 1
        else:
            terms.append([(pattern, clauses), 1])
    text = "+".join((f"{count}-" if count > 1 else "") + _format_branch(pattern, symbols,
                                                                          clauses)
                    for (pattern, clauses), count in terms)
    conditions = []
    for c in merged:
        if not c.branches:
            axes = "all" if c.every else ",".join(map(str, c.axes))
            sym = SYMBOL[c.kind]
            conditions.append(f"{axes}{symbols.get(sym, sym)}{c.target}")
    if conditions:
        text += "[" + ", ".join(conditions) + "]"
    return text


