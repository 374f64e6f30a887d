"""Writing a synthesis: ``DIR/catalogue.csv``, ``DIR/mechanisms/*.json``, and the page
``DIR/index.html`` with its sketches ``DIR/sketches/*.svg``.

Ids follow the catalogue order (:func:`gapoc.synth.ranking.rank_result`: the
practical score, ``<target>-0001`` is the best row).  Rows are written in
that order or by the ``sort`` column, and ``filters``
(:func:`gapoc.synth.ranking.filter_rows`) keep some of them; a row keeps its
id whatever the order and filters.  The CSV has the
columns :data:`OUTPUT_FIELDS`: the search's columns with ``family`` after
``branch_structures`` and ``joints_per_leg``, ``score`` after
``coupling_degree``.

Everything is first written into a temporary folder inside ``DIR``, then
moved into place (mechanism files, sketches, the page, the CSV last), so an
interrupted run leaves no half-written CSV and the files of two runs never
mix.  The bytes depend on the results only: the same command gives
identical files for every ``jobs``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile

from gapoc.catalogue.csv_io import catalogue_text
from gapoc.errors import GapocError
from gapoc.mechanism_file import dumps_mechanism, write_atomically

from .ranking import check_filters, check_sort, filter_rows, rank_result, sort_rows
from .search import CSV_FIELDS

__all__ = ["write_outputs", "summary_table", "OUTPUT_FIELDS", "FILTERS"]


#: the normal form's columns, after ``leg_classes`` (:mod:`gapoc.synth.normal_form`)
_NORMAL_FORM_FIELDS = ("inactive_joints", "variants", "special_cases")


def _output_fields(fields):
    if "family" in fields:          # the search's columns already have the ranking's
        return tuple(fields)
    out = []
    for name in fields:
        out.append(name)
        if name == "branch_structures":
            out.append("family")
        elif name == "coupling_degree":
            out.extend(("joints_per_leg", "score"))
        elif name == "leg_classes":
            out.extend(_NORMAL_FORM_FIELDS)
    return tuple(out)


#: the columns of ``catalogue.csv``
OUTPUT_FIELDS = _output_fields(CSV_FIELDS)

#: the keyword filters ``write_outputs`` accepts (see :func:`gapoc.synth.ranking.filter_rows`)
FILTERS = ("max_joints_per_leg", "max_over_constraints", "max_kappa", "base_actuated_only",
           "no_parallelogram", "no_inactive")


def _public(row):
    return {k: v for k, v in row.items() if not k.startswith("_")}


def _sketch_chunk(items):
    from gapoc.sketch import sketch_svg

    return [(row_id, sketch_svg(mechanism, actuated=actuated))
            for row_id, mechanism, actuated in items]


def _sketches(rows, mechanisms, texts, jobs, cache=True):
    """Every row's sketch, its actuators (the ``actuation`` column) drawn red.

    A sketch is a function of the mechanism (its file's text ``texts[id]``),
    the actuators and the code: with ``cache`` the drawings are kept in
    ``$GAPOC_CACHE`` (:class:`~gapoc.synth.task_cache.TaskCache`, kind
    ``sketches``) and a warm run draws only what is new.
    """
    from .library import cache_directory
    from .parallel import chunked, run_tasks
    from .task_cache import TaskCache

    store = TaskCache(cache_directory(), kind="sketches") if cache else None
    items, keys = [], {}
    for row in rows:
        actuated = tuple(x.strip() for x in str(row.get("actuation") or "").split(",")
                         if x.strip())
        keys[row["id"]] = (hashlib.sha256(texts[row["id"]].encode()).hexdigest(), actuated)
        if store is None or keys[row["id"]] not in store.results:
            items.append((row["id"], mechanisms[row["id"]], actuated))
    chunks = chunked(items, 24)
    done = run_tasks(_sketch_chunk, chunks, jobs=min(jobs, max(1, len(chunks))),
                     label="sketches") if chunks else []
    drawn = {row_id: svg for chunk in done for row_id, svg in chunk}
    if store is None:
        return drawn
    store.update((keys[row_id], svg) for row_id, svg in drawn.items())
    store.save()
    return {row["id"]: store.results[keys[row["id"]]] for row in rows}


def _move_folder(staging, out_dir, name, files):
    folder = os.path.join(staging, name)
    os.makedirs(folder)
    for filename, text in files.items():
        with open(os.path.join(folder, filename), "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
    target = os.path.join(out_dir, name)
    if os.path.isdir(target):
        shutil.rmtree(target)
    os.replace(folder, target)


def write_outputs(results, out_dir, keep_rejected: bool = False, *, sort: str | None = None,
                  filters=None, page: bool = True, jobs: int = 1, cache: bool = True):
    """Write the rows (and with ``keep_rejected`` the rejected rows) of ``results``.

    ``sort`` is a column of :data:`gapoc.synth.ranking.SORT_COLUMNS` (default: the
    score), ``filters`` a dict of :data:`FILTERS`; with ``page`` the folder also
    gets ``index.html`` and ``sketches/`` (drawn by ``jobs`` workers, kept in
    ``$GAPOC_CACHE`` unless ``cache`` is false).  Returns the written rows.
    Options are checked before anything is written.
    """
    filters = dict(filters or {})
    unknown = sorted(set(filters) - set(FILTERS))
    if unknown:
        raise GapocError(f"filters: unknown filter {', '.join(unknown)}; the filters are "
                         f"{', '.join(FILTERS)}")
    check_filters(**filters)
    check_sort(sort)
    ranked = [rank_result(result) for result in results]
    rows, mechanisms = [], {}
    for result in ranked:
        chosen = result.rows + (result.rejected if keep_rejected else [])
        if sort is not None:
            chosen = sort_rows(chosen, sort)
        for row in filter_rows(chosen, **filters):
            rows.append(_public(row))
            mechanisms[row["id"]] = result.mechanisms[row["id"]]
    texts = {k: dumps_mechanism(m) for k, m in mechanisms.items()}
    sketches = _sketches(rows, mechanisms, texts, jobs, cache) if page else {}
    try:
        os.makedirs(out_dir, exist_ok=True)
        staging = tempfile.mkdtemp(prefix=".gapoc-staging-", dir=out_dir)
    except OSError as error:
        raise GapocError(f"cannot write to {out_dir}: {error.strerror}") from None
    try:
        _move_folder(staging, out_dir, "mechanisms",
                     {f"{k}.json": text for k, text in texts.items()})
        if page:
            from .page import page_html

            _move_folder(staging, out_dir, "sketches",
                         {f"{k}.svg": svg for k, svg in sketches.items()})
            summaries = [(result.target, result.counts) for result in ranked]
            write_atomically(os.path.join(out_dir, "index.html"),
                             page_html(rows, summaries, sketches))
        write_atomically(os.path.join(out_dir, "catalogue.csv"),
                         catalogue_text(rows, OUTPUT_FIELDS))
    except OSError as error:
        raise GapocError(f"cannot write to {out_dir}: {error.strerror}") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return rows


def summary_table(result, limit: int = 25) -> str:
    """A short text table of one target's rows, with the stage counts."""
    c = result.counts
    lines = [f"{result.target}: {c['accepted']} mechanism types "
             f"({c['enumerated']} branch patterns enumerated, {c['kept']} kept, "
             f"{c['branch_candidates']} can contain the target, "
             f"{c['candidate_mechanisms']} candidate mechanisms, "
             f"{c['rejected_by_verification']} rejected by finite motion)"]
    if "twin_groups" in c:
        inactive = sum(1 for r in result.rows if r.get("inactive_joints"))
        lines.append(f"  normal form: {c['rows_before_normal_form']} verified rows, "
                     f"{c['twin_rows']} other writings of {c['twin_groups']} chains in "
                     f"variants, {c['special_cases']} special cases under their family; "
                     f"{inactive} rows with inactive joints")
    if "assembly_rule_disagreements" in c:
        lines.append(f"  check-rules: {c['assembly_rule_disagreements']} assemblies accepted "
                     f"with no pruning that the rules and the bare draw drop")
    if "verified_in_full" in c:
        differ = c["assembly_twin_disagreements"] + c["twin_prediction_disagreements"]
        lines.append(f"  shared by the writings of a chain: {c['assemblies_read_from_a_twin']} "
                     f"assemblies and {c['read_from_a_twin']} verifications read from another "
                     f"writing; {differ} readings differ from their full computation")
    if "mixed_classes" in c:
        lines.append(f"  mixed: {c['mixed_classes']} POC classes of legs, "
                     f"{c['mixed_leg_sets']} class multisets tried, "
                     f"{c.get('mixed_options_vocabulary', 0)} assemblies in the vocabulary, "
                     f"{c.get('mixed_options', 0)} left by the intersection rules, "
                     f"{c.get('mixed_options_drawn_out', 0)} of them refused by the bare draw, "
                     f"{c.get('mixed_options_evaluated', 0)} built, "
                     f"{c['mixed_accepted']} give the target"
                     + (f"; {c['mixed_rule_disagreements']} accepted ones the rules drop"
                        if "mixed_rule_disagreements" in c else ""))
    if result.rows:
        width = max(len(r["structure"]) for r in result.rows[:limit])
        lines.append(f"  {'id':<10} {'structure':<{width}}  dof  κ   known")
        for row in result.rows[:limit]:
            inactive = f"  (inactive {row['inactive_joints']})" \
                if row.get("inactive_joints") else ""
            lines.append((f"  {row['id']:<10} {row['structure']:<{width}}  {row['dof']:<4} "
                          f"{str(row['coupling_degree']):<3} {row['known_mechanism']}"
                          + inactive).rstrip())
        if len(result.rows) > limit:
            lines.append(f"  ... {len(result.rows) - limit} more in the CSV")
    return "\n".join(lines)
