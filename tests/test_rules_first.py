"""Rules first: the target-aware library, ``check_rules``, the caches of a warm run.

The rules-first library must keep exactly what the whole library (the
engine on every pattern) keeps for the same targets, while the engine sees
fewer patterns; ``check_rules`` must report every disagreement and change
no row; a warm run (records, selection and per-task results cached) must
write the same bytes as a cold one without computing again.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import gapoc.rules.union as union
import gapoc.synth.library as library
import gapoc.synth.search as search
from gapoc.errors import GapocError
from gapoc.synth.api import rule_check_text, synthesize
from gapoc.synth.branches import weaker_keys, weaker_relations
from gapoc.synth.library import (build_library, can_take_part, check_targets, rule_screen,
                                 texts_decide)
from gapoc.synth.patterns import enumerate_patterns, pattern_key
from gapoc.synth.task_cache import TaskCache

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesize_command  # noqa: E402,F401

TARGETS = [(3, 0), (1, 2), (2, 1)]


def folder_bytes(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.fixture(scope="module")
def whole4(synth_cache):
    """The engine on every pattern with up to four joints (shared with the library tests)."""
    return build_library(4, jobs=2)


@pytest.mark.parametrize("targets", [[(3, 0)], [(0, 3)], [(3, 1)],
                                     pytest.param(TARGETS, marks=pytest.mark.slow),
                                     pytest.param([(1, 0)], marks=pytest.mark.slow)])
def test_rules_first_keeps_what_the_whole_library_keeps(whole4, targets):
    ruled = build_library(4, jobs=1, cache=False, targets=targets)
    expected = tuple(k for k in whole4.kept
                     if can_take_part(whole4.records[k].numbers, whole4.records[k].freedom,
                                      targets))
    assert ruled.kept == expected and ruled.counts["kept"] == len(expected) > 0
    assert ruled.counts["enumerated"] == whole4.counts["enumerated"]
    keys = [pattern_key(p) for p in enumerate_patterns(4)]
    assert ruled.counts["ruled_out"] == sum(
        1 for k in keys
        if not can_take_part(whole4.records[k].numbers, whole4.records[k].freedom, targets))
    # the engine saw only what can take part and the rules could not decide, and the weaker
    # patterns they tie with: fewer than the whole library needs (every pattern and the
    # weaker patterns of the usable ones)
    usable = [k for k in keys if whole4.records[k].dim and not whole4.records[k].degenerate
              and (whole4.records[k].persistent or whole4.records[k].conditional)]
    whole_engine = set(keys) | {w for k in usable for w in weaker_keys(k)}
    assert ruled.counts["engine_records"] < len(whole_engine)
    if targets in ([(3, 0)], [(0, 3)]):      # one narrow target: far fewer than enumerated
        assert 2 * ruled.counts["engine_records"] < ruled.counts["enumerated"]
    assert ruled.counts["ruled_out"] + ruled.counts["not_persistent"] \
        + ruled.counts["inessential_relations"] + ruled.counts["kept"] <= \
        ruled.counts["enumerated"]
    for key in ruled.kept:
        assert ruled.records[key] == whole4.records[key]


#: the nine standard targets (README)
NINE = [(3, 0), (3, 1), (3, 2), (0, 3), (1, 2), (2, 1), (2, 0), (1, 0), (0, 2)]


@pytest.mark.slow
@pytest.mark.parametrize("targets", [[(3, 0)], [(3, 1)], [(3, 2)], NINE])
def test_rules_first_keeps_what_the_engine_keeps_at_five_joints(synth_cache, targets):
    """The default enumeration (84 723 patterns): the rules' comparisons with weaker
    patterns drop exactly what the engine's do, for the targets whose texts decide and for
    the nine standard targets in one selection."""
    whole = build_library(5, jobs=2)          # every record (shared with test_union_rules)
    ruled = build_library(5, jobs=2, targets=targets)   # its records read from the cache
    expected = tuple(k for k in whole.kept
                     if can_take_part(whole.records[k].numbers, whole.records[k].freedom,
                                      targets))
    assert ruled.kept == expected and ruled.counts["inessential_by_rules"] > 0
    assert all(ruled.records[k] == whole.records[k] for k in ruled.kept)


def test_check_rules_agrees_and_keeps_the_same(synth_cache):
    ruled = build_library(4, jobs=2, targets=TARGETS)
    checked = build_library(4, jobs=2, targets=TARGETS, check_rules=True)
    assert checked.kept == ruled.kept
    assert checked.counts["rule_disagreements"] == 0 and checked.disagreements == ()
    # every pattern (their weaker patterns are enumerated too), more than the rules let in
    assert checked.counts["engine_records"] >= checked.counts["enumerated"] > \
        ruled.counts["engine_records"]
    # the same selection; what the rules decided alone has no engine record to count
    same = ("enumerated", "ruled_out", "inessential_relations", "kept")
    assert {k: checked.counts[k] for k in same} == {k: ruled.counts[k] for k in same}
    assert 0 < ruled.counts["inessential_by_rules"] <= ruled.counts["inessential_relations"]
    assert ruled.counts["conditional"] <= checked.counts["conditional"]


def test_check_rules_lists_every_disagreement(monkeypatch):
    """A rule made wrong on purpose for two keys: both are listed, with both numbers."""
    keys = [pattern_key(p) for p in enumerate_patterns(2, max_perpendicular=1)]
    wrong = set(keys[:2])
    original = union.predict_key

    class Wrong:
        numbers = (9, 9, 9, 9)
        text = "[t^3; r^3]"

    monkeypatch.setattr(union, "predict_key",
                        lambda key: Wrong if key in wrong else original(key))
    checked = build_library(2, jobs=1, cache=False, targets=[(1, 0), (0, 1)], check_rules=True)
    assert checked.counts["rule_disagreements"] == 2
    assert {d[0] for d in checked.disagreements} == wrong
    assert all(rules == (9, 9, 9, 9) and engine != rules for _, engine, rules in
               checked.disagreements)
    text = rule_check_text(checked.disagreements)
    assert "2 patterns where Yang's rules and the GA engine disagree" in text
    assert all(key in text for key in wrong)


def test_check_rules_lists_a_wrong_comparison(whole4, monkeypatch):
    """The rules made to tie a kept pattern with a weaker one: the rules-first selection
    drops it, and ``check_rules`` lists the key with both verdicts."""
    engine = build_library(4, jobs=1, cache=False, targets=[(3, 0)])
    key = next(k for k in engine.kept if weaker_relations(k))
    weaker = next(iter(weaker_relations(key)))
    original = union.predict_key

    def predict(k):
        return original(key) if k == weaker else original(k)

    monkeypatch.setattr(union, "predict_key", predict)
    ruled = build_library(4, jobs=1, cache=False, targets=[(3, 0)])
    assert key not in ruled.kept and ruled.counts["inessential_by_rules"] > \
        engine.counts["inessential_by_rules"]
    checked = build_library(4, jobs=1, targets=[(3, 0)], check_rules=True)   # records cached
    assert checked.kept == engine.kept
    assert (key, "kept", "dropped") in checked.disagreements
    assert checked.counts["rule_disagreements"] == len(checked.disagreements)


def test_rules_decide_texts_only_with_three_translations():
    """Where the rules' text leaves a translation unqualified (R-R∥R-R, R1 ⊥ R2: the
    engine's ``t^1(⊥◇(A1,A2))``) a tie goes to the engine instead of deciding."""
    key = "R.R.R.R|0.1.1.2|0-1||"
    [(numbers, text, ties)] = rule_screen(([key], [(0, 3)], False))
    assert not texts_decide(numbers) and "R.R.R.R|0.1.1.2|||" in dict(ties)
    assert not any(decides for _, decides in ties)
    assert key in build_library(4, jobs=1, cache=False, targets=[(0, 3)]).kept


