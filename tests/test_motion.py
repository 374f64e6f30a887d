"""Finite motion (gapoc.motion): exact rational moves of serial chains, loop closure of PMs."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np
import pytest

from gapoc.errors import GapocError, MotionError
from gapoc.exact import cross, dot, is_zero, rational, sub
from gapoc.mechanism import Branch, Joint, branch_pairs
from gapoc.mechanism_file import parse_mechanism
from gapoc.motion import (MOTION_SEED, cayley_rotation, close_loops, closure_jacobian,
                          closure_residual, float_pose, move_parallel, move_serial_exactly,
                          pose_twists)
from gapoc.analysis import mechanism_size


def _matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def _transpose(a):
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def _det(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def _random_w(seed):
    rng = random.Random(seed)
    return tuple(Fraction(rng.randint(-9, 9), rng.randint(1, 7)) for _ in range(3))


IDENTITY = tuple(tuple(Fraction(int(i == j)) for j in range(3)) for i in range(3))


@pytest.mark.parametrize("w", [_random_w(s) for s in range(25)] + [(0, 0, 0), (0, 0, 1)])
def test_cayley_rotation_is_exactly_a_rotation(w):
    m = cayley_rotation(w)
    assert all(isinstance(x, Fraction) for row in m for x in row)
    assert _matmul(m, _transpose(m)) == IDENTITY
    assert _det(m) == 1
    w = tuple(map(Fraction, w))
    # it turns about w by 2·atan|w|: w is fixed and tr = 1 + 2 cos(angle)
    assert tuple(sum(m[i][j] * w[j] for j in range(3)) for i in range(3)) == w
    n2 = dot(w, w)
    assert m[0][0] + m[1][1] + m[2][2] == 1 + 2 * (1 - n2) / (1 + n2)


def R(name, axis, point):
    return Joint("R", name, axis=tuple(map(rational, axis)), point=tuple(map(rational, point)))


def P(name, axis):
    return Joint("P", name, axis=tuple(map(rational, axis)))


Z = (0, 0, 1)
CHAIN = Branch("chain", (
    R("R1", Z, (0, 0, 0)), R("R2", Z, (2, 1, 0)), R("R3", Z, (3, -1, 1)),   # R∥R∥R
    P("P4", (1, 2, 0)),
    Joint("U", "U5", axes=((1, 0, 0), (0, 1, 2)), point=(4, 4, 4)),
    Joint("H", "H6", axis=(1, 1, 0), point=(0, 5, 1), pitch=Fraction(1, 3)),
    Joint("Pa", "Pa7", axis=(0, 0, 1), crank=(2, 1, 0)),
    Joint("S", "S8", point=(1, -2, 6)),
    R("R9", (2, -1, 1), (1, -2, 6)),                                      # through the S centre
))
REFERENCE = (Fraction(5), Fraction(-1, 2), Fraction(3))


@pytest.mark.parametrize("seed", [MOTION_SEED, 1, 2, 3])
def test_exact_serial_move_keeps_the_relations_the_motion_keeps(seed):
    pairs = branch_pairs(CHAIN)
    moved, o = move_serial_exactly(pairs, REFERENCE, seed=seed)
    assert len(moved) == len(pairs)
    by_label = {p.label: p for p in moved}
    values = [x for p in moved for v in (p.direction, p.point or (), p.crank or ()) for x in v]
    assert all(isinstance(x, Fraction) for x in values + list(o))
    # the base joint does not move; the output does
    assert moved[0].direction == pairs[0].direction and moved[0].point == pairs[0].point
    assert o != REFERENCE
    # parallel axes of the R∥R∥R group stay parallel
    assert is_zero(cross(by_label["R1"].direction, by_label["R2"].direction))
    assert is_zero(cross(by_label["R1"].direction, by_label["R3"].direction))
    # the U axes stay concurrent, the S axes and R9 meet at the S centre
    assert by_label["U5a"].point == by_label["U5b"].point
    centre = by_label["S8x"].point
    assert by_label["S8y"].point == centre == by_label["S8z"].point
    assert is_zero(cross(sub(by_label["R9"].point, centre), by_label["R9"].direction))
    # the Pa crank stays perpendicular to its pivots
    assert dot(by_label["Pa7"].crank, by_label["Pa7"].direction) == 0


def _link_invariants(a, b):
    """Quantities fixed by the rigid link carrying pairs a and b (both R/H: with points)."""
    return (dot(a.direction, a.direction), dot(b.direction, b.direction),
            dot(a.direction, b.direction),
            dot(a.direction, cross(sub(b.point, a.point), b.direction)))


@pytest.mark.parametrize("seed", [MOTION_SEED, 7])
def test_exact_serial_move_moves_every_link_rigidly(seed):
    """Consecutive axes on one link keep their angle and their mutual moment."""
    pairs = branch_pairs(CHAIN)
    moved, _ = move_serial_exactly(pairs, REFERENCE, seed=seed)
    checked = 0
    for k in range(len(pairs) - 1):
        a, b = pairs[k], pairs[k + 1]
        if a.point is None or b.point is None:
            continue
        assert _link_invariants(moved[k], moved[k + 1]) == _link_invariants(a, b)
        checked += 1
    assert checked >= 6
    # somewhere an axis actually turned
    assert any(not is_zero(cross(m.direction, p.direction)) for m, p in zip(moved, pairs))


def test_exact_serial_move_is_deterministic_and_seeded():
    pairs = branch_pairs(CHAIN)
    assert move_serial_exactly(pairs, REFERENCE) == move_serial_exactly(pairs, REFERENCE)
    assert move_serial_exactly(pairs, REFERENCE, seed=1) != \
        move_serial_exactly(pairs, REFERENCE, seed=2)


def test_exact_serial_move_of_a_stretched_chain_leaves_the_special_pose():
    """Three parallel axes in one plane (a singular pose) are not coplanar after the move."""
    chain = Branch("c", (R("R1", Z, (0, 0, 0)), R("R2", Z, (1, 0, 0)), R("R3", Z, (3, 0, 0))))
    moved, _ = move_serial_exactly(branch_pairs(chain), (5, 0, 0))
    points = [p.point for p in moved]
    normal = cross(sub(points[1], points[0]), Z)
    assert dot(normal, sub(points[2], points[0])) != 0


# -- numerical loop closure of the example parallel mechanisms ---------------------------


def _pose(load_example, name):
    mechanism = parse_mechanism(load_example(name))
    pairs = [branch_pairs(b) for b in mechanism.branches]
    o = mechanism.reference_point
    return float_pose(pairs, o, float(mechanism_size(mechanism, o)))


def test_example_parallel_mechanisms_stay_closed_after_finite_motion(load_example,
                                                                     parallel_example_name):
    pose = _pose(load_example, parallel_example_name)
    assert np.linalg.norm(closure_residual(pose)) < 1e-12       # the file's pose is closed
    moved, did_move = move_parallel(pose)
    assert did_move
    assert np.linalg.norm(closure_residual(moved)) < 1e-10
    travelled = np.linalg.norm(np.concatenate(moved.angles))
    assert travelled > 0.1
    # every branch carries the platform to the same place
    states = pose_twists(moved)
    first_rotation, first_translation = states[0][2]
    for _, _, (rotation, translation) in states[1:]:
        assert np.allclose(rotation, first_rotation, atol=1e-10)
        assert np.allclose(translation, first_translation, atol=1e-10)
        assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)


def test_closure_jacobian_is_the_derivative_of_the_residual(load_example,
                                                            parallel_example_name):
    pose, _ = move_parallel(_pose(load_example, parallel_example_name), steps=1)
    jacobian = closure_jacobian(pose)
    flat = np.concatenate(pose.angles)
    sizes = np.cumsum([len(a) for a in pose.angles])[:-1]
    h = 1e-6
    numeric = np.zeros_like(jacobian)
    for k in range(flat.size):
        step = np.zeros(flat.size)
        step[k] = h
        plus = type(pose)(pose.home, tuple(np.split(flat + step, sizes)), pose.scale)
        minus = type(pose)(pose.home, tuple(np.split(flat - step, sizes)), pose.scale)
        numeric[:, k] = (closure_residual(plus) - closure_residual(minus)) / (2 * h)
    assert np.allclose(jacobian, numeric, atol=1e-6)


def test_close_loops_returns_to_a_closed_pose(load_example):
    pose = _pose(load_example, "3-RPS.json")
    rng = np.random.default_rng(3)
    disturbed = type(pose)(pose.home, tuple(a + 0.05 * rng.standard_normal(a.shape)
                                            for a in pose.angles), pose.scale)
    assert np.linalg.norm(closure_residual(disturbed)) > 1e-3
    closed = close_loops(disturbed)
    assert np.linalg.norm(closure_residual(closed)) < 1e-12


@pytest.mark.parametrize("name", ["3-RPS.json", "3-UPU-translational.json", "sarrus.json"])
def test_a_closed_pose_keeps_the_joint_motions_newton_found_there(load_example, name):
    """The state :func:`close_loops` remembers for the pose it returns is the one made
    afresh from that pose's angles, to the last bit, and is read only."""
    from gapoc.loop_kinematics import joint_motions
    from gapoc.motion import _layout, _motions

    pose = _pose(load_example, name)
    rng = np.random.default_rng(5)
    disturbed = type(pose)(pose.home, tuple(a + 0.05 * rng.standard_normal(a.shape)
                                            for a in pose.angles), pose.scale)
    closed = close_loops(disturbed)
    _, kept = _motions(closed)
    fresh = joint_motions(_layout(closed.home), np.concatenate(closed.angles))
    assert all(np.array_equal(a, b) for a, b in zip(kept, fresh))
    assert kept is not fresh and not kept.direction.flags.writeable
    # another pose with the same angles is not the remembered one: made afresh
    twin = type(closed)(closed.home, closed.angles, closed.scale)
    assert _motions(twin)[1] is not kept


