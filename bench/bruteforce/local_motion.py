"""The dimension of a mechanism's real motion near a pose, from finite steps.

:func:`motion.finite_motion` reads first-order numbers (the kernel of the loop-closure
Jacobian) at a pose reached by a random walk.  That is the real motion only where the
pose is a smooth point of the configuration set.  A mechanism that is *shaky* at every
pose of its motion (a U asked to turn about a third direction in the plane of its axes,
which it does to first order only) shows more freedom at first order than it has.

This module reads the motion itself: from the walk's pose, steps of length :data:`STEP`
along random first-order directions are projected back onto loop closure by Newton's
method.  A direction the mechanism can really follow survives the projection (the step
keeps about its length); one it follows to first order only shrinks to the Newton
tolerance.  The number of surviving directions (singular values of the projected steps
above :data:`SURVIVES` times the step) is the real DOF.  Where it equals the kernel's
dimension the pose is a smooth point and the first-order numbers are the real motion's;
where it is lower they are not.

It is a second reading, used by ``compare.py`` to audit the families the synthesiser has
no row for; the enumeration itself (and its cache) is unchanged.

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

import numpy as np

import geometry
import motion

__all__ = ["STEP", "SURVIVES", "local_dof", "redraw", "real_verdict"]

#: the length of a probing step in joint space
STEP = 1e-3
#: a projected step counts when a singular value of the steps, divided by STEP, is above
#: this: one followed to first order only leaves about sqrt(Newton tolerance) / STEP ≈ 3e-3,
#: a real one about 1
SURVIVES = 0.1


def local_dof(mechanism, seed: int = 0):
    """``(real DOF, first-order DOF)`` near a generic pose of ``mechanism`` (a tuple of
    legs as in :mod:`motion`): the pose of :func:`motion.finite_motion`'s first walk
    (same seed); ``(0, 0)`` when the walk cannot move."""
    legs = [motion._as_float(leg) for leg in mechanism]
    *_, moved, q = motion._walk(legs, np.random.default_rng(seed))
    if not moved:
        return 0, 0
    _, matrix, _ = motion._closure(legs, q)
    kernel = motion._null_space(matrix)
    probe = np.random.default_rng(seed + 104729)
    steps = []
    for _ in range(kernel.shape[1] + 4):
        direction = kernel @ probe.normal(size=kernel.shape[1])
        q_new = motion._newton(legs, q + STEP * direction / np.linalg.norm(direction))
        if q_new is not None:
            steps.append((q_new - q) / STEP)
    if not steps:
        return 0, kernel.shape[1]
    values = np.linalg.svd(np.array(steps), compute_uv=False)
    return int(np.sum(values > SURVIVES)), kernel.shape[1]


def redraw(row, n_legs: int):
    """The instance an enumeration row was judged on (its leg type, assembly and seed),
    found again from its word and stated atoms; None when no leg type states them."""
    atoms = frozenset(tuple(a) for a in row["atoms"])
    word = tuple(row["word"])
    for leg in geometry.leg_types(len(word), len(word)):
        if leg.word != word:
            continue
        for assembly in geometry.assemblies(leg):
            if geometry.stated_atoms(leg, assembly) == atoms:
                return geometry.draw_mechanism(leg, assembly, n_legs, row["seed"])
    return None


def real_verdict(row, n_legs: int) -> str:
    """``"smooth"`` when the real DOF of an enumeration row's instance is its first-order
    DOF (its first-order numbers are the real motion's), else ``"first order only: real
    DOF k of m"``; ``"not redrawn"`` when its instance cannot be found again."""
    mechanism = redraw(row, n_legs)
    if mechanism is None:
        return "not redrawn"
    real, first = local_dof(mechanism, seed=row["seed"])
    return "smooth" if real == first else f"first order only: real DOF {real} of {first}"
