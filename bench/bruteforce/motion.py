"""An independent finite-motion check: numerical loop closure and twist spans (numpy only).

Nothing here comes from ``gapoc``: the kinematics is the product of exponentials of
the joints' screws in the base frame.  A leg's joint ``(kind, direction, point)``
(see ``geometry``) has the spatial twist ``(s, p × s)`` (R) or ``(0, s)`` (P).  The
legs of a parallel mechanism share the platform: at the home configuration every
joint variable is 0 and loop closure asks every leg to reach the same platform
displacement.  The mechanism is moved along random directions of its first-order
motion, each step projected back onto loop closure by Newton's method, and at the
pose reached (generic, since the walk is random) the numbers are read:

* ``dof``: dimension of the joint velocities that keep loop closure;
* ``dim``: dimension of the platform twists (the intersection of the legs' twist
  spans); ``rotations``: rank of their angular part; ``translations = dim − rotations``.

Two walks from independent seeds must agree.  Ranks use the one tolerance
:data:`RANK_TOLERANCE` (relative singular values).

Examples
--------
>>> rrr = (("R", (0, 0, 1), (0, 0, 0)), ("R", (0, 0, 1), (3, 1, 0)), ("R", (0, 0, 1), (1, 4, 0)))
>>> serial_numbers(rrr, seed=0)
(3, 1, 2)
>>> verdict = finite_motion((rrr, ((("R", (0, 0, 1), (9, 0, 0)),) + rrr[1:]),
...                          (rrr[:2] + (("R", (0, 0, 1), (5, 5, 0)),))), seed=0)
>>> verdict.dof, verdict.type
(3, '2T1R')
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["RANK_TOLERANCE", "Verdict", "serial_numbers", "home_dof", "finite_motion",
           "type_name", "atoms_at", "leg_singular_at_home"]

#: the one tolerance: a singular value below this times the largest one counts as zero
RANK_TOLERANCE = 1e-8
_NEWTON_TOLERANCE = 1e-11
_STEPS = 4
_STEP = 0.3


class Verdict(NamedTuple):
    """The full-cycle numbers of a mechanism, and whether two walks agreed."""

    dof: int
    dim: int
    rotations: int
    agreed: bool
    moved: bool
    kept: frozenset = frozenset()

    @property
    def type(self) -> str:
        return type_name(self.dim, self.rotations)


def type_name(dim: int, rotations: int) -> str:
    """``aTbR`` from the dimension and the rotations.

    >>> type_name(3, 1)
    '2T1R'
    """
    return f"{dim - rotations}T{rotations}R"


def _as_float(leg):
    out = []
    for kind, s, p in leg:
        s = np.array(s, dtype=float)
        s /= np.linalg.norm(s)
        out.append((kind, s, None if p is None else np.array(p, dtype=float)))
    return out


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _rotation(s, angle):
    k = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def _leg_state(leg, q):
    """(rotation, translation) of the leg's end and its spatial Jacobian (6 × f)."""
    rot, trans = np.eye(3), np.zeros(3)
    columns = []
    for (kind, s, p), x in zip(leg, q):
        s_now = rot @ s
        if kind == "R":
            p_now = rot @ p + trans
            columns.append(np.concatenate([s_now, _cross(p_now, s_now)]))
            r = _rotation(s, x)
            step_t = p - r @ p
        else:
            columns.append(np.concatenate([np.zeros(3), s_now]))
            r, step_t = np.eye(3), s * x
        trans = rot @ step_t + trans
        rot = rot @ r
    return rot, trans, np.array(columns).T


def _rank(matrix) -> int:
    if matrix.size == 0:
        return 0
    s = np.linalg.svd(matrix, compute_uv=False)
    return int(np.sum(s > RANK_TOLERANCE * max(s[0], 1.0)))


def _null_space(matrix):
    u, s, vt = np.linalg.svd(matrix)
    r = int(np.sum(s > RANK_TOLERANCE * max(s[0] if s.size else 0.0, 1.0)))
    return vt[r:].T


def serial_numbers(leg, seed: int = 0):
    """(dim, rotations, translations) of a serial leg at a random pose.

    >>> serial_numbers((("P", (1, 0, 0), None), ("P", (2, 0, 0), None)))
    (1, 0, 1)
    """
    rng = np.random.default_rng(seed)
    legf = _as_float(leg)
    _, _, jac = _leg_state(legf, rng.uniform(-np.pi, np.pi, len(legf)))
    dim, rot = _rank(jac), _rank(jac[:3])
    return dim, rot, dim - rot


def _split(q, sizes):
    out, start = [], 0
    for n in sizes:
        out.append(q[start:start + n])
        start += n
    return out


def _closure(legs, q):
    """The residual of loop closure and its Jacobian in the joint variables."""
    sizes = [len(leg) for leg in legs]
    states = [_leg_state(leg, x) for leg, x in zip(legs, _split(q, sizes))]
    r0, t0, j0 = states[0]
    rows, residual = [], []
    offsets = np.cumsum([0] + sizes)
    for k in range(1, len(legs)):
        rk, tk, jk = states[k]
        re = rk @ r0.T
        te = tk - re @ t0
        w = 0.5 * np.array([re[2, 1] - re[1, 2], re[0, 2] - re[2, 0], re[1, 0] - re[0, 1]])
        residual.append(np.concatenate([w, te]))
        block = np.zeros((6, offsets[-1]))
        block[:, offsets[0]:offsets[1]] = -j0
        block[:, offsets[k]:offsets[k + 1]] = jk
        rows.append(block)
    return np.concatenate(residual), np.vstack(rows), j0


