"""The branch library: every enumerated pattern with its exact POC numbers.

The library does not depend on the target, so one run serves every target,
and it is cached on disk (``$GAPOC_CACHE``, else ``~/.cache/gapoc``): a
record is a pure function of its pattern key and of :data:`LIBRARY_VERSION`.

A pattern is kept for synthesis when it is not rank-degenerate (unless
redundancy is allowed), its relations persist (or are conditional, see
:mod:`gapoc.synth.branches`), and every relation is essential: dropping any
one of them changes the POC, its numbers or its qualifiers (``R⊥P-S`` ties
the translations to the R axis, ``R-P-S`` does not).  P ∥ R, coaxiality
(C) and the concurrency of a U or an S are kept as the literature's design
choices (see :func:`gapoc.synth.branches.weaker_keys`); so are, in a
conditional pattern, the right angles that shape a concurrent group's frame
(:func:`judged_in_the_pm`).

Examples
--------
>>> lib = build_library(3, jobs=1, cache=False)
>>> lib.counts["enumerated"], lib.counts["kept"] > 0
(537, True)
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass

from .branches import BranchRecord, branch_record, branch_records, weaker_relations
from .parallel import chunked, run_tasks
from .patterns import enumerate_patterns, parse_key, pattern_key

__all__ = ["Library", "build_library", "LIBRARY_VERSION", "cache_directory"]

#: bump when a change alters any record
LIBRARY_VERSION = 13

_CHUNK = 400


@dataclass(frozen=True)
class Library:
    records: dict          # key -> BranchRecord, every enumerated pattern
    kept: tuple            # keys kept for synthesis, in enumeration order
    counts: dict


def cache_directory() -> str:
    return os.environ.get("GAPOC_CACHE") or os.path.join(os.path.expanduser("~"), ".cache",
                                                         "gapoc")


def _cache_path(max_joints, helical, max_perpendicular, joint_types):
    kinds = "".join(sorted(joint_types))
    name = (f"branches-v{LIBRARY_VERSION}-j{max_joints}-h{int(helical)}-p{max_perpendicular}"
            f"-{kinds}.json")
    return os.path.join(cache_directory(), name)


def _load_cache(path):
    try:
        with open(path, encoding="utf-8") as handle:
            rows = json.load(handle)
        return {row["key"]: BranchRecord(**row) for row in rows}
    except (OSError, ValueError, TypeError, KeyError):
        return None


def _save_cache(path, records):
    from gapoc.mechanism_file import write_atomically

    try:
        write_atomically(path, json.dumps([asdict(r) for r in records.values()]))
    except OSError:
        pass  # a cache that cannot be written only costs time


def judged_in_the_pm(pattern, dropped) -> bool:
    """Whether a right angle of a conditional pattern shapes a concurrent group's frame.

    The right angles among a group's axes, and those of a class ⊥ every
    axis of a group (the normal of a U's plane) to anything, matter while
    the leg moves as the PM lets it (both U axes turning), which the leg's
    POC at a generic pose cannot show: ``P-P-U`` with P2 ⊥ both U axes has
    the POC of P2 ⊥ the second alone.  The PM's verification judges them.

    >>> from gapoc.axis_pattern import parse_key
    >>> judged_in_the_pm(parse_key("P.P.R.R|0.1.2.3|1-2,1-3|2-3|"), {1, 2})
    True
    >>> judged_in_the_pm(parse_key("P.P.R.R|0.1.2.3|0-2,1-3|2-3|"), {0, 2})
    False
    """
    if len(dropped) != 2 or tuple(sorted(dropped)) not in pattern.perpendicular:
        return False
    for group in pattern.concurrent:
        axes = {pattern.classes[i] for i in group}
        if set(dropped) <= axes:
            return True
        normals = {x for x in set(pattern.classes) - axes
                   if all(tuple(sorted((x, c))) in pattern.perpendicular for c in axes)}
        if set(dropped) & normals:
            return True
    return False


def _essential(key, records):
    """Whether dropping any one relation changes the leg's POC.

    A conditional record (relations that only the PM's motion keeps) keeps
    the right angles that shape a concurrent group's frame
    (:func:`judged_in_the_pm`) whatever the leg's POC says.
    """
    record = records[key]
    pattern = parse_key(key) if record.conditional else None
    for weaker, dropped in weaker_relations(key).items():
        if pattern is not None and judged_in_the_pm(pattern, dropped):
            continue
        other = records.get(weaker)
        if other is None:
            other = branch_record(weaker)
            records[weaker] = other
        if other.dim and other.numbers == record.numbers and other.text == record.text:
            return False
    return True


def build_library(max_joints: int = 5, *, helical: bool = False, allow_redundant: bool = False,
                  max_perpendicular: int = 4, joint_types=("R", "P", "Pa"), jobs: int = 1,
                  backend: str = "loky", scheduler=None, progress: bool = False,
                  cache: bool = True) -> Library:
    """Enumerate patterns, compute their records (cached), and keep the useful ones."""
    keys = [pattern_key(p) for p in enumerate_patterns(max_joints, helical,
                                                       max_perpendicular=max_perpendicular,
                                                       joint_types=joint_types)]
    path = _cache_path(max_joints, helical, max_perpendicular, joint_types)
    records = _load_cache(path) if cache else None
    if records is None or any(k not in records for k in keys):
        chunks = chunked(keys, _CHUNK)
        results = run_tasks(branch_records, chunks, jobs=jobs, backend=backend,
                            scheduler=scheduler, label="branches", progress=progress)
        records = {r.key: r for chunk in results for r in chunk}
        if cache:
            _save_cache(path, records)
    usable = [k for k in keys if records[k].dim
              and (allow_redundant or not records[k].degenerate)
              and (records[k].persistent or records[k].conditional)]
    kept = tuple(k for k in usable if _essential(k, records))
    counts = {"enumerated": len(keys),
              "rank_degenerate": sum(1 for k in keys if records[k].degenerate),
              "not_persistent": sum(1 for k in keys if not records[k].persistent
                                    and not records[k].conditional),
              "conditional": sum(1 for k in keys if records[k].conditional),
              "inessential_relations": len(usable) - len(kept),
              "kept": len(kept)}
    return Library(records, kept, counts)
