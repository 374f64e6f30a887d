"""Reading and writing ``gapoc.mechanism/1`` files (SPEC §2).

Numbers are read exactly: JSON decimals become the fraction they spell
(``1.5`` is 3/2, ``0.1`` is 1/10) and strings such as ``"2/3"`` are exact
rationals.  Every malformed input raises :class:`MechanismError` naming the
branch, the joint and the field.

Examples
--------
>>> m = parse_mechanism({"format": "gapoc.mechanism/1", "branches": [
...     {"joints": [{"type": "R", "axis": [0, 0, 1], "point": [0, 0, 0]},
...                 {"type": "P", "axis": [1, 0, "1/2"]}]}]})
>>> [j.name for j in m.branches[0].joints], m.branches[0].joints[1].axis[2]
(['R1', 'P2'], Fraction(1, 2))
>>> parse_mechanism({"format": "gapoc.mechanism/1", "branches": [
...     {"joints": [{"type": "Q"}]}]})
Traceback (most recent call last):
...
gapoc.errors.MechanismError: branch 1, joint 1: field 'type': unknown joint type 'Q' (known: R, P, H, Pa, C, U, S)
"""

from __future__ import annotations

import json
import os
import tempfile
from fractions import Fraction

from .errors import MechanismError
from .exact import cross, is_zero, dot, rational
from .mechanism import JOINT_TYPES, Branch, Joint, Mechanism

__all__ = ["FORMAT", "parse_mechanism", "load_mechanism", "loads_mechanism",
           "mechanism_to_dict", "dumps_mechanism", "write_atomically", "exact_json_number",
           "is_float_written", "float_written_numbers"]

FORMAT = "gapoc.mechanism/1"

_FIELDS = {
    "R": {"axis", "point"},
    "P": {"axis"},
    "H": {"axis", "point", "pitch"},
    "C": {"axis", "point"},
    "U": {"axes", "point"},
    "S": {"point"},
    "Pa": {"axis", "crank"},
}
_OPTIONAL = {"type", "actuated", "name"}
_ACTUABLE = {"R", "P", "H", "Pa"}


def loads_mechanism(text: str, source: str = "<text>") -> Mechanism:
    """Parse the JSON text of a mechanism file."""
    try:
        # NaN and Infinity are read as floats, then refused where they stand, so
        # the message names the branch, the joint and the field
        data = json.loads(text, parse_float=Fraction, parse_constant=float)
    except json.JSONDecodeError as error:
        raise MechanismError(f"{source}: not valid JSON: {error}") from None
    return parse_mechanism(data, source)


def load_mechanism(path) -> Mechanism:
    """Read a mechanism file from ``path``."""
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as error:
        raise MechanismError(f"cannot read mechanism file {path}: {error.strerror}") from None
    except UnicodeDecodeError:
        raise MechanismError(f"{path}: not UTF-8 text") from None
    return loads_mechanism(text, str(path))


def _vector(value, where: str, nonzero: bool) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise MechanismError(f"{where}: expected a list of 3 numbers, got {value!r}")
    try:
        vec = tuple(rational(x) for x in value)
    except ValueError as error:
        raise MechanismError(f"{where}: {error}") from None
    if nonzero and is_zero(vec):
        raise MechanismError(f"{where}: the zero vector is not a direction")
    return vec


