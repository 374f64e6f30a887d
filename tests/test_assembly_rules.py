"""Yang's intersection rules on symmetric assemblies (:mod:`gapoc.synth.assembly_rules`).

The pruning is checked against the engine: at ``--max-joints 3`` every option the
screen drops is built as the search builds it, and none is accepted; the search with
and without the pruning accepts the same options.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from gapoc.synth.assembly import AssemblyChoice, assembly_options
from gapoc.synth.assembly_rules import AssemblyScreen, dropped_but_accepted
from gapoc.synth.branches import branch_record
from gapoc.synth.library import build_library
from gapoc.synth.patterns import parse_key
from gapoc.synth.search import (AssemblyTask, branch_candidates, evaluate_assemblies,
                                ordered_options)
from gapoc.synth.targets import default_branch_count, parse_target

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import synth_cache  # noqa: E402,F401


def _tasks(target, max_joints, prune=True):
    a, b = parse_target(target)
    n = default_branch_count(a, b)
    library = build_library(max_joints, targets=[(a, b)], jobs=1)
    return [AssemblyTask(k, a, b, n, False, library.records[k].numbers, prune)
            for k in branch_candidates(library, a, b)]


@pytest.mark.parametrize("target", ["2T1R", "0T3R", "3T0R",
                                    pytest.param("1T2R", marks=pytest.mark.slow)])
def test_the_screen_drops_no_option_the_engine_accepts(synth_cache, target):
    tasks = _tasks(target, 3)
    assert tasks
    assert [(t.key, o) for t in tasks for o in dropped_but_accepted(t)] == []


def test_pruned_and_unpruned_searches_accept_the_same(synth_cache):
    tasks = _tasks("2T1R", 3)
    pruned = [evaluate_assemblies(t)[:2] for t in tasks]
    whole = [evaluate_assemblies(t._replace(prune=False))[:2] for t in tasks]
    assert pruned == whole
    assert sum(len(options) for _, options in pruned) > 0


def test_the_screen_prunes_most_options_of_planar_legs():
    # R∥R∥R: the legs' rotation axes must be ∥ (2T1R), and a shared or a general R never is
    key = "R.R.R|0.0.0|||"
    pattern = parse_key(key)
    screen = AssemblyScreen(pattern, branch_record(key).numbers, 3, 2, 1, seed=key)
    kept = [o for o in assembly_options(pattern) if screen.allows(o)]
    assert kept and all(dict(o.directions)[0] == "parallel" for o in kept)


def test_one_point_keeps_the_translations_two_points_free_them():
    # the centres change neither R_i nor, with one point, T_i: one draw per direction part
    key = "R.R.R|0.0.0|||"
    screen = AssemblyScreen(parse_key(key), branch_record(key).numbers, 3, 2, 1, seed=key)
    general = AssemblyChoice(((0, "general"),), ((0, "general"),))
    through = AssemblyChoice(((0, "general"),), ((0, "common"),))
    assert screen.spaces(general) == screen.spaces(through)
    assert screen.allows(general) is screen.allows(through) is False


def test_legs_with_every_translation_make_no_2t1r():
    # three legs of t³ meet in t³ whatever the assembly: no option is built
    key = "P.P.R.R|0.1.2.2|||"
    numbers = branch_record(key).numbers
    assert numbers[2] == 3
    screen = AssemblyScreen(parse_key(key), numbers, 3, 2, 1, seed=key)
    assert screen.hopeless
    assert not any(screen.allows(o) for o in assembly_options(parse_key(key)))
    assert not AssemblyScreen(parse_key(key), numbers, 3, 3, 1, seed=key).hopeless



@pytest.mark.parametrize("key", ["R.R.R.P|0.0.0.0|||", "R.R.P.P|0.0.1.2|||"])
def test_the_screen_is_asked_only_about_options_the_search_would_build(key, monkeypatch):
    # 3T0R: the general assembly of the leg is accepted first, and the stronger options
    # (its R axes ∥ or ⊥ d) are left out by their labels before the screen draws for them
    from gapoc.synth import assembly_rules
    from gapoc.synth.assembly import is_weaker

    asked = []
    real = assembly_rules.AssemblyScreen.allows
    monkeypatch.setattr(assembly_rules.AssemblyScreen, "allows",
                        lambda self, option: asked.append(option) or real(self, option))
    task = AssemblyTask(key, 3, 0, 3, False, branch_record(key).numbers, True)
    _, accepted, _ = evaluate_assemblies(task)
    assert accepted == evaluate_assemblies(task._replace(prune=False))[1]
    assert len(ordered_options(parse_key(key), 3)) > len(asked) > 0
    assert not any(is_weaker(done, option) for option in asked for done in accepted
                   if done != option)


def test_check_rules_counts_the_options_the_screens_lose(synth_cache, monkeypatch):
    """``--check-rules`` searches every pattern with no pruning too: 0 lost on a real run,
    and a bare-draw screen made wrong on purpose (refusing everything) is caught."""
    import gapoc.synth.draw_screen as draw_screen
    from gapoc.synth.search import synthesize

    right = synthesize("1T0R", max_joints=2, jobs=1, check_rules=True, cache=False)
    assert right.rows and right.counts["assembly_rule_disagreements"] == 0
    monkeypatch.setattr(draw_screen, "mobility_short_of", lambda *_: True)
    wrong = synthesize("1T0R", max_joints=2, jobs=1, check_rules=True, cache=False)
    assert not wrong.rows and wrong.counts["assembly_rule_disagreements"] >= len(right.rows)
    assert "assembly_rule_disagreements" not in \
        synthesize("1T0R", max_joints=2, jobs=1, cache=False).counts
