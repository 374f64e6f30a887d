"""The brute force: every symmetric PM of the vocabulary, its generic instance, its verdict.

For a target ``aTbR`` with ``n`` legs (the target's dimension; 4 for 3T1R) and legs of
up to ``max_joints`` R/P joints:

1. every leg type of :func:`geometry.leg_types` whose generic instance shows exactly
   the stated in-leg relations (a stated set that forces another relation is the
   stronger type, enumerated on its own) and whose serial motion at a random pose has
   full rank and at least ``b`` rotations (both bounds hold at every pose; the
   translations do not: a leg can have more at the special poses a PM keeps it in);
2. every assembly of :func:`geometry.assemblies`: an exact instance of ``n`` legs, each
   drawn afresh, must show exactly the stated atoms, and no leg may be singular at home
   (up to four draws: small random integers meet accidents);
3. a necessary screen, on the first draw and before the exact check of step 2: the
   first-order mobility at home is at least ``a + b`` (rows that fail it are kept only
   as a count, ``screened``);
4. the verdict of :func:`motion.finite_motion`: a row is valid when both walks agree,
   the DOF is ``a + b`` and the platform type is the target.

Results are plain dicts (JSON-ready) and cached in ``$BRUTEFORCE_CACHE`` (default
``/tmp/gapoc-bruteforce``), keyed by the target, the options and this folder's source.

Examples
--------
>>> rows = enumerate_rows("1T0R", max_joints=1, n_legs=2, cache=False)  # 2 general P's: rigid
>>> [(r["text"], r["valid"], r["reason"]) for r in rows if not r["screened"]]
[('R [1∥d, 1@o]', False, '0T1R, DOF 1'), ('P [1∥d]', True, '')]
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

import geometry
import motion

__all__ = ["parse_target", "default_legs", "enumerate_rows", "row_text", "leg_screen"]

_DRAWS = 4
_HERE = Path(__file__).resolve().parent


def parse_target(target: str):
    """``(a, b)`` of ``aTbR``.

    >>> parse_target("2T1R")
    (2, 1)
    """
    match = re.fullmatch(r"([0-3])T([0-3])R", target)
    if not match or not 1 <= int(match[1]) + int(match[2]) <= 6:
        raise ValueError(f"target {target!r}: expected aTbR with a, b ≤ 3 and 1 ≤ a + b ≤ 6")
    return int(match[1]), int(match[2])


def default_legs(target: str) -> int:
    """Legs of the PM: the target's dimension (at least 2), 4 for 3T1R.

    >>> default_legs("3T1R"), default_legs("2T1R")
    (4, 3)
    """
    a, b = parse_target(target)
    return 4 if (a, b) == (3, 1) else max(2, a + b)


def row_text(word, atoms) -> str:
    """A readable row: the word, in-leg relations (1-based), assembly in brackets.

    >>> row_text(("P", "R"), [("perp", 0, 1), ("pard", 1), ("perpd", 0), ("perpd", 1)])
    'P-R; 1⊥2 [2∥d, 1⊥d]'
    """
    symbols = {"par": "∥", "perp": "⊥"}
    inleg = [f"{i + 1}{symbols[k]}{j + 1}" for k, i, j in
             sorted(a for a in atoms if a[0] in symbols)]
    inleg += [f"{k}({i + 1},{j + 1})" for k, i, j in
              sorted(a for a in atoms if a[0] in ("meet", "coax"))]
    pard = {a[1] for a in atoms if a[0] == "pard"}
    assembly = [f"{i + 1}∥d" for i in sorted(pard)]
    assembly += [f"{a[1] + 1}⊥d" for a in sorted(atoms) if a[0] == "perpd" and a[1] not in pard]
    assembly += [f"{a[1] + 1}@o" for a in sorted(atoms) if a[0] == "o"]
    text = "-".join(word)
    if inleg:
        text += "; " + ", ".join(inleg)
    if assembly:
        text += " [" + ", ".join(assembly) + "]"
    return text


def _leg_instance(leg_type):
    """A generic drawing of a lone leg showing exactly its stated relations, or None."""
    general = geometry.Assembly(None, frozenset(), frozenset())
    wanted = geometry.stated_atoms(leg_type, general)
    for seed in range(_DRAWS):
        drawn = geometry.draw_mechanism(leg_type, general, 1, seed)
        if drawn is not None and geometry.leg_atoms(drawn[0]) == wanted:
            return drawn[0]
    return None


def leg_screen(leg_type, a: int, b: int) -> str:
    """Why a leg type cannot serve ``aTbR`` ('' when it may).

    >>> t = geometry.LegType(("P", "P"), (0, 1), frozenset(), ())
    >>> leg_screen(t, 2, 0), leg_screen(t, 2, 1)
    ('', 'rotations 0 < 1')
    >>> leg_screen(geometry.LegType(("R", "R", "P", "R"), (0, 1, 2, 0), frozenset({(0, 2)}), ()),
    ...            2, 1)       # 1T3R at a generic pose, planar when R2 stays still
    ''
    """
    leg = _leg_instance(leg_type)
    if leg is None:
        return "forces an unstated relation"
    dim, rot, _ = motion.serial_numbers(leg)
    if dim < len(leg):       # then singular at every pose: an idle motion in any PM
        return f"rank-degenerate ({dim} < {len(leg)})"
    if rot < b:              # the rank of the rotations is largest at a generic pose
        return f"rotations {rot} < {b}"
    # no screen on the translations: dim − rotations of a subspace can exceed that of
    # the leg at a generic pose (R∥R-P-R; 4∥1 in a planar PM keeps R2 still, and there
    # the leg has two translations, one more than at a generic pose of its own)
    return ""


def _rows_of_leg(leg_type, a, b, n_legs):
    rows = []
    for assembly in geometry.assemblies(leg_type):
        first = geometry.draw_mechanism(leg_type, assembly, n_legs, 0)
        if first is None:
            continue
        # a screen before the exact check: an accidental relation of this draw can only
        # raise the first-order mobility, so a low one is low for every generic draw
        if motion.home_dof(first) < a + b:
            rows.append({"word": list(leg_type.word), "screened": True, "valid": False})
            continue
        wanted = geometry.stated_atoms(leg_type, assembly)
        instance, closed = None, False
        for seed in range(_DRAWS):
            drawn = first if seed == 0 else \
                geometry.draw_mechanism(leg_type, assembly, n_legs, seed)
            if drawn is None:
                break
            try:
                if geometry.mechanism_atoms(drawn) != wanted:
                    continue
            except geometry.OutsideVocabulary:
                continue
            closed = True
            # a leg singular at home by an accident of small numbers: draw again
            if not motion.leg_singular_at_home(drawn):
                instance, used = drawn, seed
                break
        if not closed:
            continue
        row = {"word": list(leg_type.word), "atoms": sorted(list(x) for x in wanted),
               "text": row_text(leg_type.word, wanted), "screened": False}
        if instance is None:
            rows.append(dict(row, valid=False, reason="a leg singular at home in every draw "
                             "(idle motion or a relation the motion breaks)"))
            continue
        home = motion.home_dof(instance)
        row.update(seed=used, home_dof=home)
        if home < a + b:
            row.update(valid=False, reason=f"first-order mobility {home} < {a + b} at home")
        else:
            v = motion.finite_motion(instance, seed=used, atoms=wanted)
            row.update(dof=v.dof, type=v.type, agreed=v.agreed)
            broken = wanted - v.kept
            ok = v.agreed and v.dof == a + b and v.type == f"{a}T{b}R" and not broken
            if ok:
                reason = ""
            elif not v.agreed:
                reason = "walks disagree"
            elif v.dof != a + b or v.type != f"{a}T{b}R":
                reason = f"{v.type}, DOF {v.dof}"
            else:
                reason = "relations broken by the motion: " + row_text(leg_type.word, broken)
            row.update(valid=ok, reason=reason)
        rows.append(row)
    return rows


def _source_hash() -> str:
    h = hashlib.sha256()
    for name in ("geometry.py", "motion.py", "enumeration.py"):
        h.update((_HERE / name).read_bytes())
    return h.hexdigest()[:12]


def enumerate_rows(target: str, max_joints: int = 4, n_legs: int | None = None,
                   jobs: int = 1, cache: bool = True):
    """Every closed (leg type, assembly) of the vocabulary that passes the instance
    check, as dicts with ``text``, ``word``, ``atoms``, ``valid`` and the verdict."""
    a, b = parse_target(target)
    n_legs = n_legs or default_legs(target)
    if not 1 <= max_joints <= 4:
        raise ValueError(f"max_joints {max_joints}: the vocabulary is 1..4 joints")
    path = Path(os.environ.get("BRUTEFORCE_CACHE", "/tmp/gapoc-bruteforce")) / \
        f"{target}-j{max_joints}-n{n_legs}-{_source_hash()}.json"
    if cache and path.is_file():
        return json.loads(path.read_text(encoding="utf-8"))
    legs = [t for t in geometry.leg_types(max_joints) if len(t.word) >= a + b
            and not leg_screen(t, a, b)]
    if jobs > 1:
        from joblib import Parallel, delayed
        parts = Parallel(n_jobs=jobs)(delayed(_rows_of_leg)(t, a, b, n_legs) for t in legs)
    else:
        parts = [_rows_of_leg(t, a, b, n_legs) for t in legs]
    rows = [r for part in parts for r in part]
    if cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(rows, ensure_ascii=False), encoding="utf-8")
        tmp.replace(path)
    return rows