def _parse_joint(raw, where: str, default_name: str) -> Joint:
    if not isinstance(raw, dict):
        raise MechanismError(f"{where}: a joint must be an object, got {raw!r}")
    joint_type = raw.get("type")
    if joint_type is None:
        raise MechanismError(f"{where}: field 'type' is missing")
    if joint_type not in JOINT_TYPES:
        raise MechanismError(f"{where}: field 'type': unknown joint type {joint_type!r} "
                             f"(known: {', '.join(JOINT_TYPES)})")
    needed = _FIELDS[joint_type]
    for key in raw:
        if key not in needed and key not in _OPTIONAL:
            raise MechanismError(f"{where} ({joint_type}): field {key!r} is not used by a "
                                 f"{joint_type} joint (fields: {', '.join(sorted(needed))})")
    for key in sorted(needed):
        if key not in raw:
            raise MechanismError(f"{where} ({joint_type}): field {key!r} is missing")
    name = raw.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise MechanismError(f"{where} ({joint_type}): field 'name' must be a non-empty string")
    actuated = raw.get("actuated", False)
    if not isinstance(actuated, bool):
        raise MechanismError(f"{where} ({joint_type}): field 'actuated' must be true or false")
    if actuated and joint_type not in _ACTUABLE:
        raise MechanismError(f"{where} ({joint_type}): field 'actuated': only one-freedom "
                             f"joints (R, P, H, Pa) can be actuated; a {joint_type} has "
                             f"several freedoms")
    fields = {}
    if "axis" in needed:
        fields["axis"] = _vector(raw["axis"], f"{where} ({joint_type}): field 'axis'", True)
    if "point" in needed:
        fields["point"] = _vector(raw["point"], f"{where} ({joint_type}): field 'point'", False)
    if "pitch" in needed:
        try:
            fields["pitch"] = rational(raw["pitch"])
        except ValueError as error:
            raise MechanismError(f"{where} ({joint_type}): field 'pitch': {error}") from None
    if "axes" in needed:
        axes = raw["axes"]
        if not isinstance(axes, (list, tuple)) or len(axes) != 2:
            raise MechanismError(f"{where} (U): field 'axes': expected two axis vectors")
        a = _vector(axes[0], f"{where} (U): field 'axes'[0]", True)
        b = _vector(axes[1], f"{where} (U): field 'axes'[1]", True)
        if is_zero(cross(a, b)):
            raise MechanismError(f"{where} (U): field 'axes': the two axes are parallel")
        fields["axes"] = (a, b)
    if "crank" in needed:
        crank = _vector(raw["crank"], f"{where} (Pa): field 'crank'", True)
        if dot(crank, fields["axis"]) != 0:
            raise MechanismError(f"{where} (Pa): field 'crank': the crank must be "
                                 f"perpendicular to the pivot axis")
        fields["crank"] = crank
    return Joint(joint_type, name.strip(), actuated=actuated, **fields)


def parse_mechanism(data, source: str = "<data>") -> Mechanism:
    """Build a :class:`Mechanism` from the decoded JSON of a mechanism file."""
    if not isinstance(data, dict):
        raise MechanismError(f"{source}: a mechanism file holds one JSON object")
    if data.get("format") != FORMAT:
        raise MechanismError(f"{source}: field 'format' must be {FORMAT!r}, "
                             f"got {data.get('format')!r}")
    known = {"format", "name", "reference_point", "branches"}
    for key in data:
        if key not in known:
            raise MechanismError(f"{source}: unknown field {key!r} "
                                 f"(fields: {', '.join(sorted(known))})")
    branches = data.get("branches")
    if not isinstance(branches, list) or not branches:
        raise MechanismError(f"{source}: field 'branches' must be a non-empty list")
    name = data.get("name", os.path.splitext(os.path.basename(source))[0] or "mechanism")
    if not isinstance(name, str):
        raise MechanismError(f"{source}: field 'name' must be a string")
    reference = data.get("reference_point")
    if reference is not None:
        reference = _vector(reference, f"{source}: field 'reference_point'", False)
    parallel = len(branches) > 1
    # R11 is branch 1, joint 1; with ten or more of either a dot keeps names apart
    dotted = len(branches) >= 10 or any(
        isinstance(b, dict) and isinstance(b.get("joints"), list) and len(b["joints"]) >= 10
        for b in branches)
    parsed = []
    for b, raw_branch in enumerate(branches, start=1):
        label = f"branch {b}"
        if not isinstance(raw_branch, dict):
            raise MechanismError(f"{label}: a branch must be an object with 'joints'")
        for key in raw_branch:
            if key not in {"name", "joints"}:
                raise MechanismError(f"{label}: unknown field {key!r} (fields: joints, name)")
        branch_name = raw_branch.get("name", f"leg {b}" if parallel else "chain")
        if not isinstance(branch_name, str):
            raise MechanismError(f"{label}: field 'name' must be a string")
        if raw_branch.get("name"):
            label = f"branch {b} ({branch_name!r})"
        joints = raw_branch.get("joints")
        if not isinstance(joints, list) or not joints:
            raise MechanismError(f"{label}: field 'joints' must be a non-empty list")
        parsed_joints = []
        for j, raw_joint in enumerate(joints, start=1):
            prefix = raw_joint.get("type", "J") if isinstance(raw_joint, dict) else "J"
            default = (f"{prefix}{b}.{j}" if dotted else f"{prefix}{b}{j}") if parallel \
                else f"{prefix}{j}"
            parsed_joints.append(_parse_joint(raw_joint, f"{label}, joint {j}", default))
        parsed.append(Branch(branch_name, tuple(parsed_joints)))
    names = [j.name for br in parsed for j in br.joints]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise MechanismError(f"{source}: joint names must be unique; repeated: "
                             f"{', '.join(duplicates)}")
    return Mechanism(name, tuple(parsed), reference)