def test_move_parallel_is_deterministic(load_example):
    pose = _pose(load_example, "sarrus.json")
    first, _ = move_parallel(pose)
    second, _ = move_parallel(pose)
    assert all(np.array_equal(a, b) for a, b in zip(first.angles, second.angles))


def test_a_rigid_structure_does_not_move(build):
    """Three R∥R bars holding a planar platform: a truss; no finite motion."""
    bar = lambda a, b: [{"type": "R", "axis": [0, 0, 1], "point": a},
                        {"type": "R", "axis": [0, 0, 1], "point": b}]
    mechanism = parse_mechanism(build([bar([0, 0, 0], [1, 3, 0]), bar([5, 0, 0], [4, 3, 0]),
                                       bar([2, -1, 0], [2, 4, 0])], [2, 3, 0]))
    pairs = [branch_pairs(b) for b in mechanism.branches]
    pose = float_pose(pairs, mechanism.reference_point, 5.0)
    moved, did_move = move_parallel(pose)
    assert not did_move
    assert all(np.array_equal(a, b) for a, b in zip(moved.angles, pose.angles))


def test_motion_error_is_a_gapoc_error():
    assert issubclass(MotionError, GapocError) and issubclass(MotionError, RuntimeError)


def test_projection_onto_closure_returns_to_the_loops(load_example):
    """A perturbed closed pose is brought back by Gauss–Newton, and the residual is reported."""
    import numpy as np
    from gapoc.mechanism_file import parse_mechanism
    from gapoc.mechanism import branch_pairs
    from gapoc.motion import closure_residual, float_pose, project_onto_closure
    mechanism = parse_mechanism(load_example("delta-RRPaR.json"))
    pairs = [branch_pairs(b) for b in mechanism.branches]
    pose = float_pose(pairs, mechanism.reference_point, 10.0)
    start = np.concatenate(pose.angles)
    flat, residual = project_onto_closure(pose, start + 1e-2 * np.linspace(-1, 1, start.size))
    assert residual < 1e-12
    sizes = np.cumsum([len(a) for a in pose.angles])[:-1]
    from dataclasses import replace
    closed = replace(pose, angles=tuple(np.split(flat, sizes)))
    assert np.linalg.norm(closure_residual(closed)) == pytest.approx(residual, abs=1e-15)


def test_cross_rows_is_np_cross_bit_for_bit():
    """The float decisions that use :func:`gapoc.motion.cross_rows` get np.cross's very
    numbers: one vector, rows against one vector, rows against rows."""
    import numpy as np

    from gapoc.motion import cross_rows

    rng = np.random.default_rng(3)
    for _ in range(50):
        rows, others, one = rng.normal(size=(5, 3)), rng.normal(size=(5, 3)), rng.normal(size=3)
        for a, b in ((one, rows[0]), (rows, one), (one, rows), (rows, others)):
            assert np.array_equal(cross_rows(a, b), np.cross(a, b))
