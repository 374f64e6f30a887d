"""The ``synthesize`` command: a thin layer over :func:`gapoc.synth.api.synthesize`."""

from __future__ import annotations

import os
import sys

import click

from gapoc.cli import fail
from gapoc.errors import GapocError

__all__ = ["synthesize"]

#: library parameter -> command-line flag, for error messages
FLAGS = {"max_joints": "--max-joints", "branches": "--branches", "jobs": "--jobs",
         "joint_types": "--joints", "scheduler": "--scheduler", "backend": "--backend",
         "target": "--target", "max_perpendicular": "--max-perpendicular", "sort": "--sort",
         "max_joints_per_leg": "--max-joints-per-leg",
         "max_over_constraints": "--max-over-constraints", "max_kappa": "--max-kappa",
         "no_inactive": "--no-inactive"}


def _target_texts(targets, targets_file) -> list:
    texts = list(targets)
    if targets_file:
        try:
            with open(targets_file, encoding="utf-8") as handle:
                for line in handle:
                    line = line.split("#", 1)[0].strip()
                    if line:
                        texts.append(line)
        except OSError as error:
            raise GapocError(f"cannot read --targets-file {targets_file}: {error.strerror}") \
                from None
    if not texts:
        raise GapocError("give at least one --target (e.g. --target 3T0R) or --targets-file")
    return texts


@click.command(context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--target", "targets", multiple=True, metavar="aTbR",
              help="Target motion, e.g. 3T0R (repeat for several).")
@click.option("--targets-file", type=click.Path(dir_okay=False),
              help="A file with one target per line (# comments).")
@click.option("--out", "out_dir", default="gapoc-catalogue", show_default=True,
              help="Folder for catalogue.csv and mechanisms/.")
@click.option("--branches", type=int, default=None,
              help="Branches per mechanism (default: the target's dimension, at least 2).")
@click.option("--max-joints", type=int, default=5, show_default=True,
              help="Most one-freedom joints per branch (1-6).")
@click.option("--with-helical", is_flag=True, help="Also use helical (H) joints.")
@click.option("--joints", "joint_types", default="R,P,Pa", show_default=True,
              help="Joint types of the branches, comma separated (R, P, Pa, H).")
@click.option("--allow-redundant", is_flag=True, help="Keep rank-degenerate branches.")
@click.option("--allow-idle", is_flag=True, help="Keep mechanisms with idle motions.")
@click.option("--mixed", is_flag=True,
              help="Also mechanisms whose legs are different branch types: every multiset "
                   "of leg POC classes, each leg's conditions against one common d and o, "
                   "pruned by Yang's intersection rules.")
@click.option("--keep-rejected", is_flag=True,
              help="Also write rows that finite motion rejected, with the reason.")
@click.option("--jobs", type=int, default=None, show_default="all cores",
              help="Parallel workers (joblib).")
@click.option("--backend", type=click.Choice(["loky", "dask"]), default="loky",
              show_default=True)
@click.option("--scheduler", metavar="ADDRESS", help="dask.distributed scheduler address.")
@click.option("--no-cache", is_flag=True, help="Recompute everything: branch library, per-task results, sketches, the whole result.")
@click.option("--max-perpendicular", type=int, default=None, metavar="N",
              help="Most right angles (perpendicular class pairs, any two classes) per branch "
                   "pattern.  [default: 4 for legs of up to 4 joints, 1 for longer legs]")
@click.option("--check-rules", is_flag=True,
              help="Run the GA engine on every branch pattern and report where Yang's union "
                   "rules disagree (the rows are the same as without it); search every "
                   "assembly with no pruning too (with --mixed every mixed one) and count "
                   "those the pruning would lose.")
@click.option("--quiet", is_flag=True, help="Print nothing but errors.")
@click.option("--sort", metavar="COLUMN",
              help="Order the CSV and the page by this column (default: the practical score).")
@click.option("--max-joints-per-leg", type=int, metavar="N",
              help="Only rows whose longest leg has at most N one-freedom joints.")
@click.option("--max-over-constraints", type=int, metavar="N",
              help="Only rows with at most N over-constraints.")
@click.option("--max-kappa", type=int, metavar="N", help="Only rows with coupling degree κ ≤ N.")
@click.option("--base-actuated", is_flag=True,
              help="Only rows whose actuators are all the first joint of their leg.")
@click.option("--no-parallelogram", is_flag=True, help="Only rows without a Pa joint.")
@click.option("--no-inactive", is_flag=True,
              help="Only rows without inactive joints (joints no full-cycle motion moves).")
@click.option("--no-page", is_flag=True, help="Do not write index.html and sketches/.")
def synthesize(targets, targets_file, out_dir, branches, max_joints, with_helical, joint_types,
               allow_redundant, allow_idle, mixed, keep_rejected, jobs, backend, scheduler, no_cache,
               max_perpendicular, check_rules, quiet, sort, max_joints_per_leg,
               max_over_constraints, max_kappa, base_actuated, no_parallelogram, no_inactive,
               no_page):
    """Which mechanisms have this motion?  Writes OUT/catalogue.csv, OUT/mechanisms/ and the
    page OUT/index.html with OUT/sketches/."""
    from .api import synthesize as run
    from .ranking import check_filters, check_sort

    filters = {"max_joints_per_leg": max_joints_per_leg,
               "max_over_constraints": max_over_constraints, "max_kappa": max_kappa,
               "base_actuated_only": base_actuated, "no_parallelogram": no_parallelogram,
               "no_inactive": no_inactive}
    progress = sys.stderr.isatty() and not quiet
    if jobs is None:
        jobs = os.cpu_count() or 1
    try:
        check_sort(sort)
        check_filters(**filters)
        texts = _target_texts(targets, targets_file)
        if backend == "dask" and not scheduler:
            raise GapocError("--backend dask needs --scheduler ADDRESS")
        catalogue = run(texts, branches=branches, max_joints=max_joints, helical=with_helical,
                        allow_redundant=allow_redundant, allow_idle=allow_idle, mixed=mixed,
                        jobs=jobs, backend=backend, scheduler=scheduler, progress=progress,
                        cache=not no_cache, max_perpendicular=max_perpendicular,
                        check_rules=check_rules,
                        joint_types=tuple(j.strip() for j in joint_types.split(",")
                                          if j.strip()))
        catalogue.write(out_dir, keep_rejected=keep_rejected, sort=sort, filters=filters,
                        page=not no_page, jobs=jobs, cache=not no_cache)
    except GapocError as error:
        fail(error, FLAGS)
    if not quiet:
        click.echo(catalogue.summary())
        page = "" if no_page else f", {out_dir}/index.html"
        click.echo(f"wrote {out_dir}/catalogue.csv, {out_dir}/mechanisms/{page}")
    elif check_rules and catalogue.disagreements:
        from .api import rule_check_text

        click.echo(rule_check_text(catalogue.disagreements), err=True)
