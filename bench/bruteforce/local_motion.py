"""The dimension of a mechanism's real motion near a pose, from finite steps.

:func:`motion.finite_motion` reads first-order numbers (the kernel of the loop-closure
Jacobian) at a pose reached by a random walk.  That is the real motion only where the
pose is a smooth point of the configuration set.  A mechanism that is *shaky* at every
pose of its motion (a U asked to turn about a third direction in the plane of its axes,
which it does to first order only) shows more freedom at first order than it has.

This module reads the motion itself: from the walk's pose, steps along random
first-order directions are projected back onto loop closure by Newton's method, at two
lengths (:data:`STEPS`).  Divided by its length, a step keeps a singular value of about
its size along every direction the mechanism really follows, at both lengths; curvature
leaves values proportional to the length, and a direction followed to first order only
leaves a remainder of fixed size (about sqrt(Newton tolerance / c), c the coefficient of
the obstruction), whose value grows tenfold from the longer step to the shorter one.  The
real DOF counts the values above :data:`SURVIVES` at the longer step that keep their size
(a ratio in :data:`KEPT`) at the shorter one.  Where it equals the kernel's dimension the
pose is a smooth point and the first-order numbers are the real motion's; where it is
lower they are not.

It is a second reading, used by ``compare.py``: a row of the enumeration is valid only when
its real DOF is its first-order DOF, and a confirmed gapoc row is read the same way.  The
enumeration itself (and its cache, keyed by its own sources) is unchanged.

Examples
--------
Two planar 3-R legs (axes ∥ z): a smooth pose, the real DOF is the first-order one.

>>> rrr = (("R", (0, 0, 1), (0, 0, 0)), ("R", (0, 0, 1), (3, 1, 0)), ("R", (0, 0, 1), (1, 4, 0)))
>>> local_dof((rrr, (("R", (0, 0, 1), (9, 0, 0)),) + rrr[1:]), seed=0)
(3, 3)

A planar 3-R leg and a P-P leg in its plane: the P-P leg locks the rotation, DOF 2.

>>> pp = (("P", (1, 0, 0), None), ("P", (0, 1, 0), None))
>>> local_dof((rrr, pp), seed=0)
(2, 2)

``tests/test_bruteforce.py`` has a mechanism that is mobile to first order only.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

import geometry
import motion

__all__ = ["STEPS", "SURVIVES", "KEPT", "local_dof", "redraw", "real_verdict"]

#: the two lengths of the probing steps in joint space, longer first
STEPS = (1e-2, 1e-3)
#: a normalised singular value at the longer step counts when it is above this ...
SURVIVES = 0.1
#: ... and its ratio (shorter step / longer step) lies in this range: about 1 for a real
#: direction, about 0.1 for curvature, about 10 for a first-order-only remainder
KEPT = (0.5, 2.0)


def _steps(legs, q, kernel, length, seed):
    probe = np.random.default_rng(seed)
    out = []
    for _ in range(kernel.shape[1] + 4):
        direction = kernel @ probe.normal(size=kernel.shape[1])
        q_new = motion._newton(legs, q + length * direction / np.linalg.norm(direction))
        if q_new is not None:
            out.append((q_new - q) / length)
    return np.linalg.svd(np.array(out), compute_uv=False) if out else np.zeros(0)


def local_dof(mechanism, seed: int = 0):
    """``(real DOF, first-order DOF)`` near a generic pose of ``mechanism`` (a tuple of
    legs as in :mod:`motion`): the pose of :func:`motion.finite_motion`'s first walk
    (same seed); ``(0, 0)`` when the walk cannot move; real DOF None (undecided) when
    Newton brings back fewer probes than the first-order DOF at either length."""
    legs = [motion._as_float(leg) for leg in mechanism]
    *_, moved, q = motion._walk(legs, np.random.default_rng(seed))
    if not moved:
        return 0, 0
    _, matrix, _ = motion._closure(legs, q)
    kernel = motion._null_space(matrix)
    longer, shorter = (_steps(legs, q, kernel, length, seed + 104729) for length in STEPS)
    size = min(longer.size, shorter.size)
    if size < kernel.shape[1]:
        return None, kernel.shape[1]
    real = sum(1 for k in range(size) if longer[k] > SURVIVES and
               KEPT[0] <= shorter[k] / longer[k] <= KEPT[1])
    return real, kernel.shape[1]


@lru_cache(maxsize=None)
def _index(length: int) -> dict:
    """(word, stated atoms) -> (leg type, assembly) for every leg of ``length`` joints."""
    out = {}
    for leg in geometry.leg_types(length, length):
        for assembly in geometry.assemblies(leg):
            out.setdefault((leg.word, geometry.stated_atoms(leg, assembly)), (leg, assembly))
    return out


def redraw(row, n_legs: int):
    """The instance an enumeration row was judged on (its leg type, assembly and seed),
    found again from its word and stated atoms; None when no leg type states them."""
    word = tuple(row["word"])
    found = _index(len(word)).get((word, frozenset(tuple(a) for a in row["atoms"])))
    return None if found is None else geometry.draw_mechanism(*found, n_legs, row["seed"])


def real_verdict(row, n_legs: int) -> str:
    """``"smooth"`` when the real DOF of an enumeration row's instance is its first-order
    DOF (its first-order numbers are the real motion's), else ``"first order only: real
    DOF k of m"``; ``"undecided"`` when Newton does not bring enough probes back, and
    ``"not redrawn"`` when its instance cannot be found again (both kept as valid)."""
    mechanism = redraw(row, n_legs)
    if mechanism is None:
        return "not redrawn"
    real, first = local_dof(mechanism, seed=row["seed"])
    if real is None:
        return "undecided"
    return "smooth" if real == first else f"{FIRST_ORDER_ONLY}: real DOF {real} of {first}"


#: how :func:`real_verdict` (and ``compare.py`` of a gapoc row) begins a first-order-only reading
FIRST_ORDER_ONLY = "first order only"


def is_first_order_only(verdict: str) -> bool:
    """Whether a verdict of :func:`real_verdict` says the motion is first order only.

    >>> is_first_order_only("first order only: real DOF 1 of 3"), is_first_order_only("smooth")
    (True, False)
    """
    return verdict.startswith(FIRST_ORDER_ONLY)
