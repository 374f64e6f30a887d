"""The analyser: what motion does this mechanism have?

:func:`analyze` returns the report of SPEC §3 as plain values.  The numbers
at the pose of the file (``at_configuration``) are exact.  The full-cycle
numbers (``platform``, ``dof``) come from a generic pose reached by finite
motion (:mod:`gapoc.motion`): exact for a serial chain, numerical loop
closure with the one rank tolerance for a parallel mechanism, where two
poses reached independently must agree.

Examples
--------
>>> from gapoc.mechanism import Joint, Branch, Mechanism
>>> chain = Mechanism("2R", (Branch("chain", (
...     Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
...     Joint("R", "R2", axis=(0, 0, 1), point=(1, 0, 0)))),), reference_point=(3, 1, 0))
>>> report = analyze(chain)
>>> report["dof"], report["platform"]["type"], report["platform"]["derived"]
(2, '1T1R', 1)
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .exact import cross, is_zero, sub
from .floating import RANK_TOLERANCE, FloatSubspace, null_space_rows, singular_gap
from .local_dimension import local_dimension
from .mechanism import Mechanism, branch_pairs, direction_names, twist
from .mechanism_file import exact_json_number, float_written_numbers
from .motion import (MOTION_SEED, closure_jacobian, closure_residual, float_pose,
                     move_parallel, move_serial_exactly, pose_twists)
from .poc import InconsistentRecordError, read_poc, record_problems
from .subspace import Subspace
from gapoc.rules.actuation import check_actuation, choose_actuation
from gapoc.rules.coupling import coupling_degree
from gapoc.rules.dof import dof_from_loops, idle_motions, loops_and_platform, over_constraints

__all__ = ["analyze", "choose_reference_point", "evaluate_pose", "inactive_axes",
           "mechanism_size", "report_problems"]

#: the gap (smallest kept over largest dropped singular value) below which a
#: rank read at a numerically reached pose is reported as uncertain
CLEAR_GAP = 1e4


def mechanism_size(mechanism: Mechanism, reference_point) -> Fraction:
    """A length that scales the mechanism: the largest distance of its points from o′."""
    size = Fraction(1)
    for branch in mechanism.branches:
        for joint in branch.joints:
            for vec in (joint.point, joint.crank):
                if vec is not None:
                    size = max(size, max(abs(x) for x in sub(vec, reference_point)))
    return size


def choose_reference_point(mechanism: Mechanism):
    """A generic point: on no joint axis and at no U or S centre.

    >>> from gapoc.mechanism import Joint, Branch, Mechanism
    >>> m = Mechanism("R", (Branch("c", (Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),)),))
    >>> choose_reference_point(m)
    (Fraction(1, 7), Fraction(2, 11), Fraction(3, 13))
    """
    points = [j.point for b in mechanism.branches for j in b.joints if j.point is not None]
    count = max(1, len(points))
    centre = tuple(sum((p[i] for p in points), Fraction(0)) / count for i in range(3))
    pairs = [p for b in mechanism.branches for p in branch_pairs(b)]
    for k in range(1, 100):
        candidate = tuple(c + Fraction(k * m, d) for c, m, d in zip(centre, (1, 2, 3), (7, 11, 13)))
        on_axis = any(p.point is not None and is_zero(cross(sub(candidate, p.point), p.direction))
                      for p in pairs)
        if not on_axis:
            return candidate
    raise AssertionError("no generic reference point found")  # unreachable: finitely many lines


def evaluate_pose(mechanism, pairs_per_branch, twists_per_branch, directions_per_branch, span):
    """Everything Yang's formulas and the read-out say at one pose.

    ``span`` builds the subspace type to use (exact or float).
    """
    names = direction_names(mechanism, pairs_per_branch, directions_per_branch)
    spaces = [span(twists, 6) for twists in twists_per_branch]
    freedoms = [b.freedom for b in mechanism.branches]
    xi, platform = loops_and_platform(spaces)      # the platform: the loops' last meet
    mobility = dof_from_loops(freedoms, xi)
    branches = []
    for branch, space in zip(mechanism.branches, spaces):
        entry = {"name": branch.name, "dof": branch.freedom}
        entry.update(read_poc(space, names).as_dict())
        entry["redundant"] = branch.freedom - space.dim
        branches.append(entry)
    return {
        "dof": mobility,
        "xi": xi,
        "over_constraints": over_constraints(xi),
        "idle_motions": idle_motions(mobility, platform.dim),
        "platform": read_poc(platform, names).as_dict(),
        "branches": branches,
        "_spaces": spaces,
        "_names": names,
    }


def _exact_twists(pairs_per_branch, reference_point):
    return [[twist(p, reference_point) for p in pairs] for pairs in pairs_per_branch]


def _exact_at(mechanism, pairs_per_branch, reference_point, span=Subspace.span):
    twists = _exact_twists(pairs_per_branch, reference_point)
    directions = [[p.direction for p in pairs] for pairs in pairs_per_branch]
    result = evaluate_pose(mechanism, pairs_per_branch, twists, directions, span)
    result["_twists"] = twists
    return result, span


_POC_NUMBERS = ("dim", "rotations", "translations", "translation_span", "derived")


def _differences(exact, tolerant):
    """The numbers at the file's pose on which the exact and the tolerant reading differ."""
    notes = []
    for key in ("dof", "xi"):
        if exact[key] != tolerant[key]:
            notes.append(f"{key}: {exact[key]} exactly, {tolerant[key]} within the tolerance")
    for key in _POC_NUMBERS:
        if exact["platform"][key] != tolerant["platform"][key]:
            notes.append(f"platform {key}: {exact['platform'][key]} exactly, "
                         f"{tolerant['platform'][key]} within the tolerance")
    for mine, theirs in zip(exact["branches"], tolerant["branches"]):
        if mine["dim"] != theirs["dim"]:
            notes.append(f"{mine['name']}: joint vectors of rank {mine['dim']} exactly, "
                         f"{theirs['dim']} within the tolerance")
    return notes


