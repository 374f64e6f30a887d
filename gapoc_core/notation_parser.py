"""Reading structure notation: the tokenizer and recursive-descent parser.

:func:`parse_structure` turns the text whose grammar :mod:`gapoc.notation`
gives into a :class:`~gapoc.structure.Structure`; errors name the character
and what was expected.  :func:`looks_like_notation` tells notation from a
file or catalogue name.

Examples
--------
>>> parse_structure("R||R||R") == parse_structure("R∥R∥R")
True
>>> looks_like_notation("3-RPS"), looks_like_notation("3-RPS.json")
(True, False)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from .errors import NotationError
from .structure import (JOINT_AXES, JOINT_LIST, LOCATED, MAX_BRANCHES, SYMBOL, Assembly,
                        Conflict, Relation, Structure, assembly_axes, axis_table,
                        format_joints, make_pattern, merge_conditions, plan_structure)

__all__ = ["parse_structure", "looks_like_notation"]

_RESERVED = frozenset({"all", "coaxial", "concurrent"})
_SEPARATORS = (("_|_", "⊥"), ("||", "∥"), ("∥", "∥"), ("‖", "∥"), ("⊥", "⊥"), ("⟂", "⊥"),
               ("-", "-"), ("−", "-"), ("–", "-"))
_PUNCTUATION = "{}[](),;+@"
_KIND = {symbol: kind for kind, symbol in SYMBOL.items()}



@dataclass(frozen=True)
class _Token:
    kind: str          # joint, sep, num, name, punct, end
    value: object
    pos: int
    spelling: str


def _fail(text, pos, message):
    shown = repr(text[pos]) if pos < len(text) else "(end of text)"
    return NotationError(f"{text!r}, character {pos + 1} {shown}: {message}")


def _tokens(text):
    out, i, n = [], 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        for spelling, sep in _SEPARATORS:
            if text.startswith(spelling, i):
                out.append(_Token("sep", sep, i, spelling))
                i += len(spelling)
                break
        else:
            if text.startswith("Pa", i):
                out.append(_Token("joint", "Pa", i, "Pa"))
                i += 2
            elif ch in "RPHCUS":
                out.append(_Token("joint", ch, i, ch))
                i += 1
            elif ch in "0123456789":
                j = i
                while j < n and text[j] in "0123456789":
                    j += 1
                out.append(_Token("num", int(text[i:j]), i, text[i:j]))
                i = j
            elif ch in _PUNCTUATION:
                out.append(_Token("punct", ch, i, ch))
                i += 1
            elif "a" <= ch <= "z":
                j = i
                while j < n and (text[j].isascii() and (text[j].isalnum() or text[j] == "_")):
                    j += 1
                out.append(_Token("name", text[i:j], i, text[i:j]))
                i = j
            elif ch.isalpha():
                raise _fail(text, i, f"unknown joint letter {ch!r} (joints: {JOINT_LIST}; "
                                     f"names of directions and points are lower case)")
            elif ch == "|":
                raise _fail(text, i, "a single '|' is not a relation: write '||' or '∥' for "
                                     "parallel, '_|_' or '⊥' for perpendicular")
            else:
                raise _fail(text, i, "unexpected character; expected a joint letter "
                                     f"({JOINT_LIST}), a relation (-, ∥, ⊥), a number or "
                                     "one of { } [ ] ( ) , ; + @")
    out.append(_Token("end", None, n, ""))
    return out


class _Reader:
    """A cursor over the tokens of one text (the recursive-descent parser below)."""

    def __init__(self, text):
        self.text = text
        self.tokens = _tokens(text)
        self.index = 0

    def peek(self, offset=0):
        return self.tokens[min(self.index + offset, len(self.tokens) - 1)]

    def take(self):
        token = self.peek()
        self.index += 1
        return token

    def at(self, kind, value=None, offset=0):
        token = self.peek(offset)
        return token.kind == kind and (value is None or token.value == value)

    def error(self, message, token=None):
        return _fail(self.text, (token or self.peek()).pos, message)


def _structure(reader):
    branches, raw_conditions, own = [], [], []
    while True:
        first = len(branches)
        patterns, clauses = _term(reader)
        branches += patterns
        for condition, token in clauses:
            own.append((replace(condition, branches=tuple(range(first, len(branches)))), token))
        if len(branches) > MAX_BRANCHES:
            raise reader.error(f"too many branches: at most {MAX_BRANCHES} are allowed")
        if reader.at("punct", "+"):
            reader.take()
            continue
        break
    if reader.at("punct", "["):
        raw_conditions = _assembly_block(reader, branches)
    if not reader.at("end"):
        expected = "the end of the text" if raw_conditions else "'+', '[' or the end of the text"
        raise reader.error(f"expected {expected}")
    return _checked_structure(reader, tuple(branches), own + raw_conditions)


def _term(reader):
    count = 1
    if reader.at("num"):
        token = reader.take()
        count = token.value
        if count < 1:
            raise reader.error("a branch count must be 1 or more", token)
        if count > MAX_BRANCHES:
            raise reader.error(f"a branch count of {count} is too many (at most "
                               f"{MAX_BRANCHES} branches)", token)
        if not reader.at("sep", "-"):
            raise reader.error(f"expected '-' after the branch count {count} "
                               f"(as in 3-{{-R-P-S-}} or 3-RPS)")
        reader.take()
    pattern, conditions = _branch(reader)
    return [pattern] * count, conditions


def _branch(reader):
    """``(pattern, [(Assembly, token)])``: the branch and its own assembly clauses."""
    braced = reader.at("punct", "{")
    if braced:
        reader.take()
        if reader.at("sep", "-"):
            reader.take()
        if reader.at("punct", "}"):
            raise reader.error("empty branch: expected a joint letter "
                               f"({JOINT_LIST}) inside the braces")
    elif reader.at("sep"):
        raise reader.error("a branch starts with a joint letter; the leading '-' of Yang's "
                           "notation needs braces, as in {-R-P-S-}")
    joints, raws = _chain(reader, braced)
    conditions = []
    if reader.at("punct", ";"):
        reader.take()
        _clauses(reader, joints, raws, conditions)
        if braced and _closing_dash(reader):
            reader.take()
    if braced:
        if not reader.at("punct", "}"):
            raise reader.error("expected '}' to close the branch (relation clauses go "
                               "after ';', as in {-U-P-U-; 1∥5, 2∥4})")
        reader.take()
    return _checked_pattern(reader, joints, raws), conditions


def _chain(reader, braced):
    joints, raws = [], []
    token = reader.peek()
    if token.kind != "joint":
        raise reader.error(_expected_joint(token, None))
    joints.append(reader.take().value)
    compact = separated = False
    while True:
        token = reader.peek()
        if token.kind == "joint":
            if separated:
                raise reader.error("expected a relation (-, ∥, ⊥) between joints: a chain "
                                   "is either separated (R-P-S) or compact (RPS), not both")
            compact = True
            joints.append(reader.take().value)
            continue
        if token.kind != "sep":
            break
        after = reader.peek(1)
        if token.value == "-" and braced and after.kind == "punct" and after.value in "};":
            reader.take()
            break
        if braced and after.kind == "end":
            raise reader.error("the branch is not closed: expected '}'", after)
        if compact:
            raise reader.error("a compact chain (joint letters only, as in RPS) cannot "
                               "have relations; write R-P-S, R∥P-S, ...")
        separated = True
        reader.take()
        if after.kind != "joint":
            raise reader.error(_expected_joint(after, f"{token.spelling!r}"), after)
        left = joints[-1]
        axes_before = sum(JOINT_AXES[j] for j in joints)
        joints.append(reader.take().value)
        if token.value != "-":
            if "S" in (left, after.value):
                raise reader.error(f"an S joint has no axis to be "
                                   f"{'parallel' if token.value == '∥' else 'perpendicular'} "
                                   f"to; write '-' next to an S", token)
            kind = "parallel" if token.value == "∥" else "perpendicular"
            raws.append((Relation(kind, (axes_before, axes_before + 1)), token))
    return joints, raws


def _closing_dash(reader):
    """A '-' right before '}': Yang's trailing dash, also accepted after the clauses."""
    return reader.at("sep", "-") and reader.at("punct", "}", offset=1)