def _numbers(legs, q):
    _, matrix, j0 = _closure(legs, q)
    kernel = _null_space(matrix)
    if kernel.shape[1] == 0:
        return 0, 0, 0
    twists = j0 @ kernel[:len(legs[0])]
    return kernel.shape[1], _rank(twists), _rank(twists[:3])


def home_dof(mechanism) -> int:
    """First-order mobility at the home pose: never less than the full-cycle DOF."""
    legs = [_as_float(leg) for leg in mechanism]
    return _numbers(legs, np.zeros(sum(len(leg) for leg in legs)))[0]


def _newton(legs, q):
    for _ in range(40):
        residual, matrix, _ = _closure(legs, q)
        if np.linalg.norm(residual) < _NEWTON_TOLERANCE:
            return q
        q = q - np.linalg.lstsq(matrix, residual, rcond=None)[0]
    return None


def _lines(legs, q):
    """Every joint's current (kind, unit direction, point) per leg at the joint values q."""
    out = []
    for leg, x in zip(legs, _split(q, [len(leg) for leg in legs])):
        rot, trans, now = np.eye(3), np.zeros(3), []
        for (kind, s, p), value in zip(leg, x):
            now.append((kind, rot @ s, None if p is None else rot @ p + trans))
            r = _rotation(s, value) if kind == "R" else np.eye(3)
            step_t = p - r @ p if kind == "R" else s * value
            trans, rot = rot @ step_t + trans, rot @ r
        out.append(now)
    return out


def atoms_at(lines, atoms):
    """The atoms of ``atoms`` (see ``geometry``) that hold on the joint lines of a pose."""
    tol = RANK_TOLERANCE * 1e2
    kept = set()
    for atom in atoms:
        kind, i = atom[0], atom[1]
        if kind in ("par", "perp", "meet", "coax"):
            j = atom[2]
            ok = True
            for leg in lines:
                (_, si, pi), (_, sj, pj) = leg[i], leg[j]
                c = _cross(si, sj)
                if kind == "par":
                    ok &= np.linalg.norm(c) < tol
                elif kind == "perp":
                    ok &= abs(si @ sj) < tol
                elif kind == "meet":
                    ok &= abs((pj - pi) @ c) < tol * max(1.0, np.linalg.norm(pj - pi))
                else:
                    ok &= np.linalg.norm(_cross(pj - pi, si)) < tol * \
                        max(1.0, np.linalg.norm(pj - pi))
        elif kind in ("pard", "perpd"):
            s = np.linalg.svd(np.array([leg[i][1] for leg in lines]), compute_uv=False)
            s = np.concatenate([s, np.zeros(3)])
            ok = (s[1] if kind == "pard" else s[2]) < tol * s[0]
        else:  # a common point of every leg's line i: least squares on (x − p) × s = 0
            rows, rhs = [], []
            for leg in lines:
                _, s, p = leg[i]
                k = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
                rows.append(-k)      # x × s = −[s]× x
                rhs.append(_cross(p, s))
            a, y = np.vstack(rows), np.concatenate(rhs)
            x = np.linalg.lstsq(a, y, rcond=None)[0]
            ok = np.linalg.norm(a @ x - y) < tol * max(1.0, np.linalg.norm(y))
        if ok:
            kept.add(atom)
    return frozenset(kept)


def _walk(legs, rng):
    q = np.zeros(sum(len(leg) for leg in legs))
    moved = False
    for _ in range(_STEPS):
        _, matrix, _ = _closure(legs, q)
        kernel = _null_space(matrix)
        if kernel.shape[1] == 0:
            break
        for h in (_STEP, _STEP / 4, _STEP / 16):
            direction = kernel @ rng.normal(size=kernel.shape[1])
            target = q + h * direction / np.linalg.norm(direction)
            q_new = _newton(legs, target)
            if q_new is not None and np.linalg.norm(q_new - q) > 0.1 * h:
                q, moved = q_new, True
                break
        else:
            break
    dof, dim, rot = _numbers(legs, q) if moved else (0, 0, 0)
    return dof, dim, rot, moved, q


def leg_singular_at_home(mechanism) -> bool:
    """Whether some leg's joint screws are dependent at the home pose."""
    for leg in mechanism:
        legf = _as_float(leg)
        if _rank(_leg_state(legf, np.zeros(len(legf)))[2]) < len(legf):
            return True
    return False


def finite_motion(mechanism, seed: int = 0, atoms=frozenset()) -> Verdict:
    """The full-cycle verdict of a mechanism (a tuple of legs), from two random walks.

    A mechanism that cannot leave its home pose (mobile to first order only) has DOF 0.
    ``kept`` holds the atoms of ``atoms`` that still hold at both poses reached.
    """
    legs = [_as_float(leg) for leg in mechanism]
    first = _walk(legs, np.random.default_rng(seed))
    second = _walk(legs, np.random.default_rng(seed + 7919))
    kept = atoms_at(_lines(legs, first[4]), atoms) & atoms_at(_lines(legs, second[4]), atoms)
    return Verdict(first[0], first[1], first[2], first[:4] == second[:4], first[3], kept)
