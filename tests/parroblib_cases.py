"""Parallel mechanisms built from the vendored parroblib extract (tests/data/parroblib).

Our own construction of each PM from the database's raw rows, as the extract's
README reads them (SchapplM/robsynth-parroblib with the leg chains of
robsynth-serroblib):

* a leg is the modified-DH chain ``T(j−1,j) = Rz(β) Tz(b) Rx(α) Tx(a) Rz(θ) Tz(d)``
  (an R joint moves θ, a P joint moves d), placed by the base coupling
  ``G`` and ending in the end-effector rotation ``eulxyz(φ_NE)`` (ignored
  when the leg has more than one rotational DOF);
* symbolic lengths are free design parameters (random, seeded by the PM's
  name), ``a1 = d1 = 0``; free angles follow the angle code (``p`` 0,
  ``o`` 90°, ``b`` 0 or 90°, ``a`` free);
* leg ``i`` is coupled to the platform at ``rotz(β_i)·[r_P, 0, 0]`` with the
  orientation of the platform coupling ``P`` (robotics-toolbox
  ``align_platform_coupling.m``, ``align_base_coupling.m``);
* the pose is found by Gauss–Newton on all joint values and the platform
  pose together, from a random start: a generic pose of the assembled PM,
  closed to 1e-12 or better, written as floats (so relations between legs
  hold only to rounding, as in any float-built file).
"""

from __future__ import annotations

import csv
import hashlib
import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from gapoc.mechanism import Branch, Joint, Mechanism

DATA = Path(__file__).resolve().parent / "data" / "parroblib"

#: couplings this construction reproduces (P7 needs the toolbox's inverse kinematics)
BASE_METHODS = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}
PLATFORM_METHODS = {1, 2, 3, 4, 5, 6, 8, 9, 10}
#: couplings placing the legs in pairs (6 legs, three pairs)
_PAIRED_BASE, _PAIRED_PLATFORM = {5, 6, 7, 8}, {4, 5, 6}


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _eulxyz(phi):
    return _rx(phi[0]) @ _ry(phi[1]) @ _rz(phi[2])


def _frame(r, t=(0.0, 0.0, 0.0)):
    out = np.eye(4)
    out[:3, :3] = r
    out[:3, 3] = t
    return out


def _number(text):
    """A numeric MDH entry (``0``, ``pi/2``, ``-pi``) or None for a symbol."""
    text = text.strip()
    sign = -1.0 if text.startswith("-") else 1.0
    body = text.lstrip("-")
    if body == "pi":
        return sign * math.pi
    if body.startswith("pi/"):
        return sign * math.pi / float(body[3:])
    try:
        return sign * float(body)
    except ValueError:
        return None


@dataclass(frozen=True)
class LegRow:
    name: str
    joints: tuple        # per joint: (type, beta, b, alpha, a, theta, d, offset) as text
    phi_ne: tuple        # text
    rotational_dof: int


@dataclass(frozen=True)
class Case:
    pm: str
    type: str
    leg: str
    n_legs: int
    base: int
    platform: int
    angle_params: tuple
    angle_code: str
    min_rank_loss: int


def read_legs(path=DATA / "legs.csv") -> dict:
    legs = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#") or line.startswith("file;"):
            continue
        fields = line.split(";")
        name = fields[1]
        n = int(name[1])
        joints = tuple(tuple(fields[2 + 8 * j: 10 + 8 * j]) for j in range(n))
        rest = fields[2 + 8 * n:]
        legs[name] = LegRow(name, joints, tuple(rest[:3]),
                            sum(int(x) for x in rest[6:9]))
    return legs


def read_cases(path=DATA / "pm_cases.csv") -> list:
    rows = []
    with path.open(encoding="utf-8") as handle:
        lines = [line for line in handle if not line.startswith("#")]
    for row in csv.DictReader(lines, delimiter=";"):
        if row["leg_in_serroblib"] != "1":
            continue
        params = tuple(p for p in row["angle_params"].split(",")
                       if p.startswith(("theta", "alpha")))
        rows.append(Case(row["pm"], row["type"], row["leg"], int(row["n_legs"]),
                         int(row["G"]), int(row["P"]), params, row["angle_code"],
                         int(row["min_rank_loss"])))
    return rows


def case_key(case: Case) -> str:
    return f"{case.pm}:{case.angle_code or '-'}"


def _rng(case: Case, attempt: int):
    digest = hashlib.sha256(f"{case_key(case)}#{attempt}".encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:8], "little"))


