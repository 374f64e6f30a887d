"""Writing a synthesis: ``DIR/catalogue.csv`` and ``DIR/mechanisms/*.json``.

Everything is first written into a temporary folder inside ``DIR``, then
moved into place (mechanism files first, the CSV last), so an interrupted
run leaves no half-written CSV and the files of two runs never mix.  The
bytes depend on the results only: the same command gives identical files.
"""

from __future__ import annotations

import os
import shutil
import tempfile

from gapoc.catalogue.csv_io import catalogue_text
from gapoc.errors import GapocError
from gapoc.mechanism_file import dumps_mechanism, write_atomically

from .search import CSV_FIELDS

__all__ = ["write_outputs", "summary_table"]


def _public(row):
    return {k: v for k, v in row.items() if not k.startswith("_")}


def write_outputs(results, out_dir, keep_rejected: bool = False):
    """Write the rows (and with ``keep_rejected`` the rejected rows) of ``results``."""
    rows, files = [], {}
    for result in results:
        chosen = result.rows + (result.rejected if keep_rejected else [])
        for row in chosen:
            rows.append(_public(row))
            files[row["id"]] = dumps_mechanism(result.mechanisms[row["id"]])
    try:
        os.makedirs(out_dir, exist_ok=True)
        staging = tempfile.mkdtemp(prefix=".gapoc-staging-", dir=out_dir)
    except OSError as error:
        raise GapocError(f"cannot write to {out_dir}: {error.strerror}") from None
    try:
        mechanisms = os.path.join(staging, "mechanisms")
        os.makedirs(mechanisms)
        for row_id, text in files.items():
            with open(os.path.join(mechanisms, f"{row_id}.json"), "w", encoding="utf-8",
                      newline="\n") as handle:
                handle.write(text)
        target_dir = os.path.join(out_dir, "mechanisms")
        if os.path.isdir(target_dir):
            shutil.rmtree(target_dir)
        os.replace(mechanisms, target_dir)
        write_atomically(os.path.join(out_dir, "catalogue.csv"), catalogue_text(rows, CSV_FIELDS))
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
    if "mixed_classes" in c:
        lines.append(f"  mixed: {c['mixed_classes']} POC classes of legs, "
                     f"{c['mixed_leg_sets']} class multisets tried, "
                     f"{c['mixed_accepted']} give the target")
    if result.rows:
        width = max(len(r["structure"]) for r in result.rows[:limit])
        lines.append(f"  {'id':<10} {'structure':<{width}}  dof  κ   known")
        for row in result.rows[:limit]:
            lines.append(f"  {row['id']:<10} {row['structure']:<{width}}  {row['dof']:<4} "
                         f"{str(row['coupling_degree']):<3} {row['known_mechanism']}")
        if len(result.rows) > limit:
            lines.append(f"  ... {len(result.rows) - limit} more in the CSV")
    return "\n".join(lines)
