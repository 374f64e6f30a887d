"""The type synthesis: which mechanisms have the target motion?

Stages (each counted in :attr:`SynthesisResult.counts`):

1. the branch library (:mod:`gapoc.synth.library`): patterns enumerated,
   their exact POC numbers, degenerate / non-persistent / inessential ones out;
2. branches that can contain the target: at least ``a`` independent
   translations and ``b`` rotations;
3. assemblies (:mod:`gapoc.synth.assembly`), weakest first: a symmetric
   mechanism of ``N`` copies is built as a generic instance and intersected
   exactly; it is kept when its platform type is the target and its DOF
   equals the target's dimension (no idle motion unless asked), a second
   independent instance agrees (a third breaks a tie), and no weaker
   assembly of the same branches already does it; with ``mixed``, the same
   for legs of different types (:mod:`gapoc.synth.mixed_search`);
4. verification: the full-cycle analysis (finite motion of the whole
   mechanism) must confirm type and DOF; rows that fail are counted and left
   out (or written with their reason).

Examples
--------
>>> result = synthesize("1T0R", max_joints=3, cache=False)
>>> result.counts["accepted"] > 0, all(row["type"] == "1T0R" for row in result.rows)
(True, True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import NamedTuple

from gapoc.analysis import analyze, choose_reference_point
from gapoc.errors import GapocError
from gapoc.mechanism import Mechanism

from .assembly import (assembly_options, assembly_text, assembly_words,
                       build_mixed_mechanism, build_parallel_mechanism, is_weaker,
                       structure_notation, structure_value)
from .branches import instance_seed
from .library import build_library, cache_directory
from .mechanism_numbers import float_screen_numbers, mechanism_numbers
from .mixed import mixed_assembly_symbols, mixed_assembly_words, mixed_structure
from .naming import known_name
from .normal_form import collapse_rows
from .parallel import chunked, run_tasks
from .patterns import parse_key, structure_text
from .targets import default_branch_count, parse_target, target_name
from .task_cache import TaskCache, cached_results
from .twins import evaluate_sharing_twins, read_twins, verify_sharing_twins

__all__ = ["synthesize", "SynthesisResult", "branch_candidates", "mechanism_numbers",
           "float_screen_numbers", "evaluate_assemblies", "verify_candidate",
           "AssemblyTask", "VerifyTask", "CSV_FIELDS"]

CSV_FIELDS = ("id", "target", "structure", "n_branches", "branch_structures", "branch_poc",
              "assembly", "assembly_symbols", "platform_poc", "type", "dof", "xi",
              "over_constraints", "derived", "actuation", "coupling_degree", "known_mechanism",
              "leg_classes", "verified", "status", "reason", "mechanism_file")


class AssemblyTask(NamedTuple):
    """One branch key to assemble: ``n`` copies, target aTbR, the branch's POC numbers.

    ``prune``: drop the options Yang's intersection rules rule out before
    building them (:mod:`gapoc.synth.assembly_rules`); False builds every
    option of the vocabulary (the tests compare the two).
    """

    key: str
    a: int
    b: int
    n: int
    allow_idle: bool
    expected: tuple
    prune: bool = True


class VerifyTask(NamedTuple):
    """One accepted candidate to verify: a key (symmetric) or keys (mixed) and its choice."""

    key: object           # str, or a tuple of str for a mixed mechanism
    assembly: object      # AssemblyChoice, or MixedAssembly for a mixed mechanism
    a: int
    b: int
    n: int
    allow_idle: bool
    expected: tuple


@dataclass
class SynthesisResult:
    target: str
    rows: list
    rejected: list
    counts: dict = field(default_factory=dict)
    mechanisms: dict = field(default_factory=dict)   # row id -> Mechanism
    seconds: dict = field(default_factory=dict)      # wall time of each stage
    disagreements: tuple = ()    # (key, engine numbers, predicted numbers), with check_rules


def _accepts(numbers, a, b, allow_idle):
    if numbers["translations"] != a or numbers["rotations"] != b:
        return False
    return numbers["dof"] == a + b or (allow_idle and numbers["dof"] > a + b)


def _accepts_mechanism(mechanism, a, b, allow_idle):
    """Screen in floats on dimension and DOF only, decide exactly.

    The split into rotations and translations is left to the exact path: a
    rotation rank read in floats can be wrong when lengths differ widely.
    """
    return _screen_accepts(mechanism, a, b, allow_idle) and \
        _accepts(mechanism_numbers(mechanism), a, b, allow_idle)


def _seed(key, assembly, salt=0):
    return instance_seed(key + assembly_text(parse_key(key), assembly), salt)


def _accepted_generically(build, a, b, allow_idle):
    """Whether independent generic instances give the target: ``build(salt)`` draws one.

    An instance with small integer coordinates can carry a relation no one
    asked for (three directions in one plane across legs), and the search
    would select exactly such instances.  The first instance (the one the
    row is built from) must pass, and a second independent one must agree;
    when it does not, a third breaks the tie.  Draws whose conditions cannot
    be met are skipped; without a second instance nothing is accepted.
    Returns ``(accepted, number of instances built)``.
    """
    first = build(0)
    if first is None:
        return False, 0
    if not _accepts_mechanism(first, a, b, allow_idle):
        return False, 1
    built, against = 1, 0
    for salt in range(1, 7):              # draws the conditions cannot meet are skipped
        mechanism = build(salt)
        if mechanism is None:
            continue
        built += 1
        if _accepts_mechanism(mechanism, a, b, allow_idle):
            return True, built
        against += 1
        if against == 2:
            return False, built
    return False, built


def _second_opinion(build, a, b, allow_idle):
    """Whether the next two instances that can be built (after the first) both pass."""
    votes = []
    for salt in range(1, 7):
        mechanism = build(salt)
        if mechanism is not None:
            votes.append(_accepts_mechanism(mechanism, a, b, allow_idle))
            if len(votes) == 2:
                break
    return votes == [True, True]


def evaluate_assemblies(task: AssemblyTask, instances=None) -> tuple[str, list, int]:
    """Accepted minimal assemblies of one branch key: ``(key, [AssemblyChoice...], evaluated)``.

    Minimal by geometry (:func:`_minimal_assemblies`): an option is kept only
    when no accepted option's instance is weaker than (or the same as) its own.
    With ``prune``, an option the assembly rules rule out, or one bare draw shows
    too little mobile (:mod:`gapoc.synth.draw_screen`), is not built.
    ``instances`` (a dict, or None) receives the first instance of each accepted
    option that gave the target (the verification's instance, not built again).
    """
    key, a, b, n, allow_idle, expected, prune = task
    pattern = parse_key(key)
    options = ordered_options(pattern, a)
    allows = None
    if prune:
        from .assembly_rules import AssemblyScreen

        allows = AssemblyScreen(pattern, expected, n, a, b, seed=key).allows
        if expected is not None:
            from .draw_screen import DRAW_SALT, option_screen

            seed = instance_seed(key, DRAW_SALT)
            allows = option_screen(lambda option: structure_value(pattern, n, option),
                                   lambda option: seed, [expected[0]] * n, a + b,
                                   before=allows)

    def build(option):
        return lambda salt: build_parallel_mechanism(pattern, n, option,
                                                     _seed(key, option, salt), expected=expected)

    accepted, evaluated = _minimal_assemblies(options, build, is_weaker, a, b, allow_idle,
                                              allows, instances)
    return key, accepted, evaluated


def ordered_options(pattern, a: int) -> list:
    """The assembly options of ``pattern`` for a target with ``a`` translations, weakest
    first (fewest conditions; at equal count one d per class before a shared d).

    With fewer than three translations the vocabulary also aligns prismatic
    directions, puts a lone R axis through a common point and makes classes ⊥ one
    shared d (:func:`~gapoc.synth.assembly.assembly_options`).

    >>> rpp = parse_key("R.P.P|0.0.1|||")
    >>> len(ordered_options(rpp, 3)), len(ordered_options(rpp, 2))
    (3, 20)
    >>> ordered_options(rpp, 2)[0].is_general
    True
    """
    return sorted(assembly_options(pattern, prismatic=a < 3, lines=a < 3, shared=a < 3),
                  key=lambda s: (sum(1 for _, c in s.directions + s.centres if c != "general"),
                                 s.shared))


def _memo(build):
    """``build`` with its instances kept (the first one is asked for twice)."""
    cache = {}

    def memoised(salt):
        if salt not in cache:
            cache[salt] = build(salt)
        return cache[salt]

    return memoised


def _minimal_assemblies(options, build, weaker, a, b, allow_idle, allows=None, instances=None):
    """The options (weakest first) whose instances give the target, minimal by geometry.

    An option label-stronger than an accepted one (``weaker(done, option)``)
    is not built: every instance of it is an instance of the weaker one.
    ``allows`` (the intersection rules' screen, or None) is asked only about
    the options left after that test, so an option that an accepted weaker
    one already leaves out is never screened; an option it refuses is not
    built.
    Every other option is compared on the relations that hold in its first
    instance (:mod:`gapoc.synth.minimality`): it is skipped when an accepted
    option's geometry is weaker or the same (one geometry, one row), and on
    acceptance it removes the accepted options whose geometry is stronger.
    Returns ``(accepted, number of options with an instance built)``; ``instances``
    (a dict, or None) receives ``option: first instance`` for the accepted options
    whose first instance passed (every one but those a second opinion let in).
    """
    from .minimality import geometry, is_weaker_geometry, same_geometry

    accepted, evaluated, failed_first = [], 0, []     # accepted: [(option, geometry)]
    passed_first = {}       # option: its first instance, which gave the target

    def dominated(shape):
        return any(is_weaker_geometry(g, shape) or same_geometry(g, shape) for _, g in accepted)

    def accept(option, shape):
        kept = [(o, g) for o, g in accepted if not is_weaker_geometry(shape, g)]
        return kept + [(option, shape)]

    for option in options:
        if any(weaker(done, option) for done, _ in accepted) or \
                (allows is not None and not allows(option)):
            continue
        builder = _memo(build(option))
        first = builder(0)
        if first is None:
            continue
        shape = geometry(first)
        if dominated(shape):
            continue
        ok, built = _accepted_generically(builder, a, b, allow_idle)
        evaluated += built > 0
        if ok:
            accepted = accept(option, shape)
            passed_first[option] = first
        elif built == 1:
            failed_first.append((option, builder, shape))
    # a special first instance can also reject: each weaker option of an accepted one
    # that failed only there gets two more instances, and replaces it if both pass
    for option, builder, shape in failed_first:
        if any(weaker(option, done) or is_weaker_geometry(shape, g) for done, g in accepted) \
                and not dominated(shape) and _second_opinion(builder, a, b, allow_idle):
            accepted = [(o, g) for o, g in accepted if not weaker(option, o)]
            accepted = accept(option, shape)
    order = {o: i for i, o in enumerate(options)}
    kept = sorted((o for o, _ in accepted), key=order.get)
    if instances is not None:
        instances.update((o, passed_first[o]) for o in kept if o in passed_first)
    return kept, evaluated


def _candidate_text(key, assembly, n):
    """The structure text and leg patterns of a symmetric (key) or mixed (tuple of keys) row."""
    if isinstance(key, tuple):
        patterns = [parse_key(k) for k in key]
        return mixed_structure(patterns, assembly), patterns
    pattern = parse_key(key)
    return structure_notation(pattern, n, assembly), [pattern] * n


def _build_candidate(key, assembly, n, expected, salt=0):
    """The mechanism and structure text of a symmetric (key) or mixed (tuple of keys) row."""
    structure, patterns = _candidate_text(key, assembly, n)
    if isinstance(key, tuple):
        from .mixed_search import _mixed_seed

        mechanism = build_mixed_mechanism(patterns, _mixed_seed(key, assembly, salt), expected,
                                          name=structure, assembly=assembly)
    else:
        mechanism = build_parallel_mechanism(patterns[0], n, assembly,
                                             _seed(key, assembly, salt), name=structure,
                                             expected=expected)
    return mechanism, structure, patterns


#: instance draws tried for a row when the first one is special (the assembly stage's draws)
_ROW_DRAWS = 7


def generic_candidate(key, assembly, a, b, n, allow_idle, expected, built=None):
    """The instance a row is built from: the first draw that gives the target.

    The assembly stage accepts an option when independent instances agree,
    and a first instance that fails there is outvoted by the next ones
    (:func:`_accepted_generically`, :func:`_second_opinion`).  Such a first
    instance carries a relation no one stated, which the vocabulary's
    genericity check cannot name (the constraint couples of three legs in one
    plane: a determinant of six directions), so the row is built from the
    first draw whose numbers are the target's: screened in floats, confirmed
    exactly before another draw is taken.  When no draw gives them the first
    one is kept, and the full cycle rejects it.  ``built``: the assembly stage's
    first instance of this candidate, when it gave the target there (the same
    draw, not built again).  Returns ``(mechanism, structure, patterns, salt)``.
    """
    if built is not None:
        structure, patterns = _candidate_text(key, assembly, n)
        return replace(built, name=structure), structure, patterns, 0
    first = _build_candidate(key, assembly, n, expected)
    if first[0] is None or _screen_accepts(first[0], a, b, allow_idle) or \
            _accepts(mechanism_numbers(first[0]), a, b, allow_idle):
        return first + (0,)
    for salt in range(1, _ROW_DRAWS):
        built = _build_candidate(key, assembly, n, expected, salt)
        if built[0] is not None and _accepts_mechanism(built[0], a, b, allow_idle):
            return built + (salt,)
    return first + (0,)


def _screen_accepts(mechanism, a, b, allow_idle):
    """The float screen of :func:`_accepts_mechanism` alone (dimension and DOF)."""
    screen = float_screen_numbers(mechanism)
    return screen["dim"] == a + b and (screen["dof"] == a + b or
                                       (allow_idle and screen["dof"] > a + b))


def verify_candidate(task: VerifyTask, built=None) -> tuple[dict, Mechanism]:
    """Build the row of one accepted candidate: full-cycle analysis decides.

    ``key`` is a pattern key (a symmetric mechanism under ``assembly``) or a
    tuple of keys, one per leg (a mixed mechanism under a
    :class:`~gapoc.synth.mixed.MixedAssembly`).
    """
    key, assembly, a, b, n, allow_idle, expected = task
    mechanism, structure, patterns, salt = generic_candidate(*task, built=built)
    pattern = patterns[0]
    mechanism = mechanism.with_reference_point(choose_reference_point(mechanism))
    report = analyze(mechanism, at_configuration=False, keep_twists=True)
    platform = report["platform"]
    target = target_name(a, b)
    problems = []
    if platform["type"] != target:
        problems.append(f"full-cycle type {platform['type']}, not {target}")
    if report["dof"] != a + b and not (allow_idle and report["dof"] > a + b):
        problems.append(f"full-cycle DOF {report['dof']}, not {a + b}")
    if not report["full_cycle"].get("poses_agree", True):
        problems.append("two generic poses disagree")
    coupling = report["coupling"]
    mixed = isinstance(key, tuple)
    row = {
        "target": target,
        "structure": structure,
        "n_branches": n,
        "branch_structures": " + ".join(structure_text(p) for p in patterns)
        if mixed else structure_text(pattern),
        "branch_poc": " | ".join(br["poc"] for br in report["branches"])
        if mixed else report["branches"][0]["poc"],
        "assembly": mixed_assembly_words(patterns, assembly) if mixed
        else assembly_words(pattern, assembly),
        "assembly_symbols": mixed_assembly_symbols(patterns, assembly) if mixed
        else assembly_text(pattern, assembly),
        "platform_poc": platform["poc"],
        "type": platform["type"],
        "dof": report["dof"],
        "xi": " ".join(str(x) for x in report["xi"]),
        "over_constraints": report["over_constraints"],
        "derived": platform["derived"],
        "actuation": ", ".join(report["actuation"]["joints"])
        if report["actuation"]["valid"] else "",
        "coupling_degree": "" if coupling is None else coupling["kappa"],
        "inactive_joints": ", ".join(report["full_cycle"]["inactive_joints"]),
        "verified": not problems,
        "status": "accepted" if not problems else "rejected",
        "reason": "; ".join(problems),
        "_key": key,
        "_patterns": patterns,
        "_assembly": assembly,
        "_freedom": sum(br.freedom for br in mechanism.branches),
        # the generic pose's twists, for the other writings of the chain (gapoc.synth.twins);
        # None where the actuation is not chosen on them (rigid, constraint singular)
        "_twists": None if mixed or not report["full_cycle"]["moved"]
        or report["full_cycle"]["constraint_singular"] else report["_pose_twists"],
    }
    return row, mechanism


def branch_candidates(library, a: int, b: int) -> list[str]:
    """Kept branch keys that can contain aTbR: at least ``a`` translations and ``b``
    rotations, and dim < 6 unless the target is 6-dimensional (a 6-dimensional
    branch constrains nothing)."""
    return [k for k in library.kept
            if library.records[k].translations >= a and library.records[k].rotations >= b
            and (library.records[k].dim < 6 or a + b == 6)]


def synthesize(target, *, branches=None, max_joints: int = 5, helical: bool = False,
               allow_redundant: bool = False, allow_idle: bool = False, mixed: bool = False,
               jobs: int = 1, backend: str = "loky", scheduler=None, progress: bool = False,
               cache: bool = True, max_perpendicular: int | None = None,
               joint_types=("R", "P", "Pa"), check_rules: bool = False,
               library=None) -> SynthesisResult:
    """Run the whole synthesis for one target (see the module docstring).

    With ``mixed``, also mechanisms whose legs have different POC sets: one
    representative mechanism per multiset of POC classes and minimal assembly
    of the per-leg vocabulary, pruned by Yang's intersection rules
    (:mod:`gapoc.synth.mixed`, :mod:`gapoc.synth.mixed_rules`); with
    ``check_rules`` every assembly is also searched unpruned and the accepted ones the
    pruning loses are counted (``assembly_rule_disagreements``,
    ``mixed_rule_disagreements``).  The branch library is built for
    this target (rules first, :mod:`gapoc.synth.library`; the engine on
    every pattern with ``check_rules``) unless ``library`` is given, built
    with the same options for a set of targets that includes this one.
    """
    a, b = parse_target(target)
    if not 1 <= max_joints <= 6:
        raise GapocError(f"max_joints must be between 1 and 6, got {max_joints}")
    n = default_branch_count(a, b) if branches is None else branches
    if n < 2:
        raise GapocError(f"branches must be at least 2 for a parallel mechanism, got {n}")
    if jobs < 1:
        raise GapocError(f"jobs must be at least 1, got {jobs}")
    unknown = [j for j in joint_types if j not in ("R", "P", "Pa", "H")]
    if unknown or not joint_types:
        raise GapocError(f"joint_types: unknown joint type(s) "
                         f"{', '.join(unknown) or '(none given)'}; choose among R, P, Pa, H")
    clock = [time.perf_counter()]

    def lap():
        clock.append(time.perf_counter())
        return round(clock[-1] - clock[-2], 3)

    if library is None:
        library = build_library(max_joints, helical=helical, allow_redundant=allow_redundant,
                                max_perpendicular=max_perpendicular,
                                joint_types=tuple(joint_types), jobs=jobs, backend=backend,
                                scheduler=scheduler, progress=progress, cache=cache,
                                targets=[(a, b)], check_rules=check_rules)
    seconds = {"library": lap()}
    candidates = branch_candidates(library, a, b)
    tasks = [AssemblyTask(k, a, b, n, allow_idle, library.records[k].numbers)
             for k in candidates]
    store = TaskCache(cache_directory()) if cache else None

    instances = {}      # (key, option): the assembly stage's first instance, which passed

    def in_chunks(function, items, size, label):
        """``function`` (a list of items to a list of results) on the workers over
        ``items`` in chunks of ``size``: the results in the order of ``items``."""
        chunks = run_tasks(function, chunked(items, size), jobs=jobs, backend=backend,
                           scheduler=scheduler, label=label, progress=progress)
        return [result for chunk in chunks for result in chunk]

    def assembler(_, missing):
        out = []
        for result, kept in in_chunks(_evaluate_chunk, missing, 16, "assemblies"):
            instances.update(((result[0], option), m) for option, m in kept.items())
            out.append(result)
        return out

    evaluated, assembly_counts = evaluate_sharing_twins(
        tasks, lambda tasks: cached_results(store, evaluate_assemblies, tasks, assembler),
        ordered_options, check=check_rules)
    if check_rules:     # the same search with no pruning: what the screens lose
        from .assembly_rules import pruning_disagreements

        whole = assembler(None, [t._replace(prune=False) for t in tasks])
        assembly_counts["assembly_rule_disagreements"] = len(
            pruning_disagreements(evaluated, whole, tasks))
    accepted = [(key, option) for key, options, _ in evaluated for option in options]
    assemblies_tried = sum(count for _, _, count in evaluated)
    seconds["assemblies"] = lap()
    verify_tasks = [VerifyTask(key, option, a, b, n, allow_idle, library.records[key].numbers)
                    for key, option in accepted]
    mixed_counts, leg_classes = {}, {}
    if mixed:
        def run(function, chunks):
            return run_tasks(function, chunks, jobs=jobs, backend=backend, scheduler=scheduler,
                             label="mixed", progress=progress)

        from .mixed_search import mixed_candidates

        mixed_sets, leg_classes, mixed_counts = mixed_candidates(
            library, candidates, n, a, b, allow_idle, run, check_rules, instances)
        for keys, option in mixed_sets:
            accepted.append((keys, option))
            verify_tasks.append(VerifyTask(keys, option, a, b, n, allow_idle,
                                           tuple(library.records[k].numbers for k in keys)))
    seconds["mixed"] = lap()

    def runner(_, missing):     # each task with the instance its assembly kept, if any
        return in_chunks(_verify_chunk, [(t, instances.get((t.key, t.assembly))) for t in missing],
                         4, "verification")

    def reader(readings):       # the twins' readings, chunks of chains in parallel
        return in_chunks(read_twins, readings, 16, "twin readings")

    results, twin_counts = verify_sharing_twins(
        verify_tasks, lambda tasks: cached_results(store, verify_candidate, tasks, runner),
        check=check_rules, store=store, read=reader)
    if store is not None:
        store.save()
    seconds["verification"] = lap()
    # copies: the rows are completed below, the cached results stay as computed
    pairs = [(dict(row), mechanism) for row, mechanism in results]
    pairs.sort(key=lambda p: (p[0]["_freedom"], p[0]["structure"]))
    pairs, normal_counts = collapse_rows(pairs)     # one row per kinematic chain
    rows, rejected, mechanisms = [], [], {}
    name = target_name(a, b)
    for row, mechanism in pairs:
        patterns, assembly = row.pop("_patterns"), row.pop("_assembly")
        # the catalogue's named mechanisms are symmetric: a mixed row is none of them;
        # the normal form has named every kept symmetric row by the writings of its chain
        if isinstance(row["_key"], tuple):
            row["known_mechanism"] = ""
        elif "known_mechanism" not in row:
            row["known_mechanism"] = known_name(patterns, assembly, row["type"])
        row["leg_classes"] = leg_classes.get(row["_key"], "")
        row.pop("_freedom")
        row.pop("_twists")
        (rows if row["verified"] else rejected).append((row, mechanism))
    out_rows = []
    for index, (row, mechanism) in enumerate(rows + rejected, start=1):
        row["id"] = f"{name}-{index:04d}"
        row["mechanism_file"] = f"mechanisms/{row['id']}.json"
        mechanisms[row["id"]] = mechanism
        out_rows.append(row)
    counts = dict(library.counts)
    counts.update({"branch_candidates": len(candidates), "assemblies_evaluated": assemblies_tried,
                   "candidate_mechanisms": len(accepted), "accepted": len(rows),
                   "rejected_by_verification": len(rejected)})
    counts.update(mixed_counts)
    counts.update(normal_counts)
    counts.update(twin_counts)
    counts.update(assembly_counts)
    return SynthesisResult(name, out_rows[:len(rows)], out_rows[len(rows):], counts, mechanisms,
                           seconds, library.disagreements)


def keeping_instances(evaluate, tasks):
    """``(evaluate(task, kept), kept)`` for each task: its result and ``{option: first
    instance}`` of the accepted options whose first instance gave the target."""
    out = []
    for task in tasks:
        kept = {}
        out.append((evaluate(task, kept), kept))
    return out


def _evaluate_chunk(tasks):
    """:func:`evaluate_assemblies` of each task, with the instances it kept."""
    return keeping_instances(evaluate_assemblies, tasks)


def _verify_chunk(pairs):
    """The rows of ``(task, instance kept by its assembly or None)`` pairs."""
    return [verify_candidate(task, built) for task, built in pairs]