#: a number with at least this many significant digits over a denominator of 2s and 5s
#: is the decimal (or binary) expansion of a float: known to rounding, not exactly
FLOAT_DIGITS = 13


def is_float_written(x) -> bool:
    """Whether an exact rational looks like a float written out in full.

    A float's value is a binary fraction; printed, a decimal of 15–17
    significant digits.  Either way: many significant digits over a
    denominator with no prime factor but 2 and 5.  ``1/10^12`` and ``2/3``
    are exact intent; ``0.30000000000000004`` is rounding.

    >>> is_float_written(Fraction(0.1)), is_float_written(Fraction("0.30000000000000004"))
    (True, True)
    >>> is_float_written(Fraction(1, 10**12)), is_float_written(Fraction(2, 3))
    (False, False)
    """
    x = Fraction(x)
    d = x.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    digits = len(str(abs(x.numerator)).rstrip("0"))
    return d == 1 and x.denominator > 1 and digits >= FLOAT_DIGITS


def float_written_numbers(mechanism: Mechanism) -> int:
    """How many coordinates of a mechanism are floats written out (see :func:`is_float_written`)."""
    count = 0
    for branch in mechanism.branches:
        for joint in branch.joints:
            vectors = [joint.axis, joint.point, joint.crank] + list(joint.axes or ())
            for vec in vectors:
                if vec is not None:
                    count += sum(1 for x in vec if is_float_written(x))
    return count


def exact_json_number(x):
    """An exact rational as JSON: an int when whole, else a ``"p/q"`` string."""
    x = Fraction(x)
    return x.numerator if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def mechanism_to_dict(mechanism: Mechanism) -> dict:
    """The ``gapoc.mechanism/1`` object of a mechanism (exact numbers kept exact)."""
    def vec(v):
        return [exact_json_number(x) for x in v]

    out = {"format": FORMAT, "name": mechanism.name}
    if mechanism.reference_point is not None:
        out["reference_point"] = vec(mechanism.reference_point)
    branches = []
    for branch in mechanism.branches:
        joints = []
        for joint in branch.joints:
            entry = {"type": joint.type, "name": joint.name}
            for key in ("axis", "point", "crank"):
                value = getattr(joint, key)
                if value is not None and key in _FIELDS[joint.type]:
                    entry[key] = vec(value)
            if joint.type == "U":
                entry["axes"] = [vec(joint.axes[0]), vec(joint.axes[1])]
            if joint.type == "H":
                entry["pitch"] = exact_json_number(joint.pitch)
            if joint.actuated:
                entry["actuated"] = True
            joints.append(entry)
        branches.append({"name": branch.name, "joints": joints})
    out["branches"] = branches
    return out


def dumps_mechanism(mechanism: Mechanism) -> str:
    """Deterministic JSON text of a mechanism file (fixed key order, newline at the end)."""
    return json.dumps(mechanism_to_dict(mechanism), ensure_ascii=False, indent=1) + "\n"


def write_atomically(path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, then rename it into place."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".part")
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="\n") as out:
            out.write(text)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise
