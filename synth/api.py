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

import time
from dataclasses import dataclass, field, make_dataclass, replace
from types import MappingProxyType
from typing import Any, Mapping, Sequence

from gapoc.errors import GapocError
from gapoc.mechanism import Mechanism

from .output import OUTPUT_FIELDS
from .ranking import rank_result
from .search import SynthesisResult

__all__ = ["synthesize", "Catalogue", "CatalogueRow", "SYNTHESIS_OPTIONS", "rule_check_text"]

#: the keyword options of :func:`synthesize` and their defaults
SYNTHESIS_OPTIONS = MappingProxyType({
    "branches": None, "max_joints": 5, "helical": False, "allow_redundant": False,
    "allow_idle": False, "mixed": False, "jobs": 1, "backend": "loky", "scheduler": None,
    "progress": False, "cache": True, "max_perpendicular": None,
    "joint_types": ("R", "P", "Pa"), "check_rules": False,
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

    @property
    def disagreements(self) -> tuple:
        """With ``check_rules``: ``(key, engine, rules)`` of every branch pattern where Yang's
        rules and the GA engine differ (empty when they agree): the numbers, else the
        qualified texts where the rules' texts decide, or ``"kept"``/``"dropped"`` where the
        engine's selection and the rules-first selection differ."""
        return self._results[0].disagreements if self._results else ()

    def write(self, out_dir, *, keep_rejected: bool = False, sort: str | None = None,
              filters: Mapping[str, Any] | None = None, page: bool = True,
              jobs: int = 1, cache: bool = True) -> None:
        """Write ``catalogue.csv``, ``mechanisms/<id>.json`` and the page into ``out_dir``.

        The same files as the command line: rows in catalogue order or by the
        ``sort`` column, kept by ``filters`` (see :func:`gapoc.synth.output.write_outputs`);
        ``page`` writes ``index.html`` with ``sketches/`` (drawn by ``jobs`` workers and
        kept in ``$GAPOC_CACHE`` unless ``cache`` is false).
        """
        from .output import write_outputs

        write_outputs(list(self._results), out_dir, keep_rejected=keep_rejected, sort=sort,
                      filters=filters, page=page, jobs=jobs, cache=cache)

    def summary(self) -> str:
        """The terminal summary the CLI prints (one table per target)."""
        from .output import summary_table

        lines = [summary_table(result) for result in self._results]
        if any("rule_disagreements" in result.counts for result in self._results):
            lines.append(rule_check_text(self.disagreements))
        return "\n".join(lines)


def rule_check_text(disagreements, limit: int = 20) -> str:
    """The ``--check-rules`` verdict: agreement, or the patterns where rules and engine differ.

    >>> print(rule_check_text(()))
    check-rules: Yang's rules and the GA engine agree on every pattern
    >>> print(rule_check_text([("R.R|0.0|||", (2, 1, 1, 2), (2, 1, 1, 1))]))
    check-rules: 1 pattern where Yang's rules and the GA engine disagree (engine → rules: numbers dim r t span, text, or selection):
      R.R|0.0|||  (2, 1, 1, 2) → (2, 1, 1, 1)
    """
    if not disagreements:
        return "check-rules: Yang's rules and the GA engine agree on every pattern"
    count = len(disagreements)
    lines = [f"check-rules: {count} pattern{'s' if count != 1 else ''} where Yang's rules and "
             f"the GA engine disagree (engine → rules: numbers dim r t span, text, or "
             f"selection):"]
    lines += [f"  {key}  {engine} → {rules}" for key, engine, rules in disagreements[:limit]]
    if count > limit:
        lines.append(f"  ... {count - limit} more (Catalogue.disagreements lists them all)")
    return "\n".join(lines)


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
    ``max_perpendicular`` (an integer ≥ 0; None: 4 right angles for legs of up to 4
    joints, 1 for longer ones), ``joint_types``, ``check_rules`` (the
    engine on every branch pattern, disagreements with Yang's rules listed by
    :meth:`Catalogue.summary` and ``Catalogue.disagreements``).  An unknown
    option is refused by name.  With ``cache`` (and no ``check_rules``) the whole
    result is kept in ``$GAPOC_CACHE`` and read back by the same targets and options
    (``jobs``, ``backend``, ``scheduler`` and ``progress`` aside, which change how it
    runs, not what it finds); its stage ``seconds`` are then 0.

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
    from .library import build_library
    from .targets import parse_target

    settings = {**SYNTHESIS_OPTIONS, **options}
    settings["joint_types"] = tuple(settings["joint_types"])
    names = target_names(target)
    _check_options(settings)
    store, key, held = _catalogue_store(names, settings)
    if held is not None:
        return _catalogue([rank_result(result) for result in held])
    # one library for the union of the targets: the rules choose once, the engine runs once
    started = time.perf_counter()
    library = build_library(
        settings["max_joints"], helical=settings["helical"],
        allow_redundant=settings["allow_redundant"],
        max_perpendicular=settings["max_perpendicular"], joint_types=settings["joint_types"],
        jobs=settings["jobs"], backend=settings["backend"], scheduler=settings["scheduler"],
        progress=settings["progress"], cache=settings["cache"],
        targets=[parse_target(name) for name in names], check_rules=settings["check_rules"])
    built = round(time.perf_counter() - started, 3)
    results = [run(name, **settings, library=library) for name in names]
    results[0].seconds["library"] = built        # the one library, built before the first
    if store is not None:
        store.update([(key, results)])
        store.save()
    return _catalogue([rank_result(result) for result in results])


#: options that change how a synthesis runs, never what it finds (the same files for every
#: ``jobs`` and backend, with or without a progress bar)
_HOW_NOT_WHAT = ("jobs", "backend", "scheduler", "progress", "cache")


def _catalogue_store(names, settings):
    """``(store, key, results)``: the cache of whole syntheses (``TaskCache`` of kind
    ``catalogues``, keyed by the targets and every option that decides the rows; the file
    is named by the code's digest) and what it holds for this command (None: not held).

    Not used with ``cache=False`` or ``check_rules`` (a check computes everything).
    """
    if not settings["cache"] or settings["check_rules"]:
        return None, None, None
    from .library import cache_directory
    from .task_cache import TaskCache

    key = ("catalogue", tuple(names),
           tuple(sorted((k, repr(v)) for k, v in settings.items() if k not in _HOW_NOT_WHAT)))
    store = TaskCache(cache_directory(), kind="catalogues")
    held = store.results.get(key)
    if held is None:
        return store, key, None
    # the stages took no time in this run: the whole result was read
    return store, key, [replace(result, seconds={stage: 0.0 for stage in result.seconds})
                        for result in held]


def _check_options(settings) -> None:
    """The checks the library would make later, made before it is built."""
    max_joints, jobs, branches = settings["max_joints"], settings["jobs"], settings["branches"]
    if branches is not None and branches < 2:
        raise GapocError(f"branches must be at least 2 for a parallel mechanism, got {branches}")
    if isinstance(max_joints, bool) or not isinstance(max_joints, int) \
            or not 1 <= max_joints <= 6:
        raise GapocError(f"max_joints must be between 1 and 6, got {max_joints}")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise GapocError(f"jobs must be at least 1, got {jobs}")
    unknown = [j for j in settings["joint_types"] if j not in ("R", "P", "Pa", "H")]
    if unknown or not settings["joint_types"]:
        raise GapocError(f"joint_types: unknown joint type(s) "
                         f"{', '.join(map(str, unknown)) or '(none given)'}; "
                         f"choose among R, P, Pa, H")
