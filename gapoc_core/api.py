"""The Python face of gapoc: load, analyse, derive, synthesise.

Every function here takes plain inputs (a file path, a catalogue name, a
structure notation or a :class:`~gapoc.mechanism.Mechanism`) and returns
frozen values.  The command line (``gapoc analyze``, ``synthesize``) is a
thin layer over these calls: ``analyze(x).to_dict()`` is exactly what
``gapoc analyze x --json`` prints, and ``synthesize(t).write(dir)`` writes
what ``synthesize --target t --out dir`` writes.

Examples
--------
>>> report = analyze("delta")
>>> report.dof, report.platform.type, report.over_constraints
(3, '3T0R', 3)
>>> [b.type for b in report.branches]
['3T1R', '3T1R', '3T1R']
>>> load("R-R-R").name, load("RRR").name       # a notation; a catalogue alias
('{-R-R-R-}', 'serial-planar-3R')
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass, field
from fractions import Fraction
from types import MappingProxyType
from typing import Any, Mapping, Sequence, Union

from .errors import GapocError, MechanismError
from .mechanism import Mechanism
from .poc import POC

__all__ = ["analyze", "load", "derive", "parse_structure", "build_mechanism", "parse_point",
           "AnalysisReport", "POC", "BranchPOC", "PoseReport", "Actuation", "MechanismLike"]

#: what the functions of this module accept as a mechanism
MechanismLike = Union[str, "os.PathLike[str]", Mechanism]


def parse_point(text: str) -> tuple[Fraction, Fraction, Fraction]:
    """``"x,y,z"`` as three exact rationals.

    >>> parse_point("1, 2/3, -0.5")
    (Fraction(1, 1), Fraction(2, 3), Fraction(-1, 2))
    """
    from .exact import rational

    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 3:
        raise MechanismError(f"reference_point: expected three numbers x,y,z, got {text!r}")
    try:
        return tuple(rational(p) for p in parts)
    except ValueError as error:
        raise MechanismError(f"reference_point: {error}") from None


def _point(reference_point) -> tuple | None:
    if reference_point is None:
        return None
    if isinstance(reference_point, str):
        return parse_point(reference_point)
    from .exact import rational

    try:
        values = tuple(reference_point)
    except TypeError:
        raise MechanismError(f"reference_point: expected three numbers, got "
                             f"{reference_point!r}") from None
    if len(values) != 3:
        raise MechanismError(f"reference_point: expected three numbers, got {len(values)}")
    try:
        return tuple(rational(str(v)) if isinstance(v, float) else rational(v) for v in values)
    except (TypeError, ValueError) as error:
        raise MechanismError(f"reference_point: {error}") from None


def load(mechanism: MechanismLike) -> Mechanism:
    """A :class:`~gapoc.mechanism.Mechanism` from a file, a catalogue name or a notation.

    A ``Mechanism`` is returned as it is.  A string is read, in this order, as
    an existing file path (``gapoc.mechanism/1``), a catalogue name
    (``delta``, ``3-RPS``, …) or a structure notation (``R∥R∥R``,
    ``3-{-R⊥P-S-}[1⊥d]``), which is built as a generic instance.

    >>> len(load("3-{-R⊥P-S-}[1⊥d]").branches)
    3
    >>> load("no such thing")
    Traceback (most recent call last):
    ...
    gapoc.errors.MechanismError: 'no such thing' is not a mechanism file, ...
    """
    if isinstance(mechanism, Mechanism):
        return mechanism
    if isinstance(mechanism, os.PathLike):
        mechanism = os.fspath(mechanism)
    if not isinstance(mechanism, str):
        raise MechanismError(f"mechanism: expected a file path, a catalogue name, a structure "
                             f"notation or a Mechanism, got {type(mechanism).__name__}")
    from .mechanism_file import load_mechanism

    if os.path.exists(mechanism):
        return load_mechanism(mechanism)
    from gapoc import catalogue

    from . import notation

    named = catalogue.find(mechanism)
    if named is not None and not (notation.looks_like_notation(mechanism)
                                  and not _written_as_named(mechanism, named)):
        return catalogue.load_named(mechanism)
    if notation.looks_like_notation(mechanism):
        return notation.build_mechanism(mechanism)
    if mechanism.endswith(".json"):
        raise MechanismError(f"cannot read mechanism file {mechanism}: no such file")
    known = ", ".join(catalogue.names())
    raise MechanismError(f"{mechanism!r} is not a mechanism file, a known mechanism name "
                         f"({known}) or a structure notation such as 'R∥R∥R' or "
                         f"'3-{{-R⊥P-S-}}[1⊥d]'")


def _spelling(text: str) -> str:
    return " ".join(text.replace("||", "∥").split()).casefold()


def _written_as_named(text: str, named: str) -> bool:
    """Whether ``text`` is the catalogue name or one of its aliases as written.

    The catalogue's lookup ignores hyphens, so ``R-R-R`` (a general 3R chain in
    the notation) would find the alias ``RRR`` (the planar 3R); a text that is
    also notation is taken as notation unless it is spelled as a name.
    """
    from gapoc import catalogue

    spellings = [named] + list(catalogue.published(named)["aliases"])
    return _spelling(text) in {_spelling(s) for s in spellings}


def parse_structure(text: str):
    """A structure notation read into a :class:`gapoc.notation.Structure`.

    >>> structure = parse_structure("3-{-R⊥P-S-}[1⊥d]")
    >>> from gapoc.notation import format_structure
    >>> format_structure(structure)
    '3-{-R⊥P-S-}[1⊥d]'
    """
    from . import notation

    return notation.parse_structure(text)


def build_mechanism(structure, *, seed: int = 0, name: str | None = None) -> Mechanism:
    """The generic exact instance of a structure (notation text or parsed structure).

    >>> build_mechanism("R∥R∥R").branches[0].freedom
    3
    """
    from . import notation

    return notation.build_mechanism(structure, seed=seed, name=name)


def derive(mechanism: MechanismLike, *, reference_point=None):
    """The symbolic derivation (joint vectors, outer and shuffle products) of a mechanism.

    Returns a :class:`gapoc.derivation.Derivation`; ``gapoc.derivation.format_derivation``
    prints it as ``gapoc analyze --derive`` does.

    >>> derivation = derive("R∥R∥R")
    >>> derivation.platform.generic.type
    '2T1R'
    """
    from .derivation import derive as run_derivation

    return run_derivation(load(mechanism), _point(reference_point))


# --- the analysis report ---------------------------------------------------

def _freeze(value):
    if isinstance(value, dict):
        return MappingProxyType({k: _freeze(v) for k, v in value.items()})
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    return value


@dataclass(frozen=True)
class BranchPOC(POC):
    """One branch: its name, its freedom ``dof``, ``redundant`` freedoms and its POC
    (the fields of :class:`gapoc.poc.POC`; ``poc`` is the Yang text)."""

    name: str = ""
    dof: int = 0
    redundant: int = 0


@dataclass(frozen=True)
class PoseReport:
    """Yang's numbers at one pose: DOF, ξ, over-constraints, platform and branch POCs."""

    dof: int
    xi: tuple
    over_constraints: int
    idle_motions: int
    platform: POC
    branches: tuple

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "PoseReport":
        return cls(**_pose_fields(data))