def _expected_joint(token, after):
    """The message for a missing joint letter; ``after`` is the relation before it, if any."""
    where = "to start a branch" if after is None else f"after {after}"
    if token.kind == "name" and token.value.upper() in ("R", "P", "H", "C", "U", "S", "PA"):
        return f"expected a joint letter {where}; joint letters are upper case " \
               f"({JOINT_LIST})"
    if after is not None and (token.kind == "end" or token.kind == "punct"):
        return f"expected a joint letter ({JOINT_LIST}) {where}; a chain cannot end with " \
               f"a relation"
    return f"expected a joint letter ({JOINT_LIST}) {where}"


def _axis(reader, joints, s_centre=False):
    """An axis number of the branch; an S axis only with ``s_centre`` (before ``@``)."""
    token = reader.peek()
    if token.kind != "num":
        raise reader.error("expected an axis number")
    reader.take()
    table = axis_table(joints)
    a = token.value
    if not 1 <= a <= len(table):
        raise reader.error(f"axis {a} is out of range: this branch "
                           f"({format_joints(joints)}) has axes 1 to {len(table)}", token)
    j, kind = table[a - 1]
    if kind == "S" and not s_centre:
        raise reader.error(f"axis {a} belongs to the S joint (joint {j + 1}); S axes cannot "
                           f"be referenced, an S has only a centre (which can pass through a "
                           f"common point: {a}@o)", token)
    return a, token