def _tolerance_reading(mechanism, pairs_per_branch, reference_point, exact):
    """Read the file's pose with the rank tolerance too, and say where it differs.

    A file written from floats holds its relations (parallel axes, a common
    point, legs meeting) only to rounding; read exactly, such a relation
    fails and the type changes.  When the two readings differ, the file is
    read as the nearby exact mechanism if its coordinates are floats written
    out (:func:`gapoc.mechanism_file.is_float_written`) and the float
    reading's rank gaps are clear; otherwise the exact reading stays (exact
    input is exact intent).  Either way the report names the numbers the
    two readings give.
    """
    size = mechanism_size(mechanism, reference_point)
    pose = float_pose(pairs_per_branch, reference_point, float(size))
    tolerant, _ = _float_at(mechanism, pairs_per_branch, pose, finite=None)
    notes = _differences(exact, tolerant)
    record = {"rank_tolerance": RANK_TOLERANCE, "exact_reading_agrees": not notes,
              "relations": notes, "float_written_numbers": float_written_numbers(mechanism)}
    if not notes:
        record["reading"] = "exact"
        return exact, record
    record["rank_gap"] = float(tolerant["_gap"])
    record["exact"] = {"dof": exact["dof"], "xi": exact["xi"],
                       "platform": dict(exact["platform"])}
    record["within_tolerance"] = {"dof": tolerant["dof"], "xi": tolerant["xi"],
                                  "platform": dict(tolerant["platform"])}
    if record["float_written_numbers"] and tolerant["_gap"] > CLEAR_GAP:
        record["reading"] = "within tolerance: the nearby exact mechanism"
        return tolerant, record
    record["reading"] = "exact" + ("" if record["float_written_numbers"]
                                   else ": the numbers are exact rationals")
    return exact, record