def _design(case: Case, leg: LegRow, rng):
    """Values of every symbol of the leg's MDH rows except the joint variables."""
    values = {}
    # one code letter per free angle, the alphas first, then the thetas (the
    # extract's README: the other order contradicts the joint groups)
    ordered = [p for p in case.angle_params if p.startswith("alpha")] + \
        [p for p in case.angle_params if p.startswith("theta")]
    codes = dict(zip(ordered, case.angle_code))
    for j, joint in enumerate(leg.joints, start=1):
        for field, text in zip(("beta", "b", "alpha", "a", "theta", "d", "offset"), joint[1:]):
            text = text.strip()
            if _number(text) is not None or text.startswith("q") or text in values:
                continue
            if text.startswith(("theta", "alpha", "beta")):
                code = codes.get(text, "a")
                values[text] = {"p": 0.0, "o": math.pi / 2}.get(
                    code, rng.choice([0.0, math.pi / 2]) if code == "b"
                    else rng.uniform(0.3, 1.3))
            elif text in ("a1", "d1"):
                values[text] = 0.0
            else:
                values[text] = rng.uniform(0.3, 0.9) * rng.choice([-1, 1])
    return values


def _placement(paired, i, n, radius, gap):
    """Angle β and position of coupling ``i``: on a circle, or in three pairs."""
    if not paired:
        beta = 2 * math.pi * i / n
        return beta, _rz(beta) @ np.array([radius, 0.0, 0.0])
    pair, member = divmod(i, 2)
    beta = 2 * math.pi / 3 * pair
    side = gap / 2 * (-1) ** (member + 1)
    return beta, _rz(beta) @ np.array([radius, side, 0.0])


def _circle_rotation(method, beta):
    """Couplings 1-3 of base and platform alike: z vertical, tangential, radial."""
    if method == 1:
        return _rz(math.pi / 2 + beta)
    if method == 2:
        return _eulxyz((-math.pi / 2, -beta, -math.pi / 2))
    return _eulxyz((-math.pi / 2, -math.pi / 2 - beta, 0.0))


def _base_rotation(method, beta, cone):
    method = method - 4 if method in _PAIRED_BASE else method
    if method in (1, 2, 3):
        return _circle_rotation(method, beta)
    if method == 4:
        return _rz(math.pi / 2 + beta) @ _rx(-cone)
    if method == 9:
        return _eulxyz((math.pi / 2, 0.0, math.pi / 2))
    if method == 10:
        return np.eye(3)
    raise ValueError(f"base coupling G{method} is not reconstructed")


def _platform_rotation(method, beta, angle):
    method = method - 3 if method in _PAIRED_PLATFORM else method
    if method in (1, 2, 3):
        return _circle_rotation(method, beta)
    if method == 8:
        return _ry(math.pi / 2) @ _rx(angle)
    if method == 9:
        return _rx(-math.pi / 2) @ _ry(-math.pi / 2 - beta) @ _rx(-angle)
    if method == 10:
        return _rx(-math.pi / 2) @ _ry(-beta) @ _rz(-math.pi / 2) @ _ry(-angle)
    raise ValueError(f"platform coupling P{method} is not reconstructed")


class _Leg:
    """Forward kinematics of one leg: joint frames in the base frame."""

    def __init__(self, row: LegRow, values, base):
        self.base = base
        self.kinds = [j[0] for j in row.joints]
        self.params = []
        for joint in row.joints:
            entries = [_number(t) if _number(t) is not None else values.get(t.strip())
                       for t in joint[1:]]
            self.params.append(entries)   # None marks the joint variable
        phi = [_number(t) or 0.0 for t in row.phi_ne]
        self.end = _frame(_eulxyz(phi)) if row.rotational_dof <= 1 else np.eye(4)

    def frames(self, q):
        out, t = [], self.base.copy()
        for kind, (beta, b, alpha, a, theta, d, offset), value in zip(self.kinds, self.params, q):
            offset = offset or 0.0
            theta = value + offset if kind == "R" else theta
            d = value + offset if kind == "P" else d
            t = t @ _frame(_rz(beta)) @ _frame(np.eye(3), (0, 0, b)) @ _frame(_rx(alpha)) \
                @ _frame(np.eye(3), (a, 0, 0)) @ _frame(_rz(theta)) @ _frame(np.eye(3), (0, 0, d))
            out.append(t)
        return out

    def end_frame(self, q):
        return self.frames(q)[-1] @ self.end


def _rotation_vector(r):
    cos = np.clip((np.trace(r) - 1) / 2, -1.0, 1.0)
    angle = math.acos(cos)
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return skew / 2 if angle < 1e-8 else skew * angle / (2 * math.sin(angle))


def _rodrigues(w):
    angle = np.linalg.norm(w)
    if angle < 1e-15:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


class AssemblyError(RuntimeError):
    """No closed pose was found for a case (reported, never hidden)."""


@dataclass(frozen=True)
class Built:
    mechanism: Mechanism
    residual: float