def _common_name(reader, what):
    """The name of a common direction or point after ∥, ⊥ or @ (``what`` says which)."""
    target = reader.peek()
    if target.kind != "name" or target.value in _RESERVED:
        raise reader.error(f"expected a name for the common {what} "
                           f"(such as {'o' if what == 'point' else 'd'})", target)
    return reader.take().value


def _own_condition(reader, joints, a, first, symbol, conditions):
    """A clause ``a∥d``, ``a⊥d`` or ``a@o``: this branch's axis and a common name."""
    kind = _KIND[symbol]
    table = axis_table(joints)
    if kind == "through" and table[a - 1][1] not in LOCATED and table[a - 1][1] != "S":
        raise reader.error(f"axis {a} is a {table[a - 1][1]} axis: a direction without a "
                           f"position, so it cannot pass through a point (only R, H, C and U "
                           f"axes can)", first)
    name = _common_name(reader, "point" if kind == "through" else "direction")
    conditions.append((Assembly(kind, name, (a,)), first))


def _clauses(reader, joints, raws, conditions):
    table = axis_table(joints)
    while True:
        token = reader.peek()
        if token.kind == "num":
            a, first = _axis(reader, joints, s_centre=reader.at("punct", "@", offset=1))
            related = named = False
            if reader.at("punct", "@"):
                reader.take()
                _own_condition(reader, joints, a, first, "@", conditions)
                named = True
            while not named and reader.at("sep") and not _closing_dash(reader):
                sep = reader.take()
                if sep.value == "-":
                    raise reader.error("'-' is not a relation between axes; write ∥ "
                                       "(parallel) or ⊥ (perpendicular)", sep)
                if reader.at("name"):
                    _own_condition(reader, joints, a, first, sep.value, conditions)
                    named = True
                    break
                if not reader.at("num"):
                    raise reader.error(f"expected an axis number or the name of a common "
                                       f"direction (such as d) after {sep.spelling!r}")
                b, second = _axis(reader, joints)
                if a == b:
                    raise reader.error(f"axis {a} is related to itself", second)
                kind = "parallel" if sep.value == "∥" else "perpendicular"
                raws.append((Relation(kind, (a, b)), first))
                a, first, related = b, second, True
            if not (related or named):
                raise reader.error(f"expected ∥, ⊥ or @ after axis {a}")
        elif token.kind == "name" and token.value in ("coaxial", "concurrent"):
            reader.take()
            if not reader.at("punct", "("):
                raise reader.error(f"expected '(' after {token.value}, as in "
                                   f"{token.value}(1,2)")
            reader.take()
            axes = []
            while True:
                a, at = _axis(reader, joints)
                if a in axes:
                    raise reader.error(f"axis {a} is listed twice", at)
                if table[a - 1][1] not in LOCATED:
                    raise reader.error(f"axis {a} is a {table[a - 1][1]} axis: a direction "
                                       f"without a position, so it cannot be {token.value} "
                                       f"(only R, H, C and U axes can)", at)
                axes.append(a)
                if reader.at("punct", ","):
                    reader.take()
                    continue
                if reader.at("punct", ")"):
                    reader.take()
                    break
                raise reader.error("expected ',' or ')' in the axis list")
            if len(axes) < 2:
                raise reader.error(f"{token.value}(...) needs two or more axes", token)
            raws.append((Relation(token.value, tuple(axes)), token))
        elif token.kind == "name":
            raise reader.error(f"unknown relation {token.value!r}; relations are a∥b, a⊥b, "
                               f"coaxial(a,b,...), concurrent(a,b,...) and, with a common "
                               f"direction or point, a∥d, a⊥d, a@o")
        else:
            raise reader.error("expected a relation clause (a∥b, a⊥b, coaxial(a,b,...), "
                               "concurrent(a,b,...))")
        if reader.at("punct", ","):
            reader.take()
            continue
        if reader.at("num") or reader.at("name"):
            raise reader.error("expected ',' between relation clauses")
        return


