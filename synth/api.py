"""The synthesiser's Python face: ``synthesize(target, **options) -> Catalogue``.

:func:`synthesize` runs :func:`gapoc.synth.search.synthesize` for one or
several targets and returns a frozen :class:`Catalogue`: its ``rows`` are
:class:`CatalogueRow` values, one attribute per column of ``catalogue.csv``
plus the row's :class:`~gapoc.mechanism.Mechanism`; ``write(dir)`` writes the
same files as ``synthesize --target ... --out dir``.

Examples
--------
>>> catalogue = synthesize("1T0R", max_joints=2, jobs=1, cache=False)
>>> catalogue.counts["accepted"] == len(catalogue.rows) > 0
True
>>> row = catalogue.rows[0]
>>> row.id, row.type, row.dof, row.verified
('1T0R-0001', '1T0R', 1, True)
>>> len(row.mechanism.branches) == row.n_branches
True
"""

from __future__ import annotations

from dataclasses import dataclass, field, make_dataclass
from types import MappingProxyType
from typing import Any, Mapping, Sequence

from gapoc.errors import GapocError
from gapoc.mechanism import Mechanism

from .output import OUTPUT_FIELDS
from .ranking import rank_result
from .search import SynthesisResult

__all__ = ["synthesize", "Catalogue", "CatalogueRow", "SYNTHESIS_OPTIONS"]

#: the keyword options of :func:`synthesize` and their defaults
SYNTHESIS_OPTIONS = MappingProxyType({
    "branches": None, "max_joints": 5, "helical": False, "allow_redundant": False,
    "allow_idle": False, "mixed": False, "jobs": 1, "backend": "loky", "scheduler": None,
    "progress": False, "cache": True, "max_perpendicular": 4,
    "joint_types": ("R", "P", "Pa"),
})

CatalogueRow = make_dataclass(
    "CatalogueRow",
    [(name, Any) for name in OUTPUT_FIELDS] + [("mechanism", Mechanism, field(repr=False,
                                                                           compare=False))],
    frozen=True)
CatalogueRow.__module__ = __name__
CatalogueRow.__doc__ = (
    "One row of a catalogue: an attribute per CSV column "
    f"({', '.join(OUTPUT_FIELDS)}) and ``mechanism``, the row's generic instance.")


def _row(data: Mapping[str, Any], mechanism: Mechanism) -> "CatalogueRow":
    values = {name: data.get(name) for name in OUTPUT_FIELDS}
    return CatalogueRow(**values, mechanism=mechanism)


@dataclass(frozen=True)
class Catalogue:
    """The result of a synthesis: rows, rejected rows, stage counts; :meth:`write` saves it.

    ``counts`` are the stage counts of the target (SPEC §4 summary: ``enumerated``,
    ``kept``, ``branch_candidates``, ``candidate_mechanisms``, ``accepted``, …)
    when there is one target; with several, ``counts_by_target`` has each.
    """

    targets: tuple
    rows: tuple
    rejected: tuple
    counts_by_target: Mapping[str, Mapping[str, int]]
    seconds_by_target: Mapping[str, Mapping[str, float]]
    _results: tuple = field(repr=False, compare=False)

    @property
    def counts(self) -> Mapping[str, int]:
        """The stage counts of the only target (see ``counts_by_target`` for several)."""
        if len(self.targets) != 1:
            raise GapocError(f"counts: this catalogue has {len(self.targets)} targets "
                             f"({', '.join(self.targets)}); read counts_by_target[target]")
        return self.counts_by_target[self.targets[0]]

    def write(self, out_dir, *, keep_rejected: bool = False, sort: str | None = None,
              filters: Mapping[str, Any] | None = None, page: bool = True,
              jobs: int = 1) -> None:
        """Write ``catalogue.csv``, ``mechanisms/<id>.json`` and the page into ``out_dir``.

        The same files as the command line: rows in catalogue order or by the
        ``sort`` column, kept by ``filters`` (see :func:`gapoc.synth.output.write_outputs`);
        ``page`` writes ``index.html`` with ``sketches/`` (drawn by ``jobs`` workers).
        """
        from .output import write_outputs

        write_outputs(list(self._results), out_dir, keep_rejected=keep_rejected, sort=sort,
                      filters=filters, page=page, jobs=jobs)

    def summary(self) -> str:
        """The terminal summary the CLI prints (one table per target)."""
        from .output import summary_table

        return "\n".join(summary_table(result) for result in self._results)


def _catalogue(results: Sequence[SynthesisResult]) -> Catalogue:
    rows = tuple(_row(r, result.mechanisms[r["id"]]) for result in results for r in result.rows)
    rejected = tuple(_row(r, result.mechanisms[r["id"]])
                     for result in results for r in result.rejected)
    return Catalogue(
        targets=tuple(result.target for result in results), rows=rows, rejected=rejected,
        counts_by_target=MappingProxyType({r.target: MappingProxyType(dict(r.counts))
                                           for r in results}),
        seconds_by_target=MappingProxyType({r.target: MappingProxyType(dict(r.seconds))
                                            for r in results}),
        _results=tuple(results))


def target_names(target: str | Sequence[str]) -> list[str]:
    """The canonical names of one target or several, duplicates dropped, order kept.

    >>> target_names(["3t0r", "3T0R", "1T2R"])
    ['3T0R', '1T2R']
    """
    from .targets import parse_target, target_name

    texts = [target] if isinstance(target, str) else list(target)
    if not texts:
        raise GapocError("target: give at least one target such as '3T0R'")
    names = []
    for text in texts:
        if not isinstance(text, str):
            raise GapocError(f"target: expected a text such as '3T0R', got {text!r}")
        name = target_name(*parse_target(text))
        if name not in names:
            names.append(name)
    return names


def synthesize(target: str | Sequence[str], **options: Any) -> Catalogue:
    """Which mechanisms have this motion?  One target (``"3T0R"``) or several.

    Options (keywords, defaults in :data:`SYNTHESIS_OPTIONS`): ``branches``,
    ``max_joints``, ``helical``, ``allow_redundant``, ``allow_idle``,
    ``mixed``, ``jobs``, ``backend``, ``scheduler``, ``progress``, ``cache``,
    ``max_perpendicular``, ``joint_types``.  An unknown option is refused by name.

    >>> synthesize("3T0R", max_joint=3)
    Traceback (most recent call last):
    ...
    gapoc.errors.GapocError: unknown option max_joint; the options are branches, ...
    """
    from .search import synthesize as run

    unknown = sorted(set(options) - set(SYNTHESIS_OPTIONS))
    if unknown:
        raise GapocError(f"unknown option {', '.join(unknown)}; the options are "
                         f"{', '.join(SYNTHESIS_OPTIONS)}")
    settings = {**SYNTHESIS_OPTIONS, **options}
    settings["joint_types"] = tuple(settings["joint_types"])
    return _catalogue([rank_result(run(name, **settings)) for name in target_names(target)])