def _float_at(mechanism, pairs_per_branch, pose, finite=True):
    """The numbers at a closed float pose; with ``finite`` the DOF and the platform
    come from the local dimension of the constraint variety there (``None``: the
    first-order numbers only, no sampling)."""
    found = None
    if finite is not None:
        found = local_dimension(pose)
        pose = found.pose
    states = pose_twists(pose)
    twists = [state[0] for state in states]
    directions = [[entry[1] for entry in state[1]] for state in states]
    result = evaluate_pose(mechanism, pairs_per_branch, twists, directions, FloatSubspace.span)
    result["_twists"] = twists
    gaps = [singular_gap(t) for t in twists if len(t)]
    jacobian = closure_jacobian(pose)
    gaps.append(singular_gap(jacobian) if jacobian.size else float("inf"))
    result["_gap"] = min(gaps)
    result["_first_order_dof"] = result["dof"]
    result["_motion"] = null_space_rows(jacobian)      # the joint rates of the motion
    if finite is None:
        return result, FloatSubspace.span
    result["_jacobian_mobility"] = found.first_order
    result["_local"] = found
    if finite and found.constraint_singular:
        if found.dimension < result["_first_order_dof"]:
            _read_finite_motion(result, found, twists[0])
        else:
            # Yang's count at the pose already gives no more than the sampled motion:
            # the two rank readings of the pose disagree, say so through ``clear``
            result["_unclear"] = True
    return result, FloatSubspace.span


def _read_finite_motion(result, found, first_twists):
    """DOF and platform POC from the tangent space of the sampled variety.

    The platform moves with the first branch: its twists along the variety
    are the first branch's joint twists weighted by the tangent directions.
    """
    width = len(first_twists)
    motion = found.tangent[:, :width] @ first_twists if found.dimension else np.zeros((0, 6))
    platform = FloatSubspace.span(motion, 6) if found.dimension else FloatSubspace.zero(6)
    result["dof"] = found.dimension
    result["_motion"] = found.tangent if found.dimension else np.zeros((0, found.tangent.shape[1]))
    result["platform"] = read_poc(platform, result["_names"]).as_dict()
    result["idle_motions"] = idle_motions(found.dimension, platform.dim)


def inactive_axes(motion) -> list:
    """Indices of the joint variables that no motion of ``motion`` moves.

    ``motion`` holds orthonormal rows spanning the mechanism's motion (joint
    rates).  The rate a joint can have is the length of its column: the
    projection of the joint's unit rate onto the motion.  It is zero (below
    :data:`gapoc.floating.RANK_TOLERANCE`, the basis being of unit length)
    exactly when every motion leaves the joint still.

    >>> inactive_axes(np.array([[0.6, 0.8, 0.0], [0.0, 0.0, 1e-14]]))
    [2]
    """
    motion = np.asarray(motion, dtype=float)
    if motion.shape[0] == 0:
        return list(range(motion.shape[1]))
    rates = np.linalg.norm(motion, axis=0)
    return [int(i) for i in np.flatnonzero(rates <= RANK_TOLERANCE)]


def _inactive_joints(pairs_per_branch, results):
    """Labels of the joints inactive at every pose of ``results``, and whether the poses
    agree on them (the cross-check)."""
    labels = [p.label for pairs in pairs_per_branch for p in pairs]
    sets = [set(inactive_axes(r["_motion"])) for r in results]
    common = set.intersection(*sets)
    return [labels[i] for i in sorted(common)], all(s == sets[0] for s in sets)


def _public(result):
    return {k: v for k, v in result.items() if not k.startswith("_")}


def _same_numbers(a, b):
    keys = ("dof", "xi", "_first_order_dof")
    poc_keys = ("dim", "rotations", "translations", "translation_span", "derived")
    return all(a[k] == b[k] for k in keys) and \
        all(a["platform"][k] == b["platform"][k] for k in poc_keys)