def build_case(case: Case, legs: dict, attempts: int = 10) -> Built:
    """The PM of a case at a generic closed pose, as a gapoc mechanism."""
    if case.base not in BASE_METHODS or case.platform not in PLATFORM_METHODS:
        raise AssemblyError(f"coupling G{case.base}/P{case.platform} is not reconstructed")
    row = legs[case.leg]
    last = None
    for attempt in range(attempts):
        rng = _rng(case, attempt)
        try:
            return _assemble(case, row, rng)
        except AssemblyError as error:
            last = error
    raise last


def _assemble(case, row, rng):
    n = case.n_legs
    r_base, r_platform = rng.uniform(0.8, 1.2), rng.uniform(0.3, 0.6)
    cone, tilt = rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.8)
    values = _design(case, row, rng)
    legs, targets = [], []
    gap_base, gap_platform = rng.uniform(0.2, 0.4), rng.uniform(0.1, 0.2)
    for i in range(n):
        beta, place = _placement(case.base in _PAIRED_BASE, i, n, r_base, gap_base)
        legs.append(_Leg(row, values, _frame(_base_rotation(case.base, beta, cone), place)))
        beta, place = _placement(case.platform in _PAIRED_PLATFORM, i, n, r_platform,
                                 gap_platform)
        targets.append(_frame(_platform_rotation(case.platform, beta, tilt), place))
    sizes = [len(row.joints)] * n
    offsets = np.cumsum([0] + sizes)
    # the platform keeps the base orientation (the database's reference, x_E with φ = 0);
    # its position is free
    x = np.concatenate([rng.uniform(-1.2, 1.2, offsets[-1]), rng.normal(0, 0.2, 2),
                        [rng.uniform(0.5, 1.0)]])
    damping = 1e-3
    f, jac = _closure(legs, targets, offsets, x)
    for _ in range(200):
        if np.linalg.norm(f) < 1e-14:
            break
        # Levenberg–Marquardt: damped steps far away, Gauss–Newton near the solution
        normal = jac.T @ jac
        delta = np.linalg.solve(normal + damping * np.eye(x.size), -jac.T @ f)
        trial_f, trial_jac = _closure(legs, targets, offsets, x + delta)
        if np.linalg.norm(trial_f) < np.linalg.norm(f):
            x, f, jac = x + delta, trial_f, trial_jac
            damping = max(damping / 5, 1e-15)
        else:
            damping *= 4
            if damping > 1e8:
                break
    if 1e-14 <= np.linalg.norm(f) < 1e-6:
        for _ in range(10):
            delta, *_ = np.linalg.lstsq(jac, -f, rcond=None)
            x = x + delta
            f, jac = _closure(legs, targets, offsets, x)
    final = float(np.linalg.norm(_closure(legs, targets, offsets, x)[0]))
    if final > 1e-12:
        raise AssemblyError(f"{case_key(case)}: closure residual {final:.1e}")
    return Built(_mechanism(case, legs, x, offsets), final)


def _closure(legs, targets, offsets, x):
    """Loop errors (rotation vector, position) of every leg and their Jacobian."""
    position = x[-3:]
    parts = []
    jac = np.zeros((6 * len(legs), x.size))
    for i, leg in enumerate(legs):
        q = x[offsets[i]:offsets[i + 1]]
        frames = leg.frames(q)
        end = frames[-1] @ leg.end
        goal_r, goal_p = targets[i][:3, :3], position + targets[i][:3, 3]
        parts.append(_rotation_vector(goal_r @ end[:3, :3].T))
        parts.append(end[:3, 3] - goal_p)
        rows = slice(6 * i, 6 * i + 6)
        for k, (kind, frame) in enumerate(zip(leg.kinds, frames)):
            z, o = frame[:3, 2], frame[:3, 3]
            column = np.concatenate([-z, np.cross(z, end[:3, 3] - o)]) if kind == "R" \
                else np.concatenate([np.zeros(3), z])
            jac[rows, offsets[i] + k] = column
        jac[6 * i + 3:6 * i + 6, -3:] = -np.eye(3)
    return np.concatenate(parts), jac


def _mechanism(case, legs, x, offsets):
    branches = []
    for i, leg in enumerate(legs):
        joints = []
        for j, (kind, frame) in enumerate(zip(leg.kinds, leg.frames(x[offsets[i]:offsets[i + 1]])),
                                          start=1):
            axis = tuple(Fraction(float(v)) for v in frame[:3, 2])
            point = tuple(Fraction(float(v)) for v in frame[:3, 3])
            name = f"{kind}{i + 1}.{j}"
            joints.append(Joint(kind, name, axis=axis) if kind == "P"
                          else Joint("R", name, axis=axis, point=point))
        branches.append(Branch(f"leg {i + 1}", tuple(joints)))
    return Mechanism(case_key(case), tuple(branches))
