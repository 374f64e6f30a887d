"""The branch library: the enumerated patterns with their exact POC numbers.

Yang's union rules decide first.  :func:`gapoc.rules.union.predict_poc`
gives every enumerated pattern its numbers (dim, r, t, span) and its
qualified text symbolically, and the rules make the comparisons with the
weaker patterns (:func:`rule_screen`): with ``targets``, a pattern that can
take part in one of them (at least ``a`` translations and ``b`` rotations,
dim < 6 unless the target is 6-dimensional, not rank-degenerate unless
redundancy is allowed) and that a weaker pattern matches in numbers and
text is inessential by the rules alone (``counts["inessential_by_rules"]``;
texts decide where they are the engine's, :func:`texts_decide`).  Only the
rest, and the weaker patterns the rules could not tell apart from them, go
to the GA engine (:func:`gapoc.synth.branches.branch_record`), which
computes their records exactly: persistence and the qualified POC text need
an instance; where the engine's record is not the rules' prediction, the
engine compares with every weaker pattern.  Without ``targets`` the engine
computes every pattern (the whole library).  With ``check_rules`` the engine
computes every pattern and every weaker pattern, the selection is made from
the engine's records alone, and ``Library.disagreements``
(``counts["rule_disagreements"]``) lists every pattern whose predicted
numbers (or deciding text) differ from the engine's, and every pattern that
the engine's selection and the rules-first selection on the same records do
not both keep.

Records are cached on disk per key (``$GAPOC_CACHE``, else
``~/.cache/gapoc``; records accumulate in one file per enumeration): a
record is a pure function of its pattern key and of :data:`LIBRARY_VERSION`.
The selection itself (kept keys and counts) is cached per options and
targets, keyed also by a hash of the rule and pattern sources, so a warm
run neither enumerates nor predicts.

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
>>> ruled = build_library(3, jobs=1, cache=False, targets=[(3, 0)])
>>> ruled.counts["engine_records"] < ruled.counts["enumerated"] == 537
True
>>> set(ruled.kept) == {k for k in lib.kept if lib.records[k].translations >= 3
...                     and lib.records[k].dim < 6}
True
>>> checked = build_library(3, jobs=1, cache=False, targets=[(3, 0)], check_rules=True)
>>> checked.kept == ruled.kept, checked.counts["rule_disagreements"], checked.disagreements
(True, 0, ())
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from gapoc.errors import GapocError

from .branches import (BranchRecord, branch_record, branch_records, weaker_keys,
                       weaker_relations)
from .parallel import chunked, run_tasks
from .patterns import enumerate_patterns, parse_key, pattern_key

__all__ = ["Library", "build_library", "LIBRARY_VERSION", "cache_directory", "can_take_part",
           "can_reach", "rule_screen", "check_targets", "comparable_text", "texts_decide"]

#: bump when a change alters any record
LIBRARY_VERSION = 14

_CHUNK = 400

_AXIS_NAME = re.compile(r"\b(?:Pa|R|P|H|A)(\d+)")


@dataclass(frozen=True)
class Library:
    records: dict          # key -> BranchRecord: every pattern this selection read
    kept: tuple            # keys kept for synthesis, in enumeration order
    counts: dict
    disagreements: tuple = ()   # (key, engine, rules): numbers, texts or verdicts


def cache_directory() -> str:
    return os.environ.get("GAPOC_CACHE") or os.path.join(os.path.expanduser("~"), ".cache",
                                                         "gapoc")


def _cache_path(max_joints, helical, max_perpendicular, joint_types):
    kinds = "".join(sorted(joint_types))
    right_angles = "auto" if max_perpendicular is None else max_perpendicular
    name = (f"branches-v{LIBRARY_VERSION}-j{max_joints}-h{int(helical)}-p{right_angles}"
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


def _source_digest() -> str:
    """A hash of the sources a selection depends on: the rules, patterns, branches, library."""
    import gapoc.rules

    here = Path(__file__).resolve().parent
    files = sorted(Path(gapoc.rules.__file__).resolve().parent.glob("*.py"))
    files += [here / "patterns.py", here / "branches.py", here / "library.py"]
    digest = hashlib.sha256()
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _selection_path(options) -> str:
    text = json.dumps(options, sort_keys=True)
    name = hashlib.sha256(f"{text}#{_source_digest()}".encode()).hexdigest()[:20]
    return os.path.join(cache_directory(), f"selection-v{LIBRARY_VERSION}-{name}.json")


def _load_selection(path, records_path):
    """A cached selection with the records it read, or None."""
    try:
        with open(path, encoding="utf-8") as handle:
            saved = json.load(handle)
        kept, counts, read = tuple(saved["kept"]), dict(saved["counts"]), saved["read"]
    except (OSError, ValueError, TypeError, KeyError):
        return None
    store = _load_cache(records_path)
    if store is None or any(k not in store for k in read):
        return None
    return Library({k: store[k] for k in read}, kept, counts)


def check_targets(targets) -> tuple:
    """The targets as a sorted tuple of ``(a, b)`` pairs, checked.

    >>> check_targets([(3, 0), (0, 3), (3, 0)])
    ((0, 3), (3, 0))
    >>> check_targets([(4, 0)])
    Traceback (most recent call last):
    ...
    gapoc.errors.GapocError: targets must be (a, b) pairs with 0 ≤ a, b ≤ 3 and a + b ≥ 1, got (4, 0)
    """
    out = set()
    for target in targets:
        try:
            a, b = (int(x) for x in target)
        except (TypeError, ValueError):
            raise GapocError(f"targets must be (a, b) pairs such as (3, 0), got {target!r}") \
                from None
        if not (0 <= a <= 3 and 0 <= b <= 3 and a + b >= 1):
            raise GapocError(f"targets must be (a, b) pairs with 0 ≤ a, b ≤ 3 and a + b ≥ 1, "
                             f"got {target!r}")
        out.add((a, b))
    if not out:
        raise GapocError("targets must name at least one (a, b) pair")
    return tuple(sorted(out))


def can_take_part(numbers, freedom: int, targets, allow_redundant: bool = False) -> bool:
    """Whether a branch with these POC numbers can be a leg of a mechanism of some target.

    The test of :func:`gapoc.synth.search.branch_candidates` (at least ``a``
    translations and ``b`` rotations, dim < 6 unless the target is
    6-dimensional) and of the library (an instance exists, not
    rank-degenerate unless ``allow_redundant``).

    >>> can_take_part((3, 0, 3, 3), 3, [(3, 0)]), can_take_part((3, 1, 2, 2), 3, [(3, 0)])
    (True, False)
    >>> can_take_part((3, 1, 2, 2), 4, [(2, 1)]), can_take_part((3, 1, 2, 2), 4, [(2, 1)], True)
    (False, True)
    """
    dim, rotations, translations, _ = numbers
    if not dim or (dim < freedom and not allow_redundant):
        return False
    return any(translations >= a and rotations >= b and (dim < 6 or a + b == 6)
               for a, b in targets)


def comparable_text(text: str) -> str:
    """A qualified POC text with every axis named ``A`` and its number, as the engine
    names them (the rules write ``R1``, ``P2``, ``Pa3``): rules and engine compare.

    >>> comparable_text("[t^3; r^2(∥◇(R1,Pa3))]")
    '[t^3; r^2(∥◇(A1,A3))]'
    """
    return _AXIS_NAME.sub(r"A\1", text)


def rule_screen(task):
    """The rules' verdict on a chunk of keys: ``[(numbers, text, ties or None), ...]``.

    ``task`` is ``(keys, targets, allow_redundant)``.  For each key, its
    predicted numbers and text (:func:`comparable_text`) and, when it can
    take part in a target, its **ties** ``[(weaker key, decides), ...]``:
    the weaker keys (:func:`gapoc.synth.branches.weaker_relations`) that the
    rules give the same numbers, which alone can make one of its relations
    inessential.  The rules also compare the texts where their text is the
    engine's (:func:`texts_decide`): there a tie with another text is no tie,
    and a tie with the same text **decides** (the key is inessential) unless
    the relation it drops is one the PM judges (:func:`judged_in_the_pm`;
    the engine's record says whether the key is conditional).  The other
    ties go to the engine.

    >>> rule_screen((["R.R.R|0.0.0|||", "P.P.P|0.1.2|||"], [(3, 0)], False))
    [((3, 1, 2, 2), '[t^2(⊥A1); r^1(∥A1)]', None), ((3, 0, 3, 3), '[t^3; r^0]', [])]
    >>> rule_screen((["P.P.P|0.1.2|0-1||"], [(3, 0)], False))     # P1 ⊥ P2 changes nothing
    [((3, 0, 3, 3), '[t^3; r^0]', [('P.P.P|0.1.2|||', True)])]
    """
    from gapoc.rules.union import predict_key, predict_poc

    keys, targets, allow_redundant = task
    predicted = {}

    def verdict_of(key, pattern=None):    # weaker keys repeat across a chunk
        if key not in predicted:
            poc = predict_poc(pattern) if pattern is not None else predict_key(key)
            predicted[key] = (poc.numbers, comparable_text(poc.text))
        return predicted[key]

    out = []
    for key in keys:
        pattern = parse_key(key)
        if not can_reach(pattern, targets):
            out.append((None, None, None))
            continue
        numbers, text = verdict_of(key, pattern)
        if not can_take_part(numbers, pattern.size, targets, allow_redundant):
            out.append((numbers, text, None))
            continue
        ties = []
        for weaker, dropped in weaker_relations(key).items():
            other_numbers, other_text = verdict_of(weaker)
            if other_numbers != numbers:
                continue
            if not texts_decide(numbers):
                ties.append((weaker, False))
            elif other_text == text:
                ties.append((weaker, not judged_in_the_pm(pattern, dropped)))
        out.append((numbers, text, ties))
    return out


def texts_decide(numbers) -> bool:
    """Whether the rules' qualified text is the engine's for a pattern with these numbers.

    Rule 1 qualifies the rotations exactly (the directions of the rotation
    classes); the rules do not always qualify a translation subspace of
    dimension 1 or 2 (``R-R∥R-R`` with R1 ⊥ R2 spans ``t^1(⊥◇(A1,A2))``,
    the rules write ``t^1``), so their texts decide only with three
    translations, which need no qualifier.

    >>> texts_decide((3, 0, 3, 3)), texts_decide((4, 3, 1, 3))
    (True, False)
    """
    return numbers[2] == 3


def can_reach(pattern, targets) -> bool:
    """Whether the pattern's joints alone leave room for some target (no rule applied yet).

    Rule 1 bounds the rotations by the number of rotation classes (R, H), and
    ``dim`` is at most the number of joints: a pattern below both bounds for
    every target is never predicted.

    >>> from gapoc.synth.patterns import parse_key
    >>> [can_reach(parse_key(k), [(1, 2)]) for k in ("P.R.R|0.1.2|||", "R.R.P|0.0.1|||")]
    [True, False]
    """
    rotation_classes = len({c for kind, c in zip(pattern.kinds, pattern.classes)
                            if kind in ("R", "H")})
    return any(pattern.size >= a + b and min(3, rotation_classes) >= b for a, b in targets)


def _predicted(keys):
    """The rules' ``(numbers, comparable text)`` of each key."""
    from gapoc.rules.union import predict_key

    return [(p.numbers, comparable_text(p.text)) for p in map(predict_key, keys)]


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


def _essential(key, records, weaker=None, store=None):
    """Whether dropping any one relation changes the leg's POC: no weaker pattern
    (``weaker``, else every one) has this record's numbers and text.

    A conditional record (relations that only the PM's motion keeps) keeps
    the right angles that shape a concurrent group's frame
    (:func:`judged_in_the_pm`) whatever the leg's POC says.  A weaker record
    not in ``records`` is read from ``store`` (the cache) or computed, and
    added to both.
    """
    record = records[key]
    pattern = parse_key(key) if record.conditional else None
    relations = weaker_relations(key)
    for other_key in relations if weaker is None else weaker:
        if pattern is not None and judged_in_the_pm(pattern, relations[other_key]):
            continue
        other = records.get(other_key)
        if other is None:
            other = (store or {}).get(other_key) or branch_record(other_key)
            records[other_key] = other
            if store is not None:
                store[other_key] = other
        if other.dim and other.numbers == record.numbers and other.text == record.text:
            return False
    return True


def build_library(max_joints: int = 5, *, helical: bool = False, allow_redundant: bool = False,
                  max_perpendicular: int | None = None, joint_types=("R", "P", "Pa"), jobs: int = 1,
                  backend: str = "loky", scheduler=None, progress: bool = False,
                  cache: bool = True, targets=None, check_rules: bool = False) -> Library:
    """Enumerate patterns, let the rules choose, compute the engine's records, keep the useful.

    ``targets`` (``[(a, b), ...]``, the union of a run's targets): only what
    can take part in one of them reaches the engine and the selection (patterns
    whose joints leave no room for any target, :func:`can_reach`, are not even
    predicted; ``counts["ruled_out"]`` counts both); None: every pattern (the
    whole library, ``counts["rank_degenerate"]`` among them).  ``check_rules``: the engine on
    every pattern, disagreements with the rules listed.
    """
    if max_perpendicular is not None and (
            isinstance(max_perpendicular, bool) or not isinstance(max_perpendicular, int)
            or max_perpendicular < 0):
        raise GapocError(f"max_perpendicular must be an integer ≥ 0 or None (by leg length), "
                         f"got {max_perpendicular!r}")
    targets = None if targets is None else check_targets(targets)
    records_path = _cache_path(max_joints, helical, max_perpendicular, joint_types)
    selection_path = None
    if targets is not None and not check_rules and cache:
        selection_path = _selection_path({
            "max_joints": max_joints, "helical": helical, "allow_redundant": allow_redundant,
            "max_perpendicular": max_perpendicular, "joint_types": sorted(joint_types),
            "targets": targets})
        warm = _load_selection(selection_path, records_path)
        if warm is not None:
            return warm
    keys = [pattern_key(p) for p in enumerate_patterns(max_joints, helical,
                                                       max_perpendicular=max_perpendicular,
                                                       joint_types=joint_types)]
    cached = (_load_cache(records_path) if cache else None) or {}
    store = dict(cached)        # every record known: the cache file's and the new ones

    def chunk_size(count):        # at least four chunks a worker, so no worker waits long
        return max(25, min(_CHUNK, count // (4 * jobs) + 1))

    def run(function, tasks, label):
        return run_tasks(function, tasks, jobs=jobs, backend=backend, scheduler=scheduler,
                         label=label, progress=progress)

    def compute(needed):
        missing = [k for k in needed if k not in store]
        for chunk in run(branch_records, chunked(missing, chunk_size(len(missing))), "branches"):
            store.update((r.key, r) for r in chunk)
        return {k: store[k] for k in needed}

    if targets is None or check_rules:
        library = _engine_library(keys, store, compute, run, targets, allow_redundant,
                                  check_rules)
        if check_rules and targets is not None:   # the rules' comparisons on the same records
            library = _selection_check(library, _rules_first_library(
                keys, dict(store), compute, run, targets, allow_redundant,
                chunk_size(len(keys))))
    else:
        library = _rules_first_library(keys, store, compute, run, targets, allow_redundant,
                                       chunk_size(len(keys)))
    if cache and len(store) > len(cached):
        _save_cache(records_path, store)
    if selection_path is not None:
        from gapoc.mechanism_file import write_atomically

        try:
            write_atomically(selection_path, json.dumps({
                "kept": list(library.kept), "counts": library.counts,
                "read": list(library.records)}))
        except OSError:
            pass
    return library


def _select(candidates, records, allow_redundant, weaker_of, store):
    """The kept keys among ``candidates`` and the counts of what was left out."""
    usable = [k for k in candidates if records[k].dim
              and (allow_redundant or not records[k].degenerate)
              and (records[k].persistent or records[k].conditional)]
    kept = tuple(k for k in usable if _essential(k, records, weaker_of(k), store))
    return kept, {
        "not_persistent": sum(1 for k in candidates if not records[k].persistent
                              and not records[k].conditional),
        "conditional": sum(1 for k in candidates if records[k].conditional),
        "inessential_relations": len(usable) - len(kept),
        "kept": len(kept)}


def _rules_first_library(keys, store, compute, run, targets, allow_redundant, size):
    screened = [item for chunk in run(rule_screen, [(chunk, targets, allow_redundant)
                                                    for chunk in chunked(keys, size)],
                                      "rules")
                for item in chunk]
    verdicts = {k: (numbers, text) for k, (numbers, text, t) in zip(keys, screened)
                if t is not None}
    ties = {k: t for k, (_, _, t) in zip(keys, screened) if t is not None}
    # the rules compare with the weaker patterns; what they cannot decide goes to the engine
    survivors = [k for k in keys if k in ties and not any(decides for _, decides in ties[k])]
    judged = {k: [w for w, _ in ties[k]] for k in survivors}
    records = compute(list(dict.fromkeys(survivors + [w for k in survivors for w in judged[k]])))
    # the engine's numbers decide: a candidate the engine places elsewhere is dropped
    candidates = [k for k in survivors if can_take_part(records[k].numbers, records[k].freedom,
                                                        targets, allow_redundant)]

    def weaker_of(key):
        """The ties left to the engine, or every weaker pattern where the engine's record
        is not the rules' prediction (their comparisons do not hold there)."""
        return judged[key] if _agrees(records[key], *verdicts[key]) else None

    kept, counts = _select(candidates, records, allow_redundant, weaker_of, store)
    by_rules = len(ties) - len(survivors)
    counts = {"enumerated": len(keys),
              "ruled_out": len(keys) - len(ties),
              "engine_records": len(set(survivors) | {w for t in judged.values() for w in t}),
              "inessential_by_rules": by_rules,
              **counts,
              "inessential_relations": counts["inessential_relations"] + by_rules}
    return Library(records, kept, counts)


def _engine_library(keys, store, compute, run, targets, allow_redundant, check_rules):
    records = compute(keys)
    candidates = keys if targets is None else [
        k for k in keys if can_take_part(records[k].numbers, records[k].freedom, targets,
                                         allow_redundant)]
    checked = list(keys)
    if check_rules:   # every weaker pattern too, in parallel, before the selection reads them
        checked = list(dict.fromkeys(keys + [w for k in candidates for w in weaker_keys(k)]))
        records = compute(checked)
    kept, counts = _select(candidates, records, allow_redundant, lambda key: None, store)
    counts = {"enumerated": len(keys),
              # with targets, as the rules-first path: what cannot take part, in one number
              **({"rank_degenerate": sum(1 for k in keys if records[k].degenerate)}
                 if targets is None else {"ruled_out": len(keys) - len(candidates)}),
              **({"engine_records": len(checked)} if check_rules else {}),
              **counts}
    disagreements = ()
    if check_rules:
        predicted = [v for chunk in run(_predicted, chunked(checked, _CHUNK), "rules")
                     for v in chunk]
        disagreements = tuple(_disagreements(checked, records, predicted))
        counts["rule_disagreements"] = len(disagreements)
    return Library(records, kept, counts, disagreements)


def _agrees(record, numbers, text) -> bool:
    """Whether the engine's record is the rules' prediction: the same numbers and, where
    the rules' texts decide (:func:`texts_decide`) and the record has a text, the same text."""
    return record.numbers == numbers and (
        not texts_decide(numbers) or not record.text or comparable_text(record.text) == text)


def _disagreements(keys, records, predicted):
    """``(key, engine, rules)`` where the numbers differ, else where the texts differ
    and decide (:func:`_agrees`)."""
    for key, (numbers, text) in zip(keys, predicted):
        record = records[key]
        if record.numbers != numbers:
            yield key, record.numbers, numbers
        elif not _agrees(record, numbers, text):
            yield key, record.text, text


def _selection_check(library, ruled):
    """``library`` (the engine's selection) with every key it and the rules-first
    selection ``ruled`` do not both keep added to its disagreements."""
    engine, rules = set(library.kept), set(ruled.kept)
    verdicts = tuple((key, "kept" if key in engine else "dropped",
                      "kept" if key in rules else "dropped")
                     for key in library.records if (key in engine) != (key in rules))
    disagreements = library.disagreements + verdicts
    counts = dict(library.counts, rule_disagreements=len(disagreements))
    return Library(library.records, library.kept, counts, disagreements)
