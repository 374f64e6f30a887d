"""The batched loop kinematics (:mod:`gapoc.loop_kinematics`) against the per-joint formula.

The reference below moves one joint after another, branch by branch, as
:mod:`gapoc.motion` did before the batched pass: every joint's own motion
``(R, t)`` composed after the joints before it.  On random mechanisms (R, P, H
and Pa joints, legs of different lengths) and random joint values the two give
the same joints, platform motions, twists, loop residuals and Jacobians to
the last bit (the same products in the same order), and the Jacobian is that
of the residual by central differences.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gapoc.analysis import choose_reference_point, mechanism_size
from gapoc.loop_kinematics import (joint_layout, joint_motions, joint_twists, loop_jacobian,
                                   loop_residual, rotation_logs)
from gapoc.mechanism import branch_pairs
from gapoc.mechanism_file import load_mechanism
from gapoc.motion import (close_loops, closure_jacobian, closure_residual, float_pose,
                          move_parallel, pose_twists)

# the shared examples beside the checkout, or the copy vendored for a plain checkout
EXAMPLES = next(folder for folder in (Path(__file__).resolve().parents[2] / "shared" / "examples",
                                      Path(__file__).resolve().parent / "data" / "examples")
                if (folder / "delta-RRPaR.json").is_file())


def _skew(axis):
    return np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])


def _turn(axis, angle):
    k = _skew(axis)
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def _reference_branch(entries, angles):
    """Per joint (kind, direction, place, pitch), then the branch's (R, t): one joint at a time."""
    rot, trans, current = np.eye(3), np.zeros(3), []
    for (kind, direction, extra, pitch, *_), angle in zip(entries, angles):
        if kind == "P":
            current.append((kind, rot @ direction, None, 0.0))
            own_r, own_t = np.eye(3), angle * direction
        elif kind == "Pa":
            turned = _turn(direction, angle) @ extra
            current.append((kind, rot @ direction, rot @ turned, 0.0))
            own_r, own_t = np.eye(3), turned - extra
        else:
            current.append((kind, rot @ direction, rot @ extra + trans, pitch))
            own_r = _turn(direction, angle)
            own_t = extra - own_r @ extra + (pitch * angle * direction if kind == "H" else 0)
        trans, rot = rot @ own_t + trans, rot @ own_r
    return current, rot, trans


def _reference_twists(current, origin):
    rows = np.zeros((len(current), 6))
    for row, (kind, d, place, pitch) in zip(rows, current):
        if kind == "P":
            row[3:] = d
        elif kind == "Pa":
            row[3:] = np.cross(d, place)
        else:
            row[:3] = d
            row[3:] = np.cross(place - origin, d) + pitch * d
    return rows


def _reference_log(r):
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))
    skew = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return skew / 2 if angle < 1e-8 else skew * angle / (2 * np.sin(angle))


def _random_home(rng, branches):
    home = []
    for _ in range(branches):
        entries = []
        for _ in range(int(rng.integers(1, 7))):
            kind = str(rng.choice(["R", "R", "P", "H", "Pa"]))
            axis = rng.standard_normal(3)
            axis /= np.linalg.norm(axis)
            extra = None if kind == "P" else rng.standard_normal(3)
            entries.append((kind, axis, extra, float(rng.normal()) if kind == "H" else 0.0))
        home.append(tuple(entries))
    return tuple(home)


CASES = [(seed, branches) for seed in range(40) for branches in (2, 3, 4)]


@pytest.mark.parametrize("seed,branches", CASES)
def test_every_joint_moves_as_one_joint_after_another(seed, branches):
    rng = np.random.default_rng(seed)
    home = _random_home(rng, branches)
    angles = [rng.uniform(-2, 2, len(b)) for b in home]
    layout = joint_layout(home)
    state = joint_motions(layout, np.concatenate(angles))
    reference = [_reference_branch(e, a) for e, a in zip(home, angles)]
    flat = [joint for current, _, _ in reference for joint in current]
    # the same products in the same order: the same numbers, to the last bit
    assert np.array_equal(state.direction, [j[1] for j in flat])
    for row, joint in enumerate(flat):
        if joint[2] is not None:
            assert np.array_equal(state.place[row], joint[2])
    assert np.array_equal(state.rotation, [r for _, r, _ in reference])
    assert np.array_equal(state.translation, [t for _, _, t in reference])
    origin = reference[0][2]
    twists = np.vstack([_reference_twists(current, origin) for current, _, _ in reference])
    assert np.array_equal(joint_twists(layout, state), twists)
    r1, t1 = reference[0][1], reference[0][2]
    residual = np.concatenate([np.concatenate([_reference_log(r1 @ rb.T), t1 - tb])
                               for _, rb, tb in reference[1:]])
    assert np.array_equal(loop_residual(state), residual)