def _full_cycle(mechanism, pairs_per_branch, reference_point, tolerant=False):
    if not mechanism.is_parallel:
        # ``tolerant``: the file's relations hold only to rounding, so the exactly
        # moved chain is read with the rank tolerance, as the nearby exact chain
        span = FloatSubspace.span if tolerant else Subspace.span
        moved, new_reference = move_serial_exactly(pairs_per_branch[0], reference_point)
        result, span = _exact_at(mechanism, [moved], new_reference, span)
        second, new_reference2 = move_serial_exactly(moved, new_reference, seed=MOTION_SEED + 1)
        check, _ = _exact_at(mechanism, [second], new_reference2, span)
        result["_first_order_dof"] = result["dof"]
        check["_first_order_dof"] = check["dof"]
        method = "exact rational motion of the serial chain" + \
            (", ranks read within the rank tolerance" if tolerant else "")
        info = {"method": method, "moved": True,
                "poses_agree": _same_numbers(result, check),
                # an open chain has no loop: its first-order and finite mobility agree
                "first_order_dof": result["dof"], "constraint_singular": False,
                # every joint of an open chain moves on its own
                "inactive_joints": [], "inactive_joints_agree": True}
        return result, span, info
    size = mechanism_size(mechanism, reference_point)
    pose = float_pose(pairs_per_branch, reference_point, float(size))
    residual = np.linalg.norm(closure_residual(pose))
    pose, moved = move_parallel(pose)
    first, span = _float_at(mechanism, pairs_per_branch, pose, finite=moved)
    info = {"method": "numerical loop closure (Newton) along random motions", "moved": moved,
            "closure_residual": float(np.linalg.norm(closure_residual(pose))),
            "home_residual": float(residual)}
    if not moved:
        # no finite motion exists from this pose: the mechanism is rigid there,
        # whatever its first-order mobility (a shaky structure)
        if first["dof"] > 0:
            first["dof"] = 0
            first["idle_motions"] = 0
            first["platform"] = read_poc(FloatSubspace.zero(6)).as_dict()
        first["_rigid"] = True
        info["poses_agree"] = True
        # no joint moves: every joint is inactive
        info["inactive_joints"] = [p.label for pairs in pairs_per_branch for p in pairs]
        info["inactive_joints_agree"] = True
        info["rank_gap"] = first["_gap"]
        _finite_info(info, first)
        return first, span, info
    again, _ = move_parallel(pose, seed=MOTION_SEED + 1)
    # the variety is sampled again only where the first pose found it constraint
    # singular; elsewhere the second pose cross-checks the first-order numbers
    second, _ = _float_at(mechanism, pairs_per_branch, again,
                          finite=True if _singular_at(first) else None)
    info["poses_agree"] = _same_numbers(first, second)
    info["inactive_joints"], info["inactive_joints_agree"] = \
        _inactive_joints(pairs_per_branch, [first, second])
    info["rank_gap"] = min(first["_gap"], second["_gap"])
    info["clear"] = bool(info["rank_gap"] > CLEAR_GAP and first["_local"].clear
                         and ("_local" not in second or second["_local"].clear)
                         and not first.get("_unclear"))
    info["mobility_cross_check"] = int(first["_jacobian_mobility"]) == first["_first_order_dof"]
    _finite_info(info, first)
    return first, span, info


def _singular_at(result) -> bool:
    """Whether the numbers at a pose were read from a constraint-singular variety."""
    return result["_first_order_dof"] > result["dof"] or result["_local"].constraint_singular


def _finite_info(info, result):
    """The full-cycle keys on first-order against finite mobility."""
    found = result["_local"]
    info["first_order_dof"] = result["_first_order_dof"]
    info["constraint_singular"] = bool(result["_first_order_dof"] > result["dof"])
    info["local_dimension"] = {"method": found.method, "dimension": found.dimension,
                               "first_order": found.first_order, "clear": found.clear,
                               "shares": [round(x, 6) for x in found.shares]}


#: walks tried from a given pose whose first-order mobility exceeds the finite DOF
MODE_WALKS = 4


