"""The synthesis vocabulary (issue 8 item 1): right angles between any two classes,
concurrent groups that need not be consecutive, conditional relations decided by
which links rotate, and the planar 2T1R legs that these make possible.
"""

from __future__ import annotations

import random
import sys
from functools import lru_cache
from itertools import combinations
from pathlib import Path

import pytest

from gapoc.exact import cross, dot, is_zero
from gapoc.mechanism import branch_pairs
from gapoc.rules.union import predict_key
from gapoc.synth.branches import _conditional_ok, branch_record, fixed_sides, instance_seed
from gapoc.synth.instances import (build_branch, relations_after_motion,
                                   relations_broken_by_float_motion)
from gapoc.synth.library import build_library
from gapoc.synth.patterns import (direction_order, enumerate_patterns, parse_key, pattern_key,
                                  structure_text, triples_with_common_normal)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache, synthesis  # noqa: E402,F401

PLANAR_LEGS = {  # every P ⊥ the R axis: the classic planar 2T1R legs
    "P-P-R": "P.P.R|0.1.2|0-2,1-2||",
    "P-R-P": "P.R.P|0.1.2|0-1,1-2||",
    "R-P-P": "R.P.P|0.1.2|0-1,0-2||",
}


@lru_cache(maxsize=None)
def keys(max_joints, max_perpendicular=4):
    return tuple(pattern_key(p) for p in enumerate_patterns(max_joints,
                                                            max_perpendicular=max_perpendicular))


@lru_cache(maxsize=None)
def library3():
    return build_library(3, jobs=1)


# --------------------------------------------------------------------------
# the enumeration


def test_enumeration_is_canonical_and_counted():
    four = keys(4)
    assert len(four) == len(set(four)) == 13549
    for key in four[::97]:
        assert pattern_key(parse_key(key)) == key


@pytest.mark.parametrize("key", sorted(PLANAR_LEGS.values()))
def test_planar_legs_exist_and_are_kept(key, synth_cache):
    assert key in keys(3)
    library = library3()
    record = library.records[key]
    assert key in library.kept
    assert record.persistent and record.numbers == (3, 1, 2, 2) == predict_key(key).numbers
    # one right angle fewer is not planar: the translations leave the plane ⊥ R
    pattern = parse_key(key)
    for pair in pattern.perpendicular:
        weaker = pattern_key(type(pattern)(pattern.kinds, pattern.classes,
                                           pattern.perpendicular - {pair}, (), ()))
        assert library.records[weaker].translation_span == 3


def test_right_angles_between_any_two_classes():
    four = set(keys(4))
    assert "R.R.P.R|0.1.2.3|0-1||" in four           # R ⊥ R
    assert "P.R.P|0.1.2|0-2||" in set(keys(3))      # P ⊥ P
    assert "P.R.R.R|0.1.2.3|0-2||" in four           # P1 ⊥ R3, not adjacent
    assert "R.Pa.R.P|0.1.2.3|1-3||" in four          # Pa ⊥ P


def test_a_forced_relation_is_not_a_pattern():
    # two classes ⊥ the same two others would be parallel
    assert direction_order(4, frozenset({(0, 2), (0, 3), (1, 2), (1, 3)})) is None
    assert "R.R.R.R|0.1.2.3|0-2,0-3,1-2,1-3||" not in set(keys(4))
    # four mutually ⊥ classes cannot exist
    assert "P.R.R.R|0.1.2.3|0-1,0-2,0-3,1-2,1-3,2-3||" not in set(keys(4, 6))
    # an orthogonal frame and a class ⊥ three coplanar ones are patterns
    assert "P.R.P|0.1.2|0-1,0-2,1-2||" in set(keys(3))
    assert "R.R.R.P|0.1.2.3|0-3,1-3,2-3||" in set(keys(4))


def test_generic_instances_show_exactly_the_stated_right_angles():
    rng = random.Random(3)
    sample = [k for k in keys(4) if parse_key(k).perpendicular and not parse_key(k).concurrent]
    for key in rng.sample(sample, 150):
        pattern = parse_key(key)
        branch = build_branch(pattern, random.Random(instance_seed(key)))
        assert branch is not None, key
        pairs = branch_pairs(branch)
        for i in range(pattern.size):
            for j in range(i + 1, pattern.size):
                ci, cj = pattern.classes[i], pattern.classes[j]
                assert (ci == cj) == is_zero(cross(pairs[i].direction, pairs[j].direction))
                if ci != cj:
                    stated = tuple(sorted((ci, cj))) in pattern.perpendicular
                    assert stated == (dot(pairs[i].direction, pairs[j].direction) == 0), key
        stated_coplanar = triples_with_common_normal(max(pattern.classes) + 1,
                                                      pattern.perpendicular)
        first = {}
        for i, c in enumerate(pattern.classes):
            first.setdefault(c, pairs[i].direction)
        for triple in combinations(sorted(first), 3):
            a, b, c = (first[t] for t in triple)
            assert (dot(cross(a, b), c) == 0) <= (triple in stated_coplanar), key


