"""Yang-style structure notation: read it, print it, build a generic instance.

The face of four modules, one job each: :mod:`gapoc.structure` (the values
and the relations engine), :mod:`gapoc.notation_parser` (reading),
:mod:`gapoc.notation_printer` (printing) and :mod:`gapoc.generic_builder`
(the generic instance).  Import the names from here.

A *structure* names the joints of a serial chain or of the branches of a
parallel mechanism (PM) and the relations among their axes, as Yang writes
them (``R∥R∥R``, ``3-{-R⊥P-S-}``, ``3-{-R∥R-Pa-R-; 4∥1, 3⊥1}``).
:func:`parse_structure` reads the text into a plain :class:`Structure`
value, :func:`format_structure` prints its canonical text, and
:func:`build_mechanism` makes a :class:`~gapoc.mechanism.Mechanism` with
exact rational geometry that honours every stated relation and no other.

Grammar
-------
Spaces are ignored anywhere.  ``|`` separates alternatives below::

    structure  := term ('+' term)* [assembly]
    term       := [COUNT '-'] branch            COUNT copies of the branch (default 1)
    branch     := '{' ['-'] chain ['-'] [';' clauses ['-']] '}'  |  chain [';' clauses]
    chain      := joint (sep joint)*            separated: R∥R-Pa-R
                | joint joint*                  compact, joint letters only: RPS, UPU
    joint      := 'R' | 'P' | 'H' | 'C' | 'U' | 'S' | 'Pa'
    sep        := '-' (general) | '∥' (parallel) | '⊥' (perpendicular)
    clauses    := clause (',' clause)*
    clause     := AXIS (rel AXIS)+              4∥1, 3⊥1, 1∥4∥5
                | AXIS rel NAME | AXIS '@' NAME  1∥d, 2⊥d, 3@o: this branch only
                | 'coaxial' '(' AXIS (',' AXIS)+ ')'
                | 'concurrent' '(' AXIS (',' AXIS)+ ')'
    rel        := '∥' | '⊥'
    assembly   := '[' cond (',' cond)* ']'
    cond       := items ('∥' | '⊥' | '@') NAME   1∥d, 1⊥d, 1,2,3@o, all∥d, all@o
    items      := ('all' | AXIS) (',' ('all' | AXIS))*

Spellings: ``∥`` is also ``||`` or ``‖``; ``⊥`` is also ``_|_`` or ``⟂``;
``-`` is also ``−`` (minus sign) or ``–`` (en dash).  So
``3-{-R_|_P-S-}[1_|_d]`` is ``3-{-R⊥P-S-}[1⊥d]`` and ``R||R||R`` is
``R∥R∥R``.  Names (``d``, ``o``, ``d2``) are lower-case words other than
``all``, ``coaxial`` and ``concurrent``.

Meaning
-------
* **Axes** are numbered inside a branch from the base, one per elementary
  axis: R, P, H, C and Pa give 1 (a Pa its pivot direction), U gives 2 (the
  base side first), S gives 3.  In ``U-P-U`` the axes are 1, 2 (U), 3 (P),
  4, 5 (U).  S axes cannot be referenced: an S has only a centre, which
  an ``@`` condition can place at a common point (``3-{-P-S-}[2,3,4@o]``).
* A **separator** relates the last axis of the joint on its left with the
  first axis of the joint on its right; ``-`` states nothing.  Chains of
  ``∥`` are transitive: ``R∥R∥R`` is one parallel group.
* **Clauses** after ``;`` relate any two axes of the branch (``4∥1``,
  ``3⊥1``), make axes one line (``coaxial(1,2)``) or make them pass through
  one point (``concurrent(1,2,3)``).  Only R, H, C and U axes have a
  position; P and Pa axes are directions and can only be ∥ or ⊥.
* Implicit relations: a U's two axes meet at its centre and are not
  parallel; a C is one line; a Pa's crank is ⊥ its pivots.
* **Braces** are optional around one branch: ``{-R∥R∥R-}`` is ``R∥R∥R``.
  ``3-{...}`` is three copies, ``2-{...}+{...}`` mixes branches, and the
  compact ``3-RPS`` is ``3-{-R-P-S-}``.  One branch is a serial chain; two
  or more are the limbs of a PM.
* **Assembly conditions** relate axes across branches by their numbers in
  each branch: ``[1∥d]`` axis 1 of every branch is parallel to one common
  direction d; ``[1⊥d]`` perpendicular to it (for 3-RPS: the R axes are
  parallel to one plane); ``[1,2,3@o]`` those axes of every branch pass
  through one common point o; ``all`` stands for every axis of every branch
  (``all@o``: every axis that has a position).  Several conditions with the
  same name refer to the same direction or point.
* **Conditions of one branch** are clauses that name a common direction or
  point: in ``{-R∥R∥R-P-; 1∥d}+{-P-R∥R∥R-; 2∥d}`` axis 1 of the first branch
  and axis 2 of the second are parallel to one direction d (branches of
  different structures number their axes differently).  A clause of a
  ``3-{...}`` term holds in each of its copies; what holds in every branch
  is printed in the bracket.

What is not stated is general: :func:`build_mechanism` checks exactly that
no unstated relation holds between the axes, centres and directions of the
instance it returns (no accidental parallel, perpendicular or intersecting
axes, no axis through another joint's centre, no three directions coplanar
unless all are ⊥ one direction) and draws again otherwise.  A relation
among directions that the stated ones force (``R⊥R⊥R⊥R; 1⊥3, 2⊥4`` makes
axis 4 ∥ axis 1) shows in every draw; it is then accepted and named in the
mechanism's ``notes``.  Parallel axes of different branches that an
assembly condition sends through one point (``[2∥d, 2@o]``) become one line.

Examples
--------
>>> delta = parse_structure("3-{-R||R-Pa-R-; 4||1, 3_|_1}")
>>> format_structure(delta)
'3-{-R∥R⊥Pa⊥R-; 4∥1}'
>>> len(delta.branches), delta.branches[0].joints
(3, ('R', 'R', 'Pa', 'R'))
>>> sorted((r.kind, r.axes) for r in delta.branches[0].relations)
[('parallel', (1, 2, 4)), ('perpendicular', (1, 3))]
>>> parse_structure(format_structure(delta)) == delta
True
>>> m = build_mechanism("R∥R∥R", seed=1)
>>> m.name, [j.name for j in m.branches[0].joints]
('{-R∥R∥R-}', ['R1', 'R2', 'R3'])
>>> len({j.axis for j in m.branches[0].joints})
1
>>> parse_structure("R-Q")
Traceback (most recent call last):
...
gapoc.errors.NotationError: 'R-Q', character 3 'Q': unknown joint letter 'Q' (joints: R, P, H, C, U, S, Pa; names of directions and points are lower case)
"""

from __future__ import annotations

from .generic_builder import build_mechanism
from .notation_parser import looks_like_notation, parse_structure
from .notation_printer import format_structure
from .structure import JOINT_AXES, MAX_BRANCHES, Assembly, BranchPattern, Relation, Structure

__all__ = [
    "JOINT_AXES",
    "MAX_BRANCHES",
    "Relation",
    "BranchPattern",
    "Assembly",
    "Structure",
    "parse_structure",
    "format_structure",
    "build_mechanism",
    "looks_like_notation",
]