def _pose_fields(data: Mapping[str, Any]) -> dict:
    """The :class:`PoseReport` fields of a report or of its ``at_configuration``."""
    return {"dof": data["dof"], "xi": tuple(data["xi"]),
            "over_constraints": data["over_constraints"], "idle_motions": data["idle_motions"],
            "platform": POC.from_dict(data["platform"]),
            "branches": tuple(BranchPOC.from_dict(b) for b in data["branches"])}


@dataclass(frozen=True)
class Actuation:
    """The actuated joints (their labels), where they came from, and whether they are valid."""

    joints: tuple
    source: str
    valid: bool
    reason: str


@dataclass(frozen=True)
class AnalysisReport:
    """The analysis of one mechanism (SPEC §3), frozen.

    ``platform``, ``dof``, ``xi``, ``over_constraints``, ``idle_motions`` and
    ``branches`` are the full-cycle answers (a generic pose reached by finite
    motion); ``at_configuration`` holds the exact numbers at the given pose;
    ``coupling`` and ``full_cycle`` are read-only mappings with the keys of
    the JSON report.  ``inactive_joints`` names the joints that no full-cycle
    motion moves (``full_cycle["inactive_joints"]``; the R of a PPPR leg in a
    3T0R mechanism).  :meth:`to_dict` is the JSON report itself.
    """

    mechanism: str
    reference_point: tuple
    reference_point_chosen: bool
    dof: int
    xi: tuple
    over_constraints: int
    idle_motions: int
    platform: POC
    branches: tuple
    at_configuration: PoseReport | None
    actuation: Actuation
    coupling: Mapping[str, Any] | None
    full_cycle: Mapping[str, Any]
    inactive_joints: tuple
    _json: Mapping[str, Any] = field(repr=False, compare=False)

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> "AnalysisReport":
        """The report from the JSON-ready dict of :func:`gapoc.report.report_json`."""
        at = data.get("at_configuration")
        act = data["actuation"]
        return cls(
            mechanism=data["mechanism"],
            reference_point=tuple(Fraction(x) for x in data["reference_point"]),
            reference_point_chosen=data["reference_point_chosen"],
            **_pose_fields(data),
            at_configuration=PoseReport.from_dict(at) if at is not None else None,
            actuation=Actuation(tuple(act["joints"]), act["source"], act["valid"],
                                act["reason"]),
            coupling=_freeze(data["coupling"]) if data.get("coupling") is not None else None,
            full_cycle=_freeze(data["full_cycle"]),
            inactive_joints=tuple(data["full_cycle"].get("inactive_joints", ())),
            _json=_freeze(copy.deepcopy(dict(data))))

    def to_dict(self) -> dict:
        """The JSON report, exactly as ``gapoc analyze --json`` prints it (a fresh copy)."""
        return _thaw(self._json)

    def text(self) -> str:
        """The human-readable report, as ``gapoc analyze`` prints it."""
        from .report import format_report

        return format_report(self.to_dict())


