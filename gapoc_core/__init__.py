"""gapoc: POC sets of robot mechanisms in geometric algebra, and type synthesis.

Two questions, two calls:

>>> import gapoc
>>> report = gapoc.analyze("delta")            # what motion does this mechanism have?
>>> report.platform.type, report.dof
('3T0R', 3)
>>> catalogue = gapoc.synthesize("1T0R", max_joints=2, jobs=1, cache=False)
>>> catalogue.rows[0].type, catalogue.counts["accepted"] == len(catalogue.rows)
('1T0R', True)

Also :func:`load` (a file, a catalogue name or a notation to a
:class:`Mechanism`), :func:`derive` (the symbolic derivation),
:func:`parse_structure` and :func:`build_mechanism` (the structure notation).
``report.to_dict()`` is what ``gapoc analyze --json`` prints;
``catalogue.write(dir)`` writes what ``synthesize --out dir`` writes.

Layout: the source folders are installed under this one import name
(``pyproject.toml``, ``[tool.setuptools] package-dir``)::

    gapoc_core/  ->  gapoc             the engine: exact algebra, G^6 blades, mechanisms,
                                       finite motion, POC read-out, analysis, notation, CLI
    rules/       ->  gapoc.rules       Yang's rules and formulas (DOF, actuation, κ, union)
    catalogue/   ->  gapoc.catalogue   named mechanisms, catalogue CSV files
    synth/       ->  gapoc.synth       the type synthesiser

Lower layers never import higher ones: the engine does not import
``gapoc.synth``; :func:`synthesize` is loaded from it on first use.
"""

from __future__ import annotations

from .api import (POC, Actuation, AnalysisReport, BranchPOC, PoseReport, analyze,
                  build_mechanism, derive, load, parse_structure)
from .errors import GapocError, MechanismError, MotionError, NotationError, TargetError
from .mechanism import Branch, Joint, Mechanism

__all__ = ["analyze", "synthesize", "load", "derive", "parse_structure", "build_mechanism",
           "AnalysisReport", "POC", "BranchPOC", "PoseReport", "Actuation",
           "Catalogue", "CatalogueRow", "Mechanism", "Branch", "Joint",
           "GapocError", "MechanismError", "NotationError", "TargetError", "MotionError"]

_SYNTHESIS_NAMES = ("synthesize", "Catalogue", "CatalogueRow")


def __getattr__(name: str):
    # the synthesiser is a higher layer: imported on first use only
    if name in _SYNTHESIS_NAMES:
        from gapoc.synth import api

        return getattr(api, name)
    raise AttributeError(f"module 'gapoc' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_SYNTHESIS_NAMES))
