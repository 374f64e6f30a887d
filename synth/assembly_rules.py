"""Yang's intersection rules on symmetric assemblies: which options cannot give the target.

The symmetric search (:func:`gapoc.synth.search.evaluate_assemblies`) tries
every assembly of the vocabulary (:func:`gapoc.synth.assembly.assembly_options`).
The screen is asked about an option just before its instance would be built
(an option that an accepted weaker one leaves out is never drawn for), and
every option of a pattern is dropped when a
dimension bound rules it out whatever the assembly (``n`` subspaces of
dimension ``k`` of R^m meet in at least ``n k − m (n − 1)`` dimensions: the
legs' motions in G^6 against ``a + b``, their independent translations in
R³ against ``a``, which the platform's translations equal), and an option
is dropped when the intersection of the legs' rotation sets ``∩ R_i`` has
fewer than ``b`` dimensions or that of their independent translations
``∩ T_i`` fewer than ``a``: the platform's rotations lie in ``∩ R_i`` and
its independent translations are exactly ``∩ T_i``
(:mod:`gapoc.synth.mixed_rules`, which draws ``R_i`` and ``T_i`` of one leg
from its classes' directions and Yang's union-rule atoms).

What a symmetric option fixes across legs is a vector per conditioned class
(:func:`common_vectors`): a class ∥ d has one direction in every leg (the
classes ∥ their own d honour the leg's right angles between them), a class
⊥ d is ⊥ its own direction, or ⊥ the one shared d (``shared``).  Each leg
is then drawn on its own against those vectors.  Where an axis lies (a
common point o) does not change ``R_i`` and, when at most one point
condition is stated, not ``T_i`` either: a leg with one axis or centre
through o is a leg moved parallel to itself, and its pure translations do
not move.  With two or more points stated (o and o2: every leg's line of
centres the same) ``T_i`` is left unbounded (R³); so is a leg whose draw
does not reproduce its exact numbers, or one with an H.  Random draws can
only make intersections larger than the generic ones, so a draw can keep a
hopeless option but never drop a good one.  ``prune=False`` of
:class:`gapoc.synth.search.AssemblyTask` builds every option; the tests
(``tests/test_assembly_rules.py``) build the dropped ones at max-joints 3 and
find none accepted.  The search also refuses an option one bare draw shows
too little mobile (:mod:`gapoc.synth.draw_screen`).  ``--check-rules``
also searches the assemblies of every candidate branch with no pruning and
counts the options accepted there that the pruned search loses
(:func:`pruning_disagreements`), as it does for mixed assemblies.

Examples
--------
>>> from gapoc.synth.patterns import parse_key
>>> from gapoc.synth.assembly import AssemblyChoice
>>> rrr = parse_key("R.R.R|0.0.0|||")                   # planar leg, 2T1R with 3 legs
>>> screen = AssemblyScreen(rrr, (3, 1, 2, 2), 3, 2, 1, seed=1)
>>> parallel, general = (AssemblyChoice(((0, c),), ()) for c in ("parallel", "general"))
>>> screen.allows(parallel), screen.allows(general)     # the R axes of the legs ∥ or not
(True, False)
"""

from __future__ import annotations

import random

from gapoc.subspace import Subspace

from .mixed_rules import _orthogonal, _random_in, leg_spaces

__all__ = ["common_vectors", "AssemblyScreen"]

_WHOLE = Subspace.whole(3)


def common_vectors(pattern, choice, rng: random.Random) -> dict | None:
    """``{class: vector}`` for every class the option conditions (see the module docstring).

    A class ∥ d gets its common direction (⊥ those of the classes ∥ d drawn
    before it that the leg declares ⊥ it), a class ⊥ d its own normal, or
    the one shared d when ``choice.shared``.  None when a draw leaves no
    direction.

    >>> from gapoc.synth.patterns import parse_key
    >>> from gapoc.synth.assembly import AssemblyChoice
    >>> pr = parse_key("P.R|0.1|0-1||")
    >>> both = AssemblyChoice(((0, "parallel"), (1, "parallel")), ())
    >>> v = common_vectors(pr, both, random.Random(3))
    >>> sum(x * y for x, y in zip(v[0], v[1]))
    0
    >>> shared = AssemblyChoice(((0, "normal"), (1, "normal")), (), shared=True)
    >>> w = common_vectors(pr, shared, random.Random(3))
    >>> w[0] == w[1]
    True
    """
    out, d = {}, None
    for c, condition in choice.directions:
        if condition == "parallel":
            against = [out[x] for x, cond in choice.directions if x in out and cond == "parallel"
                       and tuple(sorted((c, x))) in pattern.perpendicular]
            vector = _random_in(_orthogonal(against), rng)
        elif condition == "normal" and choice.shared:
            d = d or _random_in(_WHOLE, rng)
            vector = d
        elif condition == "normal":
            vector = _random_in(_WHOLE, rng)
        else:
            continue
        if vector is None:
            return None
        out[c] = vector
    return out