def _thaw(value):
    if isinstance(value, Mapping):
        return {k: _thaw(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [_thaw(v) for v in value]
    return value


def analyze(mechanism: MechanismLike, *, reference_point=None) -> AnalysisReport:
    """What motion does this mechanism have?  Full cycle and at the given pose.

    Parameters
    ----------
    mechanism : str, path or Mechanism
        A ``gapoc.mechanism/1`` file, a catalogue name, a structure notation
        (see :func:`load`) or a :class:`~gapoc.mechanism.Mechanism`.
    reference_point : "x,y,z" or three numbers, optional
        The reference point o′ on the output link (default: the mechanism's
        own, else a generic point).

    Examples
    --------
    >>> report = analyze("R∥R∥R", reference_point="1,2,3")
    >>> report.platform.type, report.platform.poc, report.dof
    ('2T1R', '[t^2(⊥R1); r^1(∥R1)]', 3)
    >>> report.to_dict()["platform"]["type"], report.inactive_joints
    ('2T1R', ())
    >>> analyze("3-{-P-P-P-R-}").inactive_joints
    ('R14', 'R24', 'R34')
    """
    from .analysis import analyze as run_analysis
    from .report import report_json

    point = _point(reference_point)
    model = load(mechanism)
    return AnalysisReport.from_json(report_json(run_analysis(model, point)))
