"""Assembly and verification shared by the writings of one kinematic chain.

A symmetric row and its twins (:mod:`gapoc.synth.normal_form`: another
order of commuting joints, a C written as R∥P) are one mechanism.  Its
full-cycle type, DOF, ξ and over-constraints are the chain's; what depends
on the writing is the actuation (base joints first, in the writing's order)
and with it the coupling degree and the practical score that picks the
writing standing for the chain.

So two writings of each chain are verified in full (two independent generic
instances), and the joint twists of the generic pose the first one's (the
*primary's*) answer was read at are kept.  For every other writing the axes
are matched with the primary's by the commuting swaps
that lead from one writing to the other (:func:`axis_permutation`).
Commuting joints keep their spatial twists at every pose (their screws
commute, so neither moves the other's axis), hence the other writing's
twists at that pose are the primary's in another order, and its actuation is
chosen on them as the full-cycle analysis chooses it
(:func:`gapoc.rules.actuation.choose_actuation`, the same float span).  The
second writing's full verification must be its reading, and the writing the
score then picks is verified in full as well and must be its reading too.
Every writing of a chain is verified in full, as without sharing, when the
primary is rejected, when a reading cannot be made (the actuators would fall
in other legs than the primary's, which can change the coupling degree), or
when a reading proves wrong (counted as ``twin_prediction_disagreements``).
Readings do go wrong: an instance with small integer coordinates can carry a
relation across legs that no one stated (two legs' constraint couples
parallel: a loop of rank 5, one over-constraint more and no valid actuation),
and the second instance is what catches it.  With ``check`` every writing is verified
in full as well and every reading compared with it; the rows stay those of the
sharing, so ``--check-rules`` writes the same files as the default run.

The assembly stage is shared the same way, one step earlier: branch keys
whose legs are one chain (the same normal leg, :func:`normal_leg`) have the
same assemblies under the axis matching (what an option states on the axes:
directions of its classes, one shared d, concurrent groups and lone R axes
through a common point), so only the first key of each such set is assembled
and the others' accepted options are read through :func:`map_options`
(:func:`evaluate_sharing_twins`; with ``check`` every key is assembled too and
the readings compared, ``assembly_twin_disagreements``).

Examples
--------
>>> from gapoc.synth.normal_form import leg_writing
>>> from gapoc.synth.patterns import parse_key
>>> axis_permutation(leg_writing(parse_key("R.P.P|0.0.1|||")),
...                  leg_writing(parse_key("P.R.P|0.0.1|||")))
(1, 0, 2)
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np

from gapoc.floating import FloatSubspace
from gapoc.rules.actuation import choose_actuation
from gapoc.structure import joint_name

from .assembly import assembly_text, assembly_words, structure_notation, structure_value
from .normal_form import (_order, _renumber, leg_writing, mechanism_key, mechanism_legs,
                          normal_leg, orbit_origins)
from .patterns import parse_key, structure_text

__all__ = ["axis_permutation", "pair_labels", "predicted_row", "read_twins",
           "verify_sharing_twins", "option_atoms", "map_options", "evaluate_sharing_twins"]

#: the pairs a joint letter of the notation stands for (see :func:`gapoc.mechanism.pairs_of`)
_PAIR_SUFFIXES = {"C": ("r", "p"), "U": ("a", "b"), "S": ("x", "y", "z")}


def axis_permutation(source, target):
    """``origin``: the axis of writing ``source`` at each position of writing ``target``,
    following commuting swaps (None when ``target`` is not in ``source``'s orbit).

    Writings are :func:`gapoc.synth.normal_form.leg_writing` triples.
    """
    start = (tuple(source[0]), frozenset(source[1]), frozenset(source[2]))
    goal = (tuple(target[0]), frozenset(target[1]), frozenset(target[2]))
    return orbit_origins(*start).get(goal)


def pair_labels(pattern, n: int, option) -> list:
    """The pair labels of every leg of the symmetric row, as its mechanism names them.

    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> pair_labels(parse_key("R.P.P.P|0.0.1.2|||0-1"), 2, AssemblyChoice((), ()))
    [['C11r', 'C11p', 'P12', 'P13'], ['C21r', 'C21p', 'P22', 'P23']]
    """
    structure = structure_value(pattern, n, option)
    return [[joint_name(structure, b, j) + suffix
             for j, letter in enumerate(branch.joints)
             for suffix in _PAIR_SUFFIXES.get(letter, ("",))]
            for b, branch in enumerate(structure.branches)]


def _chosen(twists, labels):
    """``(actuation text, actuators per leg)`` chosen on ``twists``; ``("", None)`` when
    no set of pairs is valid."""
    chosen = choose_actuation(twists, FloatSubspace.span)
    if chosen is None:
        return "", None
    counts = tuple(sum(1 for b, _ in chosen if b == i) for i in range(len(twists)))
    return ", ".join(labels[b][k] for b, k in chosen), counts


def predicted_row(primary_row, primary_task, task, own=None):
    """The row of ``task``'s writing read from the fully verified ``primary_row`` of
    another writing of the same chain, or None when it cannot be read.

    ``own``: the primary's actuation chosen on its twists (:func:`_own_choice`), when
    the caller reads several writings from one primary.
    """
    twists = primary_row.get("_twists")
    pattern = parse_key(task.key)
    n = task.n
    origin = axis_permutation(mechanism_legs([parse_key(primary_task.key)],
                                             primary_task.assembly)[0],
                              mechanism_legs([pattern], task.assembly)[0])
    if origin is None:
        return None
    row = dict(primary_row)
    row.update({"structure": structure_notation(pattern, n, task.assembly),
                "branch_structures": structure_text(pattern),
                "assembly": assembly_words(pattern, task.assembly),
                "assembly_symbols": assembly_text(pattern, task.assembly),
                "_key": task.key, "_patterns": [pattern] * n, "_assembly": task.assembly,
                "_twists": None})
    if twists is None:                       # rigid or constraint singular: no actuation
        return row if primary_row["actuation"] == "" else None
    own_text, own_counts = own if own is not None else _own_choice(primary_row, primary_task)
    labels = pair_labels(pattern, n, task.assembly)
    if own_text != primary_row["actuation"] or any(len(t) != len(origin) for t in twists) \
            or any(len(leg) != len(origin) for leg in labels):
        return None
    actuation, counts = _chosen([np.asarray(t)[list(origin)] for t in twists], labels)
    if counts != own_counts:
        return None
    row["actuation"] = actuation
    return row


def _own_choice(primary_row, primary_task):
    """The primary's actuation chosen again on its kept twists (it must be its own)."""
    if primary_row.get("_twists") is None:
        return "", None
    return _chosen(primary_row["_twists"],
                   pair_labels(parse_key(primary_task.key), primary_task.n,
                               primary_task.assembly))


def read_twins(readings) -> list:
    """:func:`predicted_row` of every task of each ``(primary row, primary task, tasks)``
    of ``readings``: a list of row lists (one primary's actuation chosen once for all its
    tasks).  A plain function of plain values: the search runs chunks of it in parallel.
    """
    out = []
    for primary_row, primary_task, tasks in readings:
        own = _own_choice(primary_row, primary_task)
        out.append([predicted_row(primary_row, primary_task, task, own) for task in tasks])
    return out


def _read_all_twins(readings, store, read):
    """:func:`read_twins` of ``readings`` by ``read`` (None: in this process), each
    chain's rows kept in ``store`` (the task cache: a warm run reads them) under
    ``("twin reading", primary task, task)``."""
    keys = [[("twin reading", primary_task, task) for task in tasks]
            for _, primary_task, tasks in readings]
    missing = [i for i, chain in enumerate(keys)
               if store is None or not all(k in store.results for k in chain)]
    computed = (read or read_twins)([readings[i] for i in missing]) if missing else []
    rows = dict(zip(missing, computed))
    if store is not None:
        store.update((k, row) for i in missing for k, row in zip(keys[i], rows[i]))
    return [rows[i] if i in rows else [store.results[k] for k in chain]
            for i, chain in enumerate(keys)]


def _static_order(task):
    """The order of a chain's writings before any is verified: by structure text (the
    score's joints and parallelograms are the same for every writing of a chain)."""
    return structure_notation(parse_key(task.key), task.n, task.assembly)


def _same(full_row, predicted) -> bool:
    keys = ("verified", "actuation", "coupling_degree", "dof", "type", "over_constraints")
    return all(full_row[k] == predicted[k] for k in keys)


def _chains(tasks):
    """Task indices grouped by kinematic chain (a mixed task alone)."""
    groups = {}
    for i, task in enumerate(tasks):
        if isinstance(task.key, tuple):
            groups[("mixed", i)] = [i]
            continue
        legs = mechanism_legs([parse_key(task.key)] * task.n, task.assembly)
        groups.setdefault(mechanism_key(legs), []).append(i)
    return [sorted(members, key=lambda i: _static_order(tasks[i])) if len(members) > 1
            else members for members in groups.values()]


def _runner(tasks, compute, check):
    """``(run, every)``: ``run(indices)`` gives the results of those tasks, by ``compute``
    (a list of tasks to their results) or, with ``check``, from ``every``: all tasks
    computed in full up front."""
    every = dict(enumerate(compute(tasks))) if check else None

    def run(indices):
        indices = list(indices)
        if not indices:
            return []
        return [every[i] for i in indices] if check else compute([tasks[i] for i in indices])

    return run, every


def verify_sharing_twins(tasks, verify, check: bool = False, store=None, share: bool = True,
                         read=None):
    """``(results, counts)``: a ``(row, mechanism)`` for every task, as ``verify`` (a list
    of tasks to their results, in full) gives it or read from a twin (mechanism None);
    ``store``: the task cache that keeps the readings; ``read``: :func:`read_twins` as the
    caller runs it (in parallel; None: in this process).

    The first two writings of every chain are verified in full: two independent generic
    instances.  The others are read from the first only when the second's full
    verification is its reading; else (an instance of the chain is not generic: a loop
    of lower rank, a rejected writing) every writing of the chain is verified in full,
    as without sharing.  With ``check`` every writing is verified in full as well and
    every reading compared, the results staying those of the sharing (one output for
    both); ``share=False`` verifies every writing and returns that.  Counts:
    ``verified_in_full`` (by the sharing), ``read_from_a_twin``,
    ``twin_prediction_disagreements`` (readings that differ from their writing's full
    verification: among the writings verified by the sharing, or all with ``check``).
    """
    tasks = list(tasks)
    if not share:
        return list(verify(tasks)), {"verified_in_full": len(tasks), "read_from_a_twin": 0,
                                     "twin_prediction_disagreements": 0}
    run, every = _runner(tasks, verify, check)
    chains = _chains(tasks)
    first = [i for c in chains for i in c[:2]]
    full = dict(zip(first, run(first)))
    readings, more = {}, []
    readable_chains = [m for m in chains if len(m) > 1 and full[m[0]][0]["verified"]]
    read_rows = _read_all_twins([(full[m[0]][0], tasks[m[0]], [tasks[i] for i in m[1:]])
                                 for m in readable_chains], store, read)
    chain_reads = {m[0]: dict(zip(m[1:], rows)) for m, rows in zip(readable_chains, read_rows)}
    for members in chains:
        primary, others = members[0], members[1:]
        if not others:
            continue
        reads = chain_reads.get(primary, {})
        readable = len(reads) == len(others) and all(r is not None for r in reads.values())
        if readable:
            readings.update(reads)
        if not readable or not _same(full[others[0]][0], reads[others[0]]):
            more.extend(i for i in others if i not in full)
            continue
        best = min(members, key=lambda i: _order(full[i][0] if i in full else reads[i]))
        if best not in full:
            more.append(best)
    full.update(zip(more, run(more)))
    wrong = [i for i in readings if i in full and not _same(full[i][0], readings[i])]
    if wrong:
        chain_of = {i: members for members in chains for i in members}
        again = sorted({i for w in wrong for i in chain_of[w] if i not in full})
        full.update(zip(again, run(again)))
    if check:
        wrong = [i for i in readings if not _same(every[i][0], readings[i])]
    results = [full[i] if i in full else (readings[i], None) for i in range(len(tasks))]
    counts = {"verified_in_full": len(full), "read_from_a_twin": len(tasks) - len(full),
              "twin_prediction_disagreements": len(wrong)}
    return results, counts


#: the fields of an :class:`~gapoc.synth.assembly.AssemblyChoice` the axis matching
#: carries over; an option with any other field set is not matched (assembled in full)
_MATCHED_FIELDS = frozenset({"directions", "centres", "shared"})


def option_atoms(pattern, option, position=None) -> frozenset:
    """The assembly atoms of ``option`` on the axes of ``pattern``
    (:func:`~gapoc.synth.normal_form.leg_writing`: every axis ⊥ or ∥ its d, the axes
    through a common point, the pairs of axes ⊥ one shared d), with axis ``i`` renumbered
    ``position[i]``.

    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> rpp = parse_key("R.P.P|0.0.1|||")
    >>> sorted(option_atoms(rpp, AssemblyChoice(((0, "normal"), (1, "normal")),
    ...                                         ((0, "common"),), shared=True), (1, 0, 2)))
    [('common', (1,)), ('normal', 0), ('normal', 1), ('normal', 2), ('same', 0, 2), \
('same', 1, 2)]
    """
    atoms = leg_writing(pattern, dict(option.directions), dict(option.centres),
                        shared=option.shared)[2]
    return _renumber(atoms, position or range(pattern.size))


def map_options(accepted, primary_task, task, options_of):
    """The options of ``task``'s key that are ``accepted`` (options of ``primary_task``'s key,
    one chain of legs) under the axis matching, in ``options_of(pattern, a)`` order; None
    when an option has no counterpart, or two options of ``task``'s key state the same.

    An option is matched by what it states on the axes (:func:`option_atoms`): its
    classes' directions, its centres (concurrent groups and lone R axes through a
    common point) and a shared d are carried over together.

    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> from gapoc.synth.search import AssemblyTask, ordered_options
    >>> first = AssemblyTask("R.P.P|0.0.1|||", a=2, b=1, n=3, allow_idle=False, expected=None)
    >>> second = first._replace(key="P.R.P|0.0.1|||")
    >>> option = AssemblyChoice(((0, "parallel"), (1, "general")), ((0, "general"),))
    >>> map_options([option], first, second, ordered_options)
    [AssemblyChoice(directions=((0, 'parallel'), (1, 'general')), centres=((0, 'general'),), \
shared=False)]
    >>> third = first._replace(key="R.P.R|0.1.0|||")      # not a writing of the same chain
    >>> map_options([option], first, third, ordered_options) is None
    True
    """
    source, target = parse_key(primary_task.key), parse_key(task.key)
    origin = axis_permutation(leg_writing(source), leg_writing(target))
    if origin is None or any(getattr(option, f.name) for option in accepted
                             for f in fields(option) if f.name not in _MATCHED_FIELDS):
        return None
    position = [0] * len(origin)
    for p, axis in enumerate(origin):
        position[axis] = p
    options = options_of(target, task.a)
    by_atoms = {option_atoms(target, o): o for o in options}
    if len(by_atoms) != len(options):
        return None                      # two options state the same: no one counterpart
    out = [by_atoms.get(option_atoms(source, option, position)) for option in accepted]
    if any(o is None for o in out):
        return None
    order = {o: i for i, o in enumerate(options)}
    return sorted(out, key=order.get)


def evaluate_sharing_twins(tasks, evaluate, options_of, check: bool = False):
    """``(results, counts)``: ``(key, accepted options, evaluated)`` for every
    :class:`~gapoc.synth.search.AssemblyTask`, as ``evaluate`` (a list of tasks to their
    results) gives it or read from the first key of the same legs and the same other
    fields (target, legs, idle motions, POC numbers, pruning; evaluated 0).  With
    ``check`` every key is assembled as well and every reading compared; the results stay
    those of the sharing.

    Counts: ``assembled_in_full``, ``assemblies_read_from_a_twin``,
    ``assembly_twin_disagreements``.
    """
    tasks = list(tasks)
    run, every = _runner(tasks, evaluate, check)
    chains = {}
    for i, task in enumerate(tasks):
        legs = normal_leg(*leg_writing(parse_key(task.key)))
        chains.setdefault((legs, task._replace(key=None)), []).append(i)
    primaries = [members[0] for members in chains.values()]
    full = dict(zip(primaries, run(primaries)))
    read, missing = {}, []
    for members in chains.values():
        primary = members[0]
        for i in members[1:]:
            mapped = map_options(full[primary][1], tasks[primary], tasks[i], options_of)
            if mapped is not None:
                read[i] = (tasks[i].key, mapped, 0)
            else:
                missing.append(i)
    full.update(zip(missing, run(missing)))
    reference = every if check else full
    wrong = [i for i in read if i in reference and list(reference[i][1]) != read[i][1]]
    results = [full[i] if i in full else read[i] for i in range(len(tasks))]
    counts = {"assembled_in_full": len(full),
              "assemblies_read_from_a_twin": len(tasks) - len(full),
              "assembly_twin_disagreements": len(wrong)}
    return results, counts