class AssemblyScreen:
    """Drops the symmetric options of one pattern whose ``∩ R_i`` or ``∩ T_i`` is too small.

    ``numbers``: the leg's exact POC numbers (dim, rotations, translations,
    span); ``n`` legs, target ``a``T``b``R; ``seed`` fixes every draw.
    """

    def __init__(self, pattern, numbers, n: int, a: int, b: int, seed):
        self.pattern, self.numbers = pattern, tuple(numbers)
        self.n, self.a, self.b, self.seed = n, a, b, seed
        self._spaces = {}
        dim, _, translations, _ = self.numbers
        #: no assembly can help: n subspaces of dimension k in R^m meet in at least
        #: n k − m (n − 1) dimensions (the platform's in G^6, its translations in R³)
        self.hopeless = (n * translations - 3 * (n - 1) > a
                         or n * dim - 6 * (n - 1) > a + b)

    def spaces(self, choice) -> tuple:
        """``(∩ R_i, ∩ T_i)`` over the legs under ``choice`` (drawn once per direction
        part and point count, kept)."""
        points = sum(1 for _, c in choice.centres if c == "common")
        key = (choice.directions, choice.shared, points >= 2)
        if key not in self._spaces:
            self._spaces[key] = self._draw(choice, points >= 2)
        return self._spaces[key]

    def _draw(self, choice, two_points: bool) -> tuple:
        rng = random.Random(f"{self.seed}|{choice.directions!r}|{choice.shared}")
        vectors = None
        for _ in range(3):
            vectors = common_vectors(self.pattern, choice, rng)
            if vectors is not None:
                break
        if vectors is None:
            return _WHOLE, _WHOLE
        rotations, translations = _WHOLE, _WHOLE
        for leg in range(self.n):
            spaces = leg_spaces(self.pattern, choice, vectors,
                                random.Random(f"{self.seed}|{choice.directions!r}|"
                                              f"{choice.shared}|{leg}"), self.numbers)
            rotations = rotations.meet(spaces.rotations)
            if not two_points:
                translations = translations.meet(spaces.translations)
            if rotations.dim < self.b or translations.dim < self.a:
                break                     # more legs only make them smaller
        return rotations, translations

    def allows(self, choice) -> bool:
        """Whether the option can give the target by the intersection rules."""
        if self.hopeless:
            return False
        rotations, translations = self.spaces(choice)
        return rotations.dim >= self.b and translations.dim >= self.a


def dropped_but_accepted(task) -> list:
    """The options of one :class:`~gapoc.synth.search.AssemblyTask` that the screen drops
    and yet generic instances accept (built as the search builds them): empty when the
    pruning is sound on this pattern.  The check mode of the tests and ``--check-rules``.

    >>> from gapoc.synth.branches import branch_record
    >>> from gapoc.synth.search import AssemblyTask
    >>> key = "R.R.R|0.0.0|||"
    >>> dropped_but_accepted(AssemblyTask(key, 2, 1, 3, False, branch_record(key).numbers))
    []
    """
    from .assembly import assembly_options, build_parallel_mechanism
    from .patterns import parse_key
    from .search import _accepted_generically, _memo, _seed

    key, a, b, n, allow_idle, expected, _ = task
    pattern = parse_key(key)
    screen = AssemblyScreen(pattern, expected, n, a, b, seed=key)
    out = []
    for option in assembly_options(pattern, prismatic=a < 3, lines=a < 3, shared=a < 3):
        if screen.allows(option):
            continue

        def build(salt, option=option):
            return build_parallel_mechanism(pattern, n, option, _seed(key, option, salt),
                                            expected=expected)

        if _accepted_generically(_memo(build), a, b, allow_idle)[0]:
            out.append(option)
    return out


def pruning_disagreements(pruned, unpruned, tasks) -> list:
    """The ``(key, option)`` accepted by the unpruned search (``prune=False``) that the
    pruned one loses: no option of the same or a weaker geometry kept for the key.

    ``pruned``, ``unpruned``: the results of
    :func:`~gapoc.synth.search.evaluate_assemblies` (``(key, options, built)``);
    ``tasks``: the :class:`~gapoc.synth.search.AssemblyTask` of each key.

    >>> from gapoc.synth.branches import branch_record
    >>> from gapoc.synth.search import AssemblyTask, evaluate_assemblies
    >>> key = "R.P.P|0.1.2|||"
    >>> task = AssemblyTask(key, 2, 1, 3, False, branch_record(key).numbers)
    >>> pruned, whole = evaluate_assemblies(task), evaluate_assemblies(task._replace(prune=False))
    >>> pruning_disagreements([pruned], [whole], [task])
    []
    >>> pruning_disagreements([(key, [], 0)], [whole], [task]) == [(key, o) for o in whole[1]]
    True
    """
    from .assembly import build_parallel_mechanism
    from .minimality import lost_options
    from .patterns import parse_key
    from .search import _seed

    by_key = {task.key: task for task in tasks}

    def instance(key, option):
        task = by_key[key]
        return build_parallel_mechanism(parse_key(key), task.n, option, _seed(key, option, 0),
                                        expected=task.expected)

    return lost_options([(k, o) for k, options, _ in unpruned for o in options],
                        [(k, o) for k, options, _ in pruned for o in options], instance)