def test_concurrent_axes_need_not_be_consecutive():
    four = set(keys(4))
    assert "R.R.R.R|0.1.2.3||0-1-3|" in four        # axes 1, 2, 4 through one point
    assert "R.P.R.R|0.1.2.3||0-2-3|" in four
    assert "P.R.P.R|0.1.2.3|0-1,0-2,0-3|1-3|" in four


# --------------------------------------------------------------------------
# conditional relations: decided by which links rotate


def test_fixed_sides_follow_the_rotations_not_the_prismatic_joints():
    # R∥R-R-R; 4∥1: axes 1, 2 keep their direction to the base, axis 4 to the platform
    assert fixed_sides(parse_key("R.R.R.R|0.0.1.0|||")) == ({0, 1}, {3})
    # a P turns nothing: both ends of P-R-P are fixed to the R's sides
    assert fixed_sides(parse_key("P.R.P|0.1.2|||")) == ({0, 1}, {1, 2})


def test_a_parallel_broken_by_the_leg_and_kept_by_the_platform_is_conditional():
    key = "R.R.R.R|0.0.1.0|||"                      # no P between the parallel axes
    pattern = parse_key(key)
    branch = build_branch(pattern, random.Random(instance_seed(key)))
    assert relations_after_motion(pattern, branch)["parallel"] is False
    record = branch_record(key)
    assert not record.persistent and record.conditional
    assert record.numbers == predict_key(key).numbers


def test_a_right_angle_at_a_distance_is_conditional_by_rotation():
    key = "P.R.R.R|0.1.2.1|0-1||"       # P⊥R-R-R; 4∥2: P1 ⊥ R4 at a distance
    pattern = parse_key(key)
    branch = build_branch(pattern, random.Random(instance_seed(key)))
    broken = relations_broken_by_float_motion(pattern, branch)
    assert ("parallel", 1) in broken and _conditional_ok(pattern, broken)
    assert branch_record(key).conditional


def test_a_turning_axis_is_never_kept():
    # R2 ∥ R4: R2 turns with R1 (base) and R3, R5 (platform), R4 with R1, R3 and R5
    pattern = parse_key("R.R.R.R.R|0.1.2.1.3|||")
    assert not _conditional_ok(pattern, {("parallel", 1)})
    assert _conditional_ok(pattern, {("parallel", 1)}, locked=(0, 4))
    # held still, R3 keeps R2 ∥ R4 by itself (an inactive joint): conditional
    assert branch_record(pattern_key(pattern)).conditional
    # R2 ∥ R5 with R1 before, R6 after and two rotations between: no one joint held
    # still keeps it
    key = "R.R.R.R.R.R|0.1.2.3.1.4|||"
    pattern = parse_key(key)
    for still in range(6):
        assert not _conditional_ok(pattern, {("parallel", 1)}, locked=(still,))
    record = branch_record(key)
    assert record.dim == 6 and not record.persistent and not record.conditional
    # a broken concurrency is never kept by the rotations alone
    assert not _conditional_ok(parse_key("R.R.R.R|0.1.2.3||0-1-3|"), {("concurrent", 0)})


def test_an_inactive_joint_keeps_a_scattered_spherical_group():
    key = "R.R.R.R|0.1.2.3||0-1-3|"                 # the third R off the centre, held still
    pattern = parse_key(key)
    branch = build_branch(pattern, random.Random(instance_seed(key)))
    assert ("concurrent", 0) in relations_broken_by_float_motion(pattern, branch)
    assert not relations_broken_by_float_motion(pattern, branch, locked=(2,))
    assert branch_record(key).conditional


# --------------------------------------------------------------------------
# the planar legs in a synthesis


def test_planar_legs_give_2T1R_rows(synthesis):
    result = synthesis("2T1R", max_joints=3)
    legs = {row["branch_structures"] for row in result.rows}
    wanted = {structure_text(parse_key(key)): name for name, key in PLANAR_LEGS.items()}
    missing = [name for text, name in wanted.items() if text not in legs]
    assert not missing, f"planar legs without a 2T1R row: {missing}; legs: {sorted(legs)}"


