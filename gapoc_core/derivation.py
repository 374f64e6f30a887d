"""The paper's symbolic algorithm: joint vectors, outer and shuffle products with o′ = (x, y, z).

Shen, Hang and Yang compute the POC of a mechanism in G^6 by hand: every
joint axis becomes a vector (SPEC §1), a branch's POC is the outer product of
its joint vectors taken factor by factor (a factor whose product vanishes is
dependent and dropped), and a parallel mechanism's POC is the shuffle product
of the branch blades taken relative to their join.  :func:`derive` redoes
this with the reference point o′ = (x, y, z) as symbols: the relations among
the axes (parallel, concurrent, coaxial) stay exact while the positions
``p − o′`` of every axis are symbolic.

Coefficients are polynomials in x, y, z over the rationals (sympy's sparse
polynomial ring), so every zero/non-zero decision is exact: a coefficient is
zero only when its expanded polynomial is.  The blades kept in a
:class:`Step` hold the same coefficients factored by :func:`sympy.factor`.

How each blade is read (:class:`Step` ``generic`` and ``at_reference``):

- the numbers at *generic* o′ are exact ranks over the field Q(x, y, z):
  the blade's subspace {v : v ∧ A = 0} is spanned by the contractions
  ``e_M ⌋ A`` over the basis blades e_M of one grade less, and the ranks of
  their rotation and velocity parts are taken by fraction-free elimination
  over Q[x, y, z]; the Yang text comes from :func:`gapoc.poc.read_poc` at a
  rational point where the exact engine gives those same numbers;
- the numbers at the *given* o′ substitute that point and use the exact
  engine (:func:`gapoc.blade.blade_vectors`, :class:`gapoc.subspace.Subspace`).

The shuffle product of ``A`` and ``B`` relative to their join ``J`` is
``(B ⌋ J~) ⌋ A``, with the reverse ``J~`` in place of ``J⁻¹ = J~/|J|²``
so that it stays polynomial, and is then divided by the polynomial gcd and
the rational content of its coefficients.  It is therefore the meet of
:func:`gapoc.blade.meet` up to a non-zero factor: the same subspace at every
real o′ (a blade of a Euclidean space never vanishes where its factors are
independent, so the gcd has no real zero).  The outer products of branches
are kept as they are: substituted, they equal :func:`gapoc.blade.join`
exactly.

Everything is *instantaneous*: it is the algorithm at the configuration of
the file, and it cannot tell a relation that the motion keeps from one that
holds only at this pose (:func:`gapoc.analysis.analyze` does that).

Examples
--------
>>> from gapoc.mechanism import Joint, Branch, Mechanism
>>> chain = Mechanism("2R", (Branch("chain", (
...     Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
...     Joint("R", "R2", axis=(0, 0, 1), point=(1, 0, 0)))),), reference_point=(3, 1, 0))
>>> d = derive(chain)
>>> [step.label for step in d.steps]
['R1', 'R1∧R2']
>>> d.steps[-1].text
'-e3∧e5 + y·e4∧e5'
>>> d.platform.generic.text, d.platform.at_reference.text
('[t^1 ∪ t^1(derived); r^1(∥R1)]', '[t^1 ∪ t^1(derived); r^1(∥R1)]')

Substituted, the symbolic product is the exact numeric one:

>>> from gapoc.blade import join
>>> from gapoc.mechanism import branch_pairs, twist
>>> numeric, kept = join([twist(p, (3, 1, 0)) for p in branch_pairs(chain.branches[0])])
>>> substitute(d.platform.blade, (3, 1, 0)) == numeric
True
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import gcd, lcm

import sympy
from sympy import QQ

from .blade import blade_vectors, left_contraction, outer, reverse
from .errors import GapocError, MechanismError
from .exact import rational
from .mechanism import Mechanism, branch_pairs, direction_names, twist
from .poc import POC, read_poc
from .subspace import Subspace

__all__ = [
    "SYMBOLS",
    "JointVector",
    "Step",
    "Derivation",
    "derive",
    "format_derivation",
    "substitute",
    "blade_text",
]

#: the coordinates of the reference point o′ as symbols
SYMBOLS = sympy.symbols("x y z")

_RING = QQ[SYMBOLS].ring
_NAMES = ("e1", "e2", "e3", "e4", "e5", "e6")
_ROTATION, _VELOCITY = (0, 1, 2), (3, 4, 5)
_GENERIC_TRIES = 64


@dataclass(frozen=True)
class JointVector:
    """The vector of one pair in G^6 with o′ = (x, y, z): ``vector`` holds 6 sympy expressions."""

    label: str
    kind: str
    branch: int
    vector: tuple
    text: str


@dataclass(frozen=True)
class Step:
    """One product of the derivation and the POC it represents.

    ``kind`` is ``"vector"`` (the first factor of a branch), ``"outer"``
    (one more factor of a branch) or ``"shuffle"`` (one more branch of a
    parallel mechanism).  ``blade`` maps basis-blade bitmasks (bit i for
    e_{i+1}) to factored sympy expressions in x, y, z; ``text`` prints it.
    ``dropped`` names the factor left out at this step because its outer
    product vanished (the blade is then the previous one).  A shuffle step
    names the join it is taken in (``join``, ``join_dim``); other steps have
    ``join == ""`` and ``join_dim == 0``.  ``generic`` is the POC for generic
    o′, ``at_reference`` the POC at the reference point of the derivation.
    """

    label: str
    kind: str
    branch: int | None
    blade: dict
    text: str
    dropped: tuple
    join: str
    join_dim: int
    generic: POC
    at_reference: POC


@dataclass(frozen=True)
class Derivation:
    """The whole symbolic derivation of one mechanism at its given configuration.

    ``branch_results[i]`` is the index in ``steps`` of branch i's blade;
    ``platform`` is the last step (the platform's blade, or the chain's).
    ``generic_point`` is the rational point whose exact read-out gave the
    Yang text of every ``generic`` POC.
    """

    mechanism: str
    branch_names: tuple
    symbols: tuple
    reference_point: tuple
    reference_point_chosen: bool
    generic_point: tuple
    joint_vectors: tuple
    steps: tuple
    branch_results: tuple
    platform: Step


# --- polynomials ---------------------------------------------------------

def _poly(value):
    return _RING.zero + value


def _to_fraction(q) -> Fraction:
    return Fraction(int(q.numerator), int(q.denominator))


def _evaluate(blade: dict, point) -> dict:
    values = [QQ(p.numerator, p.denominator) for p in point]
    out = {}
    for mask, c in blade.items():
        value = _to_fraction(c(*values))
        if value:
            out[mask] = value
    return out


def _reduced(blade: dict) -> dict:
    """Divide a polynomial blade by the gcd and rational content of its coefficients.

    The sign is chosen so that the first coefficient (basis-blade order)
    has a positive leading term.
    """
    coefficients = list(blade.values())
    common = coefficients[0]
    for c in coefficients[1:]:
        common = common.gcd(c)
    if not common.is_ground:
        blade = {m: c.exquo(common) for m, c in blade.items()}
    numbers = [q for c in blade.values() for q in c.values()]
    numerator = gcd(*(int(q.numerator) for q in numbers))
    denominator = lcm(*(int(q.denominator) for q in numbers))
    factor = QQ(denominator, numerator)
    if blade[min(blade, key=_order)].LC < 0:
        factor = -factor
    return {m: c * factor for m, c in blade.items()}


def _size(p):
    return max(sum(monomial) for monomial in p.monoms()), len(p)


def _primitive_row(row):
    nonzero = [c for c in row if c]
    if not nonzero:
        return row
    common = nonzero[0]
    for c in nonzero[1:]:
        common = common.gcd(c)
    return row if common.is_ground else [c.exquo(common) if c else c for c in row]


def _generic_rank(rows) -> int:
    """Rank over Q(x, y, z) of a matrix of polynomials, by fraction-free elimination."""
    rows = [list(r) for r in rows if any(r)]
    rank = 0
    columns = len(rows[0]) if rows else 0
    for c in range(columns):
        candidates = [i for i in range(rank, len(rows)) if rows[i][c]]
        if not candidates:
            continue
        pivot = min(candidates, key=lambda i: _size(rows[i][c]))
        rows[rank], rows[pivot] = rows[pivot], rows[rank]
        head = rows[rank]
        for i in range(rank + 1, len(rows)):
            if rows[i][c]:
                rows[i] = _primitive_row([head[c] * a - rows[i][c] * b
                                          for a, b in zip(rows[i], head)])
        rank += 1
    return rank


def _spanning_vectors(blade: dict):
    """Vectors ``e_M ⌋ A`` spanning the subspace of the blade ``A`` (none for a scalar)."""
    masks = sorted({n ^ (1 << i) for n in blade for i in range(6) if n >> i & 1})
    rows = []
    for m in masks:
        v = left_contraction({m: _RING.one}, blade)
        row = [v.get(1 << i, _RING.zero) for i in range(6)]
        if any(row):
            rows.append(row)
    return rows


def _generic_numbers(blade: dict) -> tuple:
    """(dim, rotations, translations, translation_span) for generic o′, exactly."""
    grades = {bin(m).count("1") for m in blade}
    dim = grades.pop()
    rows = _spanning_vectors(blade)
    rotations = _generic_rank([[r[i] for i in _ROTATION] for r in rows])
    span = _generic_rank([[r[i] for i in _VELOCITY] for r in rows])
    return dim, rotations, dim - rotations, span


def _numbers(poc: POC) -> tuple:
    return poc.dim, poc.rotations, poc.translations, poc.translation_span


# --- text ----------------------------------------------------------------

def _expression_text(expr) -> str:
    return sympy.sstr(expr).replace("**", "^").replace("*", "·")


def _term(expr, label):
    """``(sign, text)`` of one coefficient times a basis blade."""
    negative = expr.could_extract_minus_sign()
    if negative:
        expr = -expr
    if label == "1":
        return negative, _expression_text(expr)
    if expr == 1:
        return negative, label
    text = _expression_text(expr)
    if isinstance(expr, sympy.Add):
        text = f"({text})"
    return negative, f"{text}·{label}"


def _order(mask):
    return bin(mask).count("1"), [i for i in range(6) if mask >> i & 1]


def blade_text(blade: dict) -> str:
    """Human text of a blade ``{mask: sympy expression}``.

    >>> x, y, z = SYMBOLS
    >>> blade_text({0b11: x - 1, 0b101: -2 * y, 0b1000: sympy.Integer(1)})
    'e4 + (x - 1)·e1∧e2 - 2·y·e1∧e3'
    >>> blade_text({})
    '0'
    """
    if not blade:
        return "0"
    pieces = []
    for mask in sorted(blade, key=_order):
        label = "∧".join(_NAMES[i] for i in range(6) if mask >> i & 1) or "1"
        pieces.append(_term(blade[mask], label))
    negative, first = pieces[0]
    out = ("-" if negative else "") + first
    for negative, text in pieces[1:]:
        out += f" {'-' if negative else '+'} {text}"
    return out


def _factored(blade: dict) -> dict:
    return {m: sympy.factor(c.as_expr()) for m, c in blade.items()}


def substitute(blade: dict, point) -> dict:
    """The exact blade ``{mask: Fraction}`` at the reference point ``point``.

    >>> x, y, z = SYMBOLS
    >>> substitute({0b1: x - y, 0b10: sympy.Integer(3), 0b100: z}, (1, 1, "1/2"))
    {2: Fraction(3, 1), 4: Fraction(1, 2)}
    """
    values = {s: sympy.Rational(str(rational(p))) for s, p in zip(SYMBOLS, point)}
    out = {}
    for mask, expr in blade.items():
        value = sympy.Rational(expr.xreplace(values))
        if value:
            out[mask] = Fraction(int(value.p), int(value.q))
    return out


# --- the derivation ------------------------------------------------------

def _check_point(point, what):
    try:
        values = tuple(rational(v) for v in point)
    except (TypeError, ValueError) as error:
        raise MechanismError(f"{what} must be three exact numbers: {error}") from None
    if len(values) != 3:
        raise MechanismError(f"{what} must have 3 coordinates, got {len(values)}")
    return values


def _vector_text(vector) -> str:
    return blade_text({1 << i: c for i, c in enumerate(vector) if c != 0})


def _joint_vectors(mechanism):
    """Per branch: ``[(pair, polynomial vector blade)]``, and the public JointVector list."""
    origin = tuple(_RING.gens)
    per_branch, public = [], []
    for b, branch in enumerate(mechanism.branches):
        entries = []
        for pair in branch_pairs(branch):
            coordinates = tuple(_poly(c) for c in twist(pair, origin))
            if not any(coordinates):
                raise MechanismError(f"branch {b + 1}, pair {pair.label}: the joint vector is "
                                     "zero (its axis, or a Pa crank, must be a non-zero vector)")
            entries.append((pair, {1 << i: c for i, c in enumerate(coordinates) if c}))
            expressions = tuple(sympy.factor(c.as_expr()) for c in coordinates)
            public.append(JointVector(pair.label, pair.kind, b, expressions,
                                      _vector_text(expressions)))
        per_branch.append(entries)
    return per_branch, public


def _branch_products(b, entries):
    """The outer products of one branch, factor by factor: raw steps and kept vectors."""
    blade, kept, raw = {0: _RING.one}, [], []
    kept_vectors = []
    for k, (pair, vector) in enumerate(entries):
        candidate = outer(blade, vector)
        if candidate:
            blade = candidate
            kept.append(pair.label)
            kept_vectors.append((pair.label, vector))
            dropped = ()
        else:
            dropped = (pair.label,)
        raw.append({"label": "∧".join(kept), "kind": "vector" if k == 0 else "outer",
                    "branch": b, "blade": blade, "dropped": dropped, "join": "", "join_dim": 0})
    return raw, blade, kept_vectors


def _shuffle(a, a_label, b, b_label, b_vectors):
    """``a ∨ b`` relative to their join ``a ∧ (b's independent factors)``."""
    joined, used = a, []
    for label, vector in b_vectors:
        candidate = outer(joined, vector)
        if candidate:
            joined = candidate
            used.append(label)
    meet = left_contraction(left_contraction(b, reverse(joined)), a)
    label_a = f"({a_label})" if "∨" in a_label else a_label
    return {"label": f"{label_a}∨{b_label}", "kind": "shuffle", "branch": None,
            "blade": _reduced(meet), "dropped": (),
            "join": "∧".join([label_a] + used), "join_dim": bin(max(joined)).count("1")}


def _generic_points():
    for k in range(_GENERIC_TRIES):
        yield (Fraction(3 + 5 * k, 7), Fraction(-4 + 3 * k, 11), Fraction(5 + 2 * k, 13))


def _read(blade, point, names):
    numeric = _evaluate(blade, point)
    return read_poc(Subspace.span(blade_vectors(numeric), 6), names)


def _generic_readings(raw, names):
    """The generic POC of every raw step, read at one point that is generic for all."""
    targets = [_generic_numbers(r["blade"]) for r in raw]
    for point in _generic_points():
        readings = [_read(r["blade"], point, names) for r in raw]
        if all(_numbers(p) == t for p, t in zip(readings, targets)):
            return point, readings
    raise GapocError(f"no generic reference point found among {_GENERIC_TRIES} tries")


def derive(mechanism: Mechanism, reference_point=None) -> Derivation:
    """The symbolic derivation of Shen, Hang and Yang at the configuration given.

    Parameters
    ----------
    mechanism : Mechanism
        A serial chain (one branch) or a parallel mechanism.
    reference_point : sequence of 3 numbers, optional
        o′ for the read-out ``at_reference``; default the mechanism's own,
        else the generic point :func:`gapoc.analysis.choose_reference_point`
        picks (as :func:`gapoc.analysis.analyze` does).

    Returns
    -------
    Derivation

    Examples
    --------
    >>> from gapoc.mechanism import Joint, Branch, Mechanism
    >>> leg = lambda i, d: Branch(f"leg {i}", tuple(
    ...     Joint("R", f"R{i}{k}", axis=d, point=p) for k, p in
    ...     enumerate([(0, 0, 0), (1, 2, 0), (2, 0, 1)], 1)))
    >>> sarrus = Mechanism("Sarrus", (leg(1, (1, 0, 0)), leg(2, (0, 1, 0))))
    >>> d = derive(sarrus, (0, 0, 5))
    >>> [(s.label, s.join_dim) for s in d.steps if s.kind == "shuffle"]
    [('M1∨M2', 5)]
    >>> d.platform.text, d.platform.generic.text
    ('e6', '[t^1(⊥◇(R11,R21)); r^0]')
    """
    if not isinstance(mechanism, Mechanism) or not mechanism.branches:
        raise MechanismError("derive needs a Mechanism with at least one branch")
    chosen = False
    if reference_point is None:
        reference_point = mechanism.reference_point
    if reference_point is None:
        from .analysis import choose_reference_point
        reference_point, chosen = choose_reference_point(mechanism), True
    reference_point = _check_point(reference_point, "the reference point")

    per_branch, joint_vectors = _joint_vectors(mechanism)
    raw, results, blades = [], [], []
    for b, entries in enumerate(per_branch):
        steps, blade, kept = _branch_products(b, entries)
        raw.extend(steps)
        results.append(len(raw) - 1)
        blades.append((blade, kept))
    if len(blades) > 1:
        current, label = blades[0][0], "M1"
        for b, (blade, kept) in enumerate(blades[1:], 2):
            step = _shuffle(current, label, blade, f"M{b}", kept)
            raw.append(step)
            current, label = step["blade"], step["label"]

    names = direction_names(mechanism)
    generic_point, generic = _generic_readings(raw, names)
    steps = []
    for r, poc in zip(raw, generic):
        expressions = _factored(r["blade"])
        steps.append(Step(r["label"], r["kind"], r["branch"], expressions,
                          blade_text(expressions), r["dropped"], r["join"], r["join_dim"],
                          poc, _read(r["blade"], reference_point, names)))
    return Derivation(mechanism.name, tuple(b.name for b in mechanism.branches), SYMBOLS,
                      reference_point, chosen, generic_point, tuple(joint_vectors), tuple(steps),
                      tuple(results), steps[-1])


# --- the text the CLI prints ------------------------------------------------

def _point_text(point) -> str:
    return "(" + ", ".join(str(c) for c in point) + ")"


def _poc_text(step: Step, point_text: str) -> str:
    generic = step.generic
    text = f"→ {generic.text}  {generic.type}"
    at = step.at_reference
    if _numbers(at) != _numbers(generic) or at.text != generic.text:
        text += f"   (at o′ = {point_text}: {at.text}  {at.type})"
    return text


def format_derivation(derivation: Derivation) -> str:
    """The human text of a derivation (what ``gapoc analyze --derive`` prints).

    >>> from gapoc.mechanism import Joint, Branch, Mechanism
    >>> m = Mechanism("R", (Branch("chain", (Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),)),))
    >>> print(format_derivation(derive(m, (0, 0, 0))))
    Symbolic derivation of R (Shen, Hang & Yang), instantaneous: at the configuration given in the file
    o′ = (x, y, z) symbolic; POC read at generic o′ and at o′ = (0, 0, 0) (given)
    Joint vectors: R = s·(e1,e2,e3) + ((p − o′)×s)·(e4,e5,e6); P = u·(e4,e5,e6)
      R1 = e3 - y·e4 + x·e5
    Branch 1 (chain): M1 = R1
      R1  → [t^1(derived); r^1(∥R1)]  0T1R   (at o′ = (0, 0, 0): [t^0; r^1(∥R1)]  0T1R)
    POC of the chain at generic o′: [t^1(derived); r^1(∥R1)]  0T1R
    POC of the chain at o′ = (0, 0, 0): [t^0; r^1(∥R1)]  0T1R
    """
    d = derivation
    point = _point_text(d.reference_point)
    origin = "chosen" if d.reference_point_chosen else "given"
    lines = [
        f"Symbolic derivation of {d.mechanism} (Shen, Hang & Yang), instantaneous: "
        "at the configuration given in the file",
        f"o′ = (x, y, z) symbolic; POC read at generic o′ and at o′ = {point} ({origin})",
        "Joint vectors: R = s·(e1,e2,e3) + ((p − o′)×s)·(e4,e5,e6); P = u·(e4,e5,e6)",
    ]
    lines += [f"  {j.label} = {j.text}" for j in d.joint_vectors]
    parallel = len(d.branch_results) > 1
    start = 0
    for b, end in enumerate(d.branch_results):
        steps = d.steps[start:end + 1]
        lines.append(f"Branch {b + 1} ({d.branch_names[b]}): M{b + 1} = {steps[-1].label}")
        for step in steps:
            if step.kind == "vector":
                lines.append(f"  {step.label}  {_poc_text(step, point)}")
            elif step.dropped:
                lines.append(f"  {step.label}∧{step.dropped[0]} = 0: {step.dropped[0]} dropped "
                             "(dependent)")
            else:
                lines.append(f"  {step.label} = {step.text}")
                lines.append(f"      {_poc_text(step, point)}")
        start = end + 1
    if parallel:
        lines.append("Shuffle products relative to the join:")
        for step in d.steps[start:]:
            lines.append(f"  {step.label} = {step.text}   (relative to J = {step.join}, "
                         f"dim {step.join_dim})")
            lines.append(f"      {_poc_text(step, point)}")
    final = d.platform
    what = "platform" if parallel else "chain"
    lines.append(f"POC of the {what} at generic o′: {final.generic.text}  {final.generic.type}")
    lines.append(f"POC of the {what} at o′ = {point}: {final.at_reference.text}  "
                 f"{final.at_reference.type}")
    return "\n".join(lines)