def _differences(layout, flat, h=1e-6):
    columns = []
    for column in range(len(flat)):
        step = np.zeros(len(flat))
        step[column] = h
        columns.append((loop_residual(joint_motions(layout, flat + step))
                        - loop_residual(joint_motions(layout, flat - step))) / (2 * h))
    return np.array(columns).T


@pytest.mark.parametrize("seed,branches", CASES[::5])
def test_the_jacobian_is_the_residuals_by_central_differences(seed, branches):
    """Off the closed loops the translation rows (each branch's twists at its own moved
    o′); on them (the home pose) every row: there the rotation error's derivative is
    the twists' ω."""
    rng = np.random.default_rng(100 + seed)
    home = _random_home(rng, branches)
    layout = joint_layout(home)
    flat = rng.uniform(-0.3, 0.3, layout.offsets[-1])
    translations = np.arange(6 * (branches - 1)) % 6 >= 3
    jacobian = loop_jacobian(layout, joint_motions(layout, flat))
    assert np.allclose(jacobian[translations], _differences(layout, flat)[translations],
                       atol=1e-6)
    closed = np.zeros(layout.offsets[-1])
    assert np.allclose(loop_jacobian(layout, joint_motions(layout, closed)),
                       _differences(layout, closed), atol=1e-6)


def test_rotation_logs_of_small_and_large_turns():
    rng = np.random.default_rng(7)
    axes = rng.standard_normal((30, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    angles = np.concatenate([[0.0, 1e-10, 1e-7], rng.uniform(0, 3.1, 27)])
    matrices = np.array([_turn(a, t) for a, t in zip(axes, angles)])
    assert np.allclose(rotation_logs(matrices), axes * angles[:, None], atol=1e-9)
    assert np.allclose(rotation_logs(matrices), [_reference_log(m) for m in matrices],
                       atol=1e-15)


@pytest.mark.parametrize("name", ["delta-RRPaR.json", "3-UPU-translational.json",
                                  "3-RPS.json", "sarrus.json"])
def test_a_walk_of_a_published_mechanism_stays_on_closed_loops(name):
    mechanism = load_mechanism(EXAMPLES / name)
    o = choose_reference_point(mechanism)
    mechanism = mechanism.with_reference_point(o)
    pose = float_pose([branch_pairs(b) for b in mechanism.branches], o,
                      float(mechanism_size(mechanism, o)))
    moved, walked = move_parallel(pose)
    assert walked and np.linalg.norm(closure_residual(moved)) < 1e-12
    twists = np.vstack([rows for rows, _, _ in pose_twists(moved)])
    jacobian = closure_jacobian(moved)
    first = len(moved.angles[0])
    # on closed loops every branch measures at the same o′: the Jacobian's blocks are the twists
    assert np.allclose(jacobian[:6, :first], twists[:first].T, atol=1e-12)
    disturbed = type(moved)(moved.home, tuple(a + 0.01 for a in moved.angles), moved.scale)
    closed = close_loops(disturbed)
    assert np.linalg.norm(closure_residual(closed)) < 1e-12


def test_a_layout_is_kept_for_its_own_home_only():
    """The walks lay a home out once; another home, even one equal to it, gets its own."""
    from gapoc import motion

    rng = np.random.default_rng(3)
    homes = [_random_home(rng, 3) for _ in range(motion._LAYOUTS_KEPT + 4)]
    layouts = [motion._layout(home) for home in homes]
    assert motion._layout(homes[-1]) is layouts[-1]
    copy = tuple(tuple(branch) for branch in homes[-1])
    assert copy is not homes[-1] and motion._layout(copy) is not layouts[-1]
    assert len(motion._LAYOUTS) <= motion._LAYOUTS_KEPT
    again = motion._layout(homes[0])        # dropped by then: laid out afresh, the same arrays
    assert np.array_equal(again.k, layouts[0].k) and again.slots.tolist() == \
        layouts[0].slots.tolist()