def _operation_modes(mechanism, pairs_per_branch, reference_point, full):
    """The distinct full-cycle answers of walks leaving the given pose.

    At a pose where the first-order mobility exceeds the finite DOF, several
    motion components (operation modes) may meet; each walk follows one.
    Returns ``[{"dof", "type", "poc"}]``, the main answer first.
    """
    size = mechanism_size(mechanism, reference_point)
    home = float_pose(pairs_per_branch, reference_point, float(size))
    modes = [{"dof": full["dof"], "type": full["platform"]["type"],
              "poc": full["platform"]["poc"]}]
    for k in range(MODE_WALKS):
        reached, moved = move_parallel(home, seed=MOTION_SEED + 101 + k)
        if not moved:
            continue
        result, _ = _float_at(mechanism, pairs_per_branch, reached)
        mode = {"dof": result["dof"], "type": result["platform"]["type"],
                "poc": result["platform"]["poc"]}
        if all((m["dof"], m["type"]) != (mode["dof"], mode["type"]) for m in modes):
            modes.append(mode)
    return modes


def _actuation(mechanism, pairs_per_branch, result, span):
    twists = result["_twists"]
    marked = [(b, k) for b, pairs in enumerate(pairs_per_branch)
              for k, p in enumerate(pairs) if p.actuated]
    labels = [[p.label for p in pairs] for pairs in pairs_per_branch]
    if marked:
        valid, reason = check_actuation(twists, span, marked)
        chosen, source = marked, "file"
    else:
        chosen = choose_actuation(twists, span)
        source = "chosen, base joints first"
        valid, reason = (chosen is not None), "locking them leaves F = 0"
        chosen = list(chosen or ())
    counts = [sum(1 for b, _ in chosen if b == i) for i in range(len(pairs_per_branch))]
    return {"joints": [labels[b][k] for b, k in chosen], "source": source, "valid": valid,
            "reason": reason}, counts


def _singular_actuation(mechanism, pairs_per_branch, result, span, info):
    """Actuation where the first-order mobility exceeds the finite DOF.

    Locking ``dof`` joints cannot stop the first-order motion: the locked
    mechanism stays shaky, so no set of ``dof`` actuators is valid; a set
    given in the file is checked against the first-order motion and named.
    """
    first, finite = info["first_order_dof"], result["dof"]
    reason = (f"constraint singular: the first-order mobility {first} exceeds the finite "
              f"DOF {finite}, so locking {finite} joints leaves the platform shaky")
    if any(p.actuated for pairs in pairs_per_branch for p in pairs):
        checked, _ = _actuation(mechanism, pairs_per_branch, result, span)
        checked["valid"] = False
        checked["reason"] = reason
        return checked
    return {"joints": [], "source": "none chosen", "valid": False, "reason": reason}


def report_problems(report: dict) -> list:
    """Every way in which the parts of an analysis report disagree; empty if none.

    Each POC record must obey its own laws (:func:`gapoc.poc.record_problems`);
    the counts must obey Yang's formulas at the pose they were read at
    (``first_order_dof = Σ f − Σ ξ``, over-constraints ``Σ (6 − ξ)``, idle
    motions ``dof − dim``); the finite DOF equals the first-order one unless
    the report says the mechanism is constraint singular.

    >>> from gapoc.mechanism import Joint, Branch, Mechanism
    >>> chain = Mechanism("R", (Branch("c", (Joint("R", "R1", axis=(0, 0, 1),
    ...                                            point=(0, 0, 0)),)),))
    >>> report_problems(analyze(chain))
    []
    """
    problems = []
    records = [("platform", report["platform"])]
    records += [(branch["name"], branch) for branch in report["branches"]]
    at = report.get("at_configuration")
    if at is not None:
        records.append(("at_configuration platform", at["platform"]))
        records += [(f"at_configuration {b['name']}", b) for b in at["branches"]]
    for where, record in records:
        problems += [f"{where}: {p}" for p in record_problems(record)]
    freedoms = [b["dof"] for b in report["branches"]]
    info = report["full_cycle"]
    first = info["first_order_dof"]
    if first != dof_from_loops(freedoms, report["xi"]):
        problems.append(f"first_order_dof {first} is not Σf − Σξ = "
                        f"{dof_from_loops(freedoms, report['xi'])}")
    if report["over_constraints"] != over_constraints(report["xi"]):
        problems.append("over_constraints is not Σ (6 − ξ)")
    if report["idle_motions"] != idle_motions(report["dof"], report["platform"]["dim"]):
        problems.append("idle_motions is not dof − platform dim")
    if info["constraint_singular"] != (first > report["dof"]):
        problems.append(f"constraint_singular {info['constraint_singular']} but first-order "
                        f"{first}, finite {report['dof']}")
    if report["dof"] > first:
        problems.append(f"finite DOF {report['dof']} exceeds the first-order {first}")
    if at is not None:
        if at["dof"] != dof_from_loops(freedoms, at["xi"]):
            problems.append("at_configuration dof is not Σf − Σξ")
        if at["idle_motions"] != idle_motions(at["dof"], at["platform"]["dim"]):
            problems.append("at_configuration idle_motions is not dof − platform dim")
    return problems


