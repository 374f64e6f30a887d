"""The human-readable analysis report (what ``gapoc analyze`` prints).

Examples
--------
>>> from gapoc.mechanism import Joint, Branch, Mechanism
>>> from gapoc.analysis import analyze
>>> chain = Mechanism("2R", (Branch("chain", (
...     Joint("R", "R1", axis=(0, 0, 1), point=(0, 0, 0)),
...     Joint("R", "R2", axis=(0, 0, 1), point=(1, 0, 0)))),), reference_point=(3, 1, 0))
>>> print(format_report(analyze(chain)).splitlines()[1])
platform    1T1R  [t^1 ∪ t^1(derived); r^1(∥R1)]  dim 2, derived 1
"""

from __future__ import annotations

__all__ = ["format_report", "report_json"]


def _signed(values):
    return ", ".join(f"{v:+d}" for v in values)


def _poc_line(poc):
    derived = f", derived {poc['derived']}" if poc["derived"] else ""
    return f"{poc['type']}  {poc['poc']}  dim {poc['dim']}{derived}"


def format_report(report: dict) -> str:
    """A short report: platform and branch POCs, DOF, ξ, actuation, κ."""
    point = ", ".join(str(x) for x in report["reference_point"])
    chosen = " (chosen: a generic point)" if report["reference_point_chosen"] else ""
    lines = [f"{report['mechanism']}   o′ = ({point}){chosen}"]
    lines.append(f"platform    {_poc_line(report['platform'])}")
    lines.append(f"DOF         {report['dof']}   ξ = {report['xi']}   over-constraints "
                 f"{report['over_constraints']}   idle motions {report['idle_motions']}")
    lines.append("branches")
    width = max(len(b["name"]) for b in report["branches"])
    for branch in report["branches"]:
        redundant = f", {branch['redundant']} redundant" if branch["redundant"] else ""
        lines.append(f"  {branch['name']:<{width}}  f = {branch['dof']}  "
                     f"{_poc_line(branch)}{redundant}")
    info = report["full_cycle"]
    if info.get("constraint_singular"):
        lines.append(_singular_line(report, info))
    at = report.get("at_configuration")
    if at is not None:
        same = at["dof"] == report["dof"] and at["platform"] == report["platform"]
        if same:
            lines.append("given pose  the same as full cycle")
        else:
            lines.append(f"given pose  DOF {at['dof']} (first order)   ξ = {at['xi']}   "
                         f"{_poc_line(at['platform'])}   "
                         f"(a special pose: the full-cycle values above count)")
        if at["dof"] > report["dof"]:
            lines.append(f"            at the given pose the first-order mobility {at['dof']} "
                         f"exceeds the finite DOF {report['dof']}: a constraint singularity "
                         f"or a meeting of operation modes; the full cycle follows the motion "
                         f"that leaves it")
        modes = info.get("modes", [])
        if len(modes) > 1:
            lines.append("            OPERATION MODES meet here; walks from the given pose "
                         "found: " + ", ".join(f"{m['type']} (DOF {m['dof']})" for m in modes)
                         + "; the full-cycle answer above is the first")
    tolerance = report.get("tolerance")
    if tolerance and not tolerance["exact_reading_agrees"]:
        lines.append(f"tolerance   read {tolerance['reading']} (rank tolerance "
                     f"{tolerance['rank_tolerance']:g}): " + "; ".join(tolerance["relations"]))
    act = report["actuation"]
    if act["joints"] or act["valid"]:
        status = "valid" if act["valid"] else f"INVALID: {act['reason']}"
        lines.append(f"actuation   {', '.join(act['joints']) or 'none'} ({act['source']}): {status}")
    else:
        lines.append(f"actuation   no valid set found ({act['reason']})")
    coupling = report.get("coupling")
    if coupling is not None and coupling["delta"]:
        lines.append(f"coupling    κ = {coupling['kappa']}   order {', '.join(coupling['ordering'])}"
                     f"   Δ = ({_signed(coupling['delta'])})")
    inactive = info.get("inactive_joints")
    if inactive is not None:
        checked = "" if info.get("inactive_joints_agree", True) else \
            " (the two poses disagree on others)"
        lines.append("inactive    " + (", ".join(inactive) + ": no full-cycle motion moves them"
                                       if inactive else "none") + checked)
    agree = "two poses agree" if info.get("poses_agree") else "POSES DISAGREE: treat with care"
    moved = "" if info.get("moved", True) else ", could not move (rigid)"
    # a reading is unclear when a rank gap or the sampled local dimension is not clear-cut
    unclear = "; UNCLEAR: a rank or the local dimension was not clear-cut, treat with care" \
        if info.get("clear") is False else ""
    lines.append(f"full cycle  {info['method']}{moved}; {agree}{unclear}")
    return "\n".join(lines)


def _singular_line(report, info):
    first, finite = info["first_order_dof"], report["dof"]
    if not info.get("moved", True):
        return (f"CONSTRAINT SINGULAR  first-order mobility {first}, but no finite motion: "
                f"the structure is shaky, not mobile")
    return (f"CONSTRAINT SINGULAR  first-order mobility {first} (Yang's count, the closure "
            f"Jacobian) but finite mobility {finite} (local dimension of the constraint "
            f"variety, {info['local_dimension']['method']}); the platform POC above is the "
            f"finite motion, a first-order reading would overstate it")


def report_json(value):
    """The report as JSON-ready values: exact numbers as ints or ``"p/q"``, no NaN or inf.

    >>> from fractions import Fraction
    >>> report_json({"a": [Fraction(1, 2), float("inf"), 3]})
    {'a': ['1/2', None, 3]}
    """
    from fractions import Fraction
    import math
    if isinstance(value, dict):
        return {str(k): report_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [report_json(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, Fraction):
        return value.numerator if value.denominator == 1 else f"{value.numerator}/{value.denominator}"
    if isinstance(value, int):
        return int(value)
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    if float(number).is_integer() and not isinstance(value, float):
        return int(number)
    return number if math.isfinite(number) else None