# --------------------------------------------------------------------------
# which relations are essential


def _essential_alone(key):
    from gapoc.synth.library import _essential

    return _essential(key, {key: branch_record(key)})


@pytest.mark.parametrize("key", [
    "P.P.R.R|0.1.2.3|1-2,1-3|2-3|",            # P-P-U, P2 ⊥ both U axes (2T1R)
    "P.R.R.P|0.1.2.3|0-1,0-2|1-2|",            # P-U-P, P1 ⊥ both U axes
    "P.R.P.R|0.1.2.3|0-1,0-2,0-3|1-3|",        # P1 ⊥ R2, P3, R4; R2, R4 concurrent
])
def test_right_angles_of_a_group_frame_are_kept_in_conditional_patterns(key):
    record = branch_record(key)
    assert record.conditional
    assert _essential_alone(key)


def test_other_redundant_right_angles_are_still_dropped():
    # a persistent pattern is judged by its POC: P1 ⊥ P2 besides P1 ⊥ R3 changes nothing,
    # P1 ⊥ R3 besides P2 ⊥ R3 makes the leg planar
    key = "P.P.R|0.1.2|0-1,0-2||"
    assert branch_record(key).persistent
    assert not _essential_alone(key)
    assert _essential_alone("P.P.R|0.1.2|0-2,1-2||")


def _broken_one_pose_at_a_time(pattern, branch, seeds=(1, 2), locked=()):
    """The persistence check as it was written first: each pose moved and judged alone."""
    import numpy as np

    from gapoc.floating import RANK_TOLERANCE
    from gapoc.motion import FloatPose, cross_rows, float_pose, pose_joints

    pairs = branch_pairs(branch)
    size = 1.0 + max((max(abs(float(x)) for x in p.point) for p in pairs if p.point is not None),
                     default=0.0)
    home = float_pose([pairs], (0, 0, 0), size)
    members = {}
    for i, c in enumerate(pattern.classes):
        members.setdefault(c, []).append(i)
    broken = set()
    for seed in seeds:
        rng = np.random.default_rng(seed)
        angles = rng.uniform(0.3, 1.2, len(pairs)) * rng.choice((-1, 1), len(pairs))
        angles[list(locked)] = 0.0
        moved = pose_joints(FloatPose(home.home, (angles,), home.scale))
        directions = moved.direction / np.linalg.norm(moved.direction, axis=1)[:, None]
        points = moved.place
        for c, axes in members.items():
            if len(axes) > 1 and np.max(np.abs(cross_rows(directions[axes[1:]],
                                                           directions[axes[0]]))) > RANK_TOLERANCE:
                broken.add(("parallel", c))
        for a, b in sorted(pattern.perpendicular):
            if np.max(np.abs(directions[members[a]] @ directions[members[b]].T)) > RANK_TOLERANCE:
                broken.add(("perpendicular", (a, b)))
        for index, group in enumerate(pattern.concurrent):
            p1, p2 = points[group[0]], points[group[1]]
            s1, s2 = directions[group[0]], directions[group[1]]
            n = cross_rows(s1, s2)
            centre = p1 + (cross_rows(p2 - p1, s2) @ n) / (n @ n) * s1
            offsets = centre - points[list(group)]
            if np.max(np.abs(cross_rows(offsets, directions[list(group)]))) > RANK_TOLERANCE:
                broken.add(("concurrent", index))
    return frozenset(broken)


def test_the_persistence_check_of_many_poses_at_once_judges_each_pose_alone():
    """Every pose of every locking in one pass of the joint motions gives, for a sample
    of the max-joints 5 enumeration with relations, what each pose judged alone gives."""
    from gapoc.synth.instances import relations_broken_each

    rng = random.Random(7)
    related = [k for k in keys(5) if "||" not in k or k.count("|") > 4]
    checked = 0
    for key in rng.sample(related, 150):
        pattern = parse_key(key)
        branch = build_branch(pattern, random.Random(instance_seed(key)))
        if branch is None:
            continue
        lockings = [()] + [(j,) for j in range(pattern.size)]
        together = relations_broken_each(pattern, branch, lockings)
        assert together == [_broken_one_pose_at_a_time(pattern, branch, locked=locked)
                            for locked in lockings], key
        checked += 1
    assert checked > 100