def analyze(mechanism: Mechanism, reference_point=None, *, at_configuration: bool = True,
            keep_twists: bool = False) -> dict:
    """Analyse a mechanism full-cycle and at its given pose (SPEC §3 keys).

    With ``at_configuration=False`` the exact values at the given pose are
    not computed (the synthesiser's verification needs only the full cycle)
    and the key is absent.  With ``keep_twists`` the report also holds, under
    ``_pose_twists``, the joint twists of every branch (float arrays, one row
    per pair) at the generic pose the full-cycle answer was read at: the
    synthesiser reads the actuation of another writing of the same chain
    from them (:mod:`gapoc.synth.twins`).
    """
    chosen = False
    if reference_point is None:
        reference_point = mechanism.reference_point
    if reference_point is None:
        reference_point, chosen = choose_reference_point(mechanism), True
    reference_point = tuple(Fraction(x) for x in reference_point)
    pairs_per_branch = [branch_pairs(b) for b in mechanism.branches]
    at_config = tolerance = None
    if at_configuration:
        exact = _exact_at(mechanism, pairs_per_branch, reference_point)[0]
        at_config, tolerance = _tolerance_reading(mechanism, pairs_per_branch,
                                                  reference_point, exact)
    tolerant = bool(tolerance and tolerance["reading"].startswith("within"))
    full, span, info = _full_cycle(mechanism, pairs_per_branch, reference_point, tolerant)
    if at_config is not None and mechanism.is_parallel and not full.get("_rigid") \
            and at_config["dof"] > full["dof"]:
        info["modes"] = _operation_modes(mechanism, pairs_per_branch, reference_point, full)
    freedoms = [b.freedom for b in mechanism.branches]
    if full.get("_rigid"):
        actuation = {"joints": [], "source": "none: the mechanism cannot move", "valid": True,
                     "reason": "no finite motion from the given pose"}
        coupling = None
    elif info["constraint_singular"]:
        actuation = _singular_actuation(mechanism, pairs_per_branch, full, span, info)
        coupling = None
    else:
        actuation, counts = _actuation(mechanism, pairs_per_branch, full, span)
        coupling = coupling_degree(full["_spaces"], freedoms, counts) \
            if actuation["valid"] else None
    if coupling is not None:
        names = [b.name for b in mechanism.branches]
        coupling["ordering"] = [names[i] for i in coupling["ordering"]]
        coupling["assur_chains"] = [[names[i] for i in chain]
                                    for chain in coupling["assur_chains"]]
    report = {
        "mechanism": mechanism.name,
        "reference_point": [exact_json_number(x) for x in reference_point],
        "reference_point_chosen": chosen,
    }
    report.update(_public(full))
    if at_config is not None:
        report["at_configuration"] = _public(at_config)
        report["tolerance"] = tolerance
    report["actuation"] = actuation
    report["coupling"] = coupling
    report["full_cycle"] = info
    if keep_twists:
        report["_pose_twists"] = [np.array(t, dtype=float) for t in full["_twists"]]
    problems = report_problems(report)
    if problems:
        raise InconsistentRecordError(f"{mechanism.name}: inconsistent analysis report: "
                                      + "; ".join(problems))
    return report
