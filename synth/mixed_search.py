"""The mixed search: legs of different branch types (the ``mixed`` stage of
:func:`gapoc.synth.search.synthesize`).

Every multiset of leg POC classes that the dimension bounds allow
(:func:`gapoc.synth.mixed.mixed_leg_sets`) is one :class:`MixedTask`;
:func:`evaluate_mixed` tries its per-leg assembly options weakest first, less
those Yang's intersection rules rule out (:mod:`gapoc.synth.mixed_rules`) and
those one bare draw shows too little mobile (:mod:`gapoc.synth.draw_screen`),
minimal by geometry as the symmetric search
(:func:`gapoc.synth.search.evaluate_assemblies`);
:func:`mixed_candidates` runs every task and, in the check mode, the whole
vocabulary too, counting what the pruning loses
(:func:`mixed_pruning_disagreements`).  Verification is the symmetric
search's (:func:`gapoc.synth.search.verify_candidate`).
"""

from __future__ import annotations

from typing import NamedTuple

from .assembly import build_mixed_mechanism
from .branches import instance_seed
from .draw_screen import DRAW_SALT, option_screen
from .mixed import (is_weaker_mixed, mixed_assembly_options, mixed_leg_sets, mixed_structure_value,
                    named_classes)
from .parallel import chunked
from .patterns import parse_key
from .search import _minimal_assemblies, keeping_instances

__all__ = ["MixedTask", "evaluate_mixed", "mixed_candidates", "mixed_pruning_disagreements"]


class MixedTask(NamedTuple):
    """One mixed leg set to assemble (one key per leg) and the legs' POC numbers.

    ``prune``: drop the options Yang's intersection rules rule out before
    building them (:mod:`gapoc.synth.mixed_rules`); False builds every option
    of the vocabulary (the check mode).
    """

    keys: tuple
    a: int
    b: int
    allow_idle: bool
    expected: tuple
    prune: bool = True
    texts: tuple = ()     # the legs' qualified POC texts: conditions only on the named classes
    draws: bool = True    # with ``prune``: also refuse the options one bare draw shows short


def _mixed_seed(keys, assembly=None, salt=0):
    text = "+".join(keys)
    if assembly is not None and not assembly.is_general:
        text += f"#{assembly.text}"
    return instance_seed(text, salt)


def evaluate_mixed(task: MixedTask, instances=None) -> tuple[tuple, list, dict]:
    """Accepted minimal assemblies of one mixed leg set: ``(keys, [MixedAssembly...], counts)``.

    The options are the per-leg vocabulary (:func:`~gapoc.synth.mixed.mixed_assembly_options`;
    P and Pa classes too when the target has fewer than three translations),
    less those Yang's intersection rules rule out and, of those left, those one
    bare draw shows too little mobile (:mod:`gapoc.synth.draw_screen`; neither
    when ``task.prune`` is False), minimal by geometry as in
    :func:`~gapoc.synth.search.evaluate_assemblies`.  ``counts``:
    ``options_vocabulary``, ``options_pruned``, ``options`` (left),
    ``options_drawn_out`` (refused by the draw) and ``options_evaluated``
    (with an instance built).  ``instances`` (a dict, or None) receives the first
    instance of each accepted option that gave the target, for the verification.

    >>> keys = ("R.R.R.P|0.0.0.1|||", "P.R.R.R|0.1.1.1|||") * 2           # 3T1R, 4 legs
    >>> _, accepted, counts = evaluate_mixed(MixedTask(keys, 3, 1, False, ((4, 1, 3, 3),) * 4))
    >>> [o.text for o in accepted], counts
    (['0∥|1∥|0∥|1∥'], {'options_vocabulary': 81, 'options_pruned': 12, 'options': 1, \
'options_drawn_out': 0, 'options_evaluated': 1})
    """
    from .mixed_rules import IntersectionScreen

    keys, a, b, allow_idle, expected, prune, texts, draws = task
    patterns = [parse_key(k) for k in keys]
    screen = IntersectionScreen(patterns, expected, a, b, _mixed_seed(keys)) if prune else None
    named = [named_classes(p, t) for p, t in zip(patterns, texts)] if prune and texts else None
    counts = {}
    options = mixed_assembly_options(patterns, prismatic=a < 3, screen=screen, same=keys,
                                     counts=counts, named=named)

    def build(option):
        return lambda salt: build_mixed_mechanism(patterns, _mixed_seed(keys, option, salt),
                                                  expected, assembly=option)

    counts["options_drawn_out"] = 0
    leg_dims = [numbers[0] for numbers in expected]

    allows = option_screen(lambda option: mixed_structure_value(patterns, option),
                           lambda option: _mixed_seed(keys, option, DRAW_SALT),
                           leg_dims, a + b, counts=counts)
    accepted, evaluated = _minimal_assemblies(options, build, is_weaker_mixed, a, b, allow_idle,
                                              allows=allows if prune and draws else None,
                                              instances=instances)
    counts["options_evaluated"] = evaluated
    return keys, accepted, counts