def _checked_pattern(reader, joints, raws):
    relations = [r for r, _ in raws]
    try:
        return make_pattern(joints, relations)
    except Conflict:
        pass
    for k in range(1, len(raws) + 1):
        try:
            make_pattern(joints, relations[:k])
        except Conflict as conflict:
            raise reader.error(f"contradictory relations: {conflict}", raws[k - 1][1]) from None
    raise AssertionError("unreachable: the whole set failed but no prefix did")


def _assembly_block(reader, branches):
    opening = reader.take()
    raws, pending = [], []
    if reader.at("punct", "]"):
        raise reader.error("empty assembly conditions: write [1∥d], [1⊥d], [1,2,3@o], ...")
    while True:
        token = reader.peek()
        if token.kind == "num":
            pending.append((reader.take().value, token))
        elif token.kind == "name" and token.value == "all":
            pending.append(("all", reader.take()))
        else:
            raise reader.error("expected an axis number or 'all' in the assembly conditions")
        token = reader.peek()
        if (token.kind == "sep" and token.value in "∥⊥") or \
                (token.kind == "punct" and token.value == "@"):
            reader.take()
            kind = _KIND[token.value]
            target = _common_name(reader, "point" if kind == "through" else "direction")
            every = any(a == "all" for a, _ in pending)
            axes = tuple(sorted({a for a, _ in pending if a != "all"}))
            condition = Assembly(kind, target, () if every else axes, every)
            so_far = Structure(tuple(branches))
            for a, at in pending:
                single = Assembly(kind, target, () if a == "all" else (a,), a == "all")
                for b in range(len(branches)):
                    try:
                        assembly_axes(so_far, single, b, "")
                    except Conflict as conflict:
                        raise reader.error(str(conflict), at) from None
            raws.append((condition, pending[0][1]))
            pending = []
        elif token.kind == "sep":
            raise reader.error("expected ∥, ⊥ or @ in an assembly condition; '-' relates nothing")
        if reader.at("punct", ","):
            reader.take()
            continue
        if reader.at("punct", "]"):
            if pending:
                numbers = ", ".join(str(a) for a, _ in pending)
                what = f"axes {numbers} need" if len(pending) > 1 else f"axis {numbers} needs"
                raise reader.error(f"{what} a relation: write {pending[0][0]}∥d, "
                                   f"{pending[0][0]}⊥d or {pending[0][0]}@o")
            reader.take()
            return raws
        raise reader.error(f"expected ',' or ']' to continue the assembly conditions opened "
                           f"at character {opening.pos + 1}")