def test_check_rules_writes_the_same_files(tmp_path, cli_env):
    """``--check-rules`` against the rules-first path, two targets at max-joints 3."""
    outputs = {}
    for name, extra in (("rules", []), ("check", ["--check-rules"])):
        out = tmp_path / name
        done = subprocess.run(synthesize_command() + [
            "--target", "3T0R", "--target", "1T2R", "--max-joints", "3", "--jobs", "1",
            "--no-cache", "--out", str(out)] + extra, env=cli_env, capture_output=True,
            text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        outputs[name] = (folder_bytes(out), done.stdout)
    files, check_files = outputs["rules"][0], outputs["check"][0]
    # rows of both targets were written (mechanism files, sketches), not an empty catalogue
    assert "catalogue.csv" in files and len(files) > 5
    assert {k: v for k, v in files.items() if k != "index.html"} == \
        {k: v for k, v in check_files.items() if k != "index.html"}
    assert "agree on every pattern" in outputs["check"][1]
    assert outputs["check"][1].count("check-rules: 0 assemblies accepted with no pruning") == 2
    assert "check-rules" not in outputs["rules"][1]


def test_a_warm_run_reads_everything_and_writes_the_same(tmp_path, monkeypatch):
    monkeypatch.setenv("GAPOC_CACHE", str(tmp_path / "cache"))
    cold = synthesize(["3T0R", "2T1R"], max_joints=3, jobs=1)
    cold.write(tmp_path / "cold", page=False)
    assert any((tmp_path / "cache").glob("tasks-*.pickle"))
    assert any((tmp_path / "cache").glob("selection-*.json"))

    def refuse(*_):
        raise AssertionError("a warm run computed a task again")

    for whole in (tmp_path / "cache").glob("catalogues-*.pickle"):
        whole.unlink()                  # the tasks' cache, not the whole catalogue's
    monkeypatch.setattr(search, "evaluate_assemblies", refuse)
    monkeypatch.setattr(search, "verify_candidate", refuse)
    monkeypatch.setattr(library, "enumerate_patterns", refuse)     # the selection is cached
    warm = synthesize(["3T0R", "2T1R"], max_joints=3, jobs=1)
    warm.write(tmp_path / "warm", page=False)
    assert folder_bytes(tmp_path / "cold") == folder_bytes(tmp_path / "warm")
    assert warm.counts_by_target == cold.counts_by_target


def test_a_warm_command_reads_the_whole_catalogue(tmp_path, monkeypatch):
    """The same targets and options again (other jobs) read the whole synthesis; another
    option computes."""
    monkeypatch.setenv("GAPOC_CACHE", str(tmp_path / "cache"))
    cold = synthesize("3T0R", max_joints=3, jobs=1)
    cold.write(tmp_path / "cold", page=False)
    computed = []
    real = search.synthesize

    def counted(*arguments, **options):
        computed.append(arguments)
        return real(*arguments, **options)

    def refuse(*_, **__):
        raise AssertionError("a warm command built the library")

    monkeypatch.setattr(search, "synthesize", counted)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(library, "build_library", refuse)
        warm = synthesize("3T0R", max_joints=3, jobs=2)
    warm.write(tmp_path / "warm", page=False)
    assert computed == []
    assert folder_bytes(tmp_path / "cold") == folder_bytes(tmp_path / "warm")
    assert warm.counts == cold.counts
    assert all(t == 0.0 for t in warm.seconds_by_target["3T0R"].values())
    other = synthesize("3T0R", max_joints=3, jobs=1, allow_idle=True)
    assert computed and other.counts["accepted"] >= cold.counts["accepted"]


def test_a_warm_page_draws_nothing_again(tmp_path, monkeypatch):
    """Sketches are kept per mechanism text and actuators: the second page draws none,
    and is the same page; without the cache every sketch is drawn."""
    import gapoc.sketch as sketch

    monkeypatch.setenv("GAPOC_CACHE", str(tmp_path / "cache"))
    catalogue = synthesize("3T0R", max_joints=3, jobs=1)
    catalogue.write(tmp_path / "cold", jobs=1)
    assert any((tmp_path / "cache").glob("sketches-*.pickle"))
    drawn = []
    original = sketch.sketch_svg
    monkeypatch.setattr(sketch, "sketch_svg",
                        lambda *args, **kw: drawn.append(1) or original(*args, **kw))
    catalogue.write(tmp_path / "warm", jobs=1)
    assert drawn == [] and folder_bytes(tmp_path / "cold") == folder_bytes(tmp_path / "warm")
    catalogue.write(tmp_path / "uncached", jobs=1, cache=False)
    assert len(drawn) == len(catalogue.rows) > 0
    assert folder_bytes(tmp_path / "uncached") == folder_bytes(tmp_path / "cold")


def test_the_task_cache_is_dropped_when_the_code_changes(tmp_path, monkeypatch):
    store = TaskCache(str(tmp_path))
    store.update([("task", "result")])
    store.save()
    assert TaskCache(str(tmp_path)).results == {"task": "result"}
    import gapoc.synth.task_cache as task_cache

    monkeypatch.setattr(task_cache, "source_version", lambda: "another-version")
    other = TaskCache(str(tmp_path))
    assert other.results == {}
    other.update([("task", "new")])
    other.save()
    assert [p.name for p in tmp_path.glob("tasks-*.pickle")] == ["tasks-another-version.pickle"]


@pytest.mark.parametrize("value", [-1, 1.5, True, "1"])
def test_max_perpendicular_is_checked(value):
    with pytest.raises(GapocError, match="max_perpendicular must be an integer ≥ 0"):
        synthesize("1T0R", max_joints=2, max_perpendicular=value, cache=False)


def test_targets_are_checked():
    assert check_targets([(1, 2), (1, 2)]) == ((1, 2),)
    for bad in ([(0, 0)], [(1,)], [], ["3T0R"]):
        with pytest.raises(GapocError, match="targets"):
            build_library(2, cache=False, targets=bad)