def mixed_candidates(library, candidates, n, a, b, allow_idle, run, check_rules=False,
                     instances=None):
    """Accepted mixed leg sets (every class multiset, every minimal option) and the counts.

    With ``check_rules`` every option of the whole vocabulary is also built (no
    pruning, every class) and ``mixed_rule_disagreements`` counts the options it
    accepts that the pruned search loses (:func:`mixed_pruning_disagreements`);
    the rows are the pruned search's.  ``instances`` (a dict, or None) receives
    ``(keys, option): first instance`` of the accepted options whose first instance
    gave the target.
    """
    leg_sets, classes = mixed_leg_sets(library.records, candidates, n, a, b)
    described = dict(leg_sets)
    tasks = [MixedTask(keys, a, b, allow_idle, tuple(library.records[k].numbers for k in keys),
                       True, tuple(library.records[k].text for k in keys))
             for keys, _ in leg_sets]
    results = run(_evaluate_mixed_keeping, chunked(tasks, 8))
    evaluated = []
    for result, kept in (pair for chunk in results for pair in chunk):
        evaluated.append(result)
        if instances is not None:
            instances.update(((result[0], option), m) for option, m in kept.items())
    accepted = [(keys, option) for keys, options, _ in evaluated for option in options]
    counts = {"mixed_classes": classes, "mixed_leg_sets": len(leg_sets),
              "mixed_accepted": len(accepted)}
    for name in ("options_vocabulary", "options_pruned", "options", "options_drawn_out",
                 "options_evaluated"):
        counts[f"mixed_{name}"] = sum(c[name] for _, _, c in evaluated)
    counts["mixed_leg_sets_without_options"] = sum(1 for _, _, c in evaluated if not c["options"])
    if check_rules:
        whole = [task._replace(prune=False) for task in tasks]
        full = [(keys, option) for chunk in run(evaluate_mixed_chunk, chunked(whole, 8))
                for keys, options, _ in chunk for option in options]
        counts["mixed_options_unpruned_accepted"] = len(full)
        counts["mixed_rule_disagreements"] = len(mixed_pruning_disagreements(
            full, accepted, {task.keys: task for task in tasks}))
    return accepted, described, counts


def mixed_pruning_disagreements(full, pruned, tasks) -> list:
    """The options accepted from the whole vocabulary that the pruned search loses.

    ``full`` and ``pruned``: accepted ``(keys, MixedAssembly)`` of the same leg
    sets without and with pruning (:func:`evaluate_mixed`); ``tasks``:
    ``{keys: MixedTask}``.  An option of ``full`` is lost when no option of
    ``pruned`` for its legs has the same or a weaker geometry (relations that
    hold in the first instances, :mod:`gapoc.synth.minimality`): one geometry
    written with other labels (``P1⊥d, P2⊥d`` where both P are ⊥ the R, and
    ``R∥d``) is one row.  Empty when the pruning loses nothing the engine accepts.

    >>> keys = ("R.R.R.P|0.0.0.1|||", "P.R.R.R|0.1.1.1|||") * 2
    >>> task = MixedTask(keys, 3, 1, False, ((4, 1, 3, 3),) * 4)
    >>> full = [(keys, o) for o in evaluate_mixed(task._replace(prune=False))[1]]
    >>> mixed_pruning_disagreements(full, [(keys, o) for o in evaluate_mixed(task)[1]],
    ...                             {keys: task})
    []
    >>> mixed_pruning_disagreements(full, [], {keys: task}) == full
    True
    """
    from .minimality import lost_options

    def instance(keys, option):
        return build_mixed_mechanism([parse_key(k) for k in keys], _mixed_seed(keys, option),
                                     tasks[keys].expected, assembly=option)

    return lost_options(full, pruned, instance)


def evaluate_mixed_chunk(tasks):
    return [evaluate_mixed(t) for t in tasks]


def _evaluate_mixed_keeping(tasks):
    """:func:`evaluate_mixed` of each task, with the instances it kept."""
    return keeping_instances(evaluate_mixed, tasks)