def _checked_structure(reader, branches, raws):
    conditions = [c for c, _ in raws]
    structure = Structure(branches, merge_conditions(conditions, len(branches)))
    try:
        plan_structure(structure)
        return structure
    except Conflict:
        pass
    for k in range(1, len(raws) + 1):
        try:
            plan_structure(Structure(branches, merge_conditions(conditions[:k], len(branches))))
        except Conflict as conflict:
            raise reader.error(f"contradictory assembly conditions: {conflict}",
                               raws[k - 1][1]) from None
    raise AssertionError("unreachable: the whole set failed but no prefix did")


def parse_structure(text: str) -> Structure:
    """Read Yang-style structure notation (the module docstring gives the grammar).

    Parameters
    ----------
    text : str
        Unicode or ASCII notation, such as ``"3-{-R⊥P-S-}[1⊥d]"`` or
        ``"3-{-R_|_P-S-}[1_|_d]"``.

    Returns
    -------
    Structure
        Branch patterns in canonical form (copies repeated) and the assembly
        conditions merged per name.

    Raises
    ------
    NotationError
        When the text cannot be read or its relations contradict each
        other; the message names the character and what was expected.

    Examples
    --------
    >>> s = parse_structure("2-{-R||R||R-}+{-P-P-P-}")
    >>> [b.joints for b in s.branches]
    [('R', 'R', 'R'), ('R', 'R', 'R'), ('P', 'P', 'P')]
    >>> parse_structure("3-RPS") == parse_structure("3-{-R-P-S-}")
    True
    >>> parse_structure("R∥R; 1⊥2")
    Traceback (most recent call last):
    ...
    gapoc.errors.NotationError: 'R∥R; 1⊥2', character 6 '1': contradictory relations: axis 1 and axis 2 would be both parallel and perpendicular
    """
    if not isinstance(text, str):
        raise TypeError(f"parse_structure expects text, got {type(text).__name__}")
    if not text.strip():
        raise NotationError("empty structure notation: expected joints such as 'R∥R∥R' "
                            "or '3-{-R⊥P-S-}'")
    return _structure(_Reader(text))



def looks_like_notation(text: str) -> bool:
    """A cheap test: is ``text`` meant as structure notation rather than a file name?

    True when the part before any ``;`` or ``[`` is made of joint letters,
    relations, counts, braces and ``+`` only (so ``3-RPS`` and ``R∥R∥R`` are
    notation, ``sarrus``, ``Sarrus`` and ``3-RPS.json`` are not).  A text
    that looks like notation may still fail to parse, with a helpful error.

    >>> [looks_like_notation(t) for t in ("6-UPS", "R||R||R", "3-{-R⊥P-S-}[1⊥d]", "sarrus",
    ...                                   "3-RPS.json", "legs/3-RPS", "")]
    [True, True, True, False, False, False, False]
    """
    if not isinstance(text, str):
        return False
    text = text.strip()
    if not text or any(ch in text for ch in "./\\"):
        return False
    head = text
    for stop in ";[":
        head = head.split(stop, 1)[0]
    head = head.replace("Pa", "")
    for spelling, _ in _SEPARATORS:
        head = head.replace(spelling, " ")
    if not any(ch in "RPHCUS" for ch in head) and "Pa" not in text:
        return False
    return all(ch in "RPHCUS0123456789{}+ " or ch.isspace() for ch in head)


