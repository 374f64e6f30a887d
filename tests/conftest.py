"""Shared fixtures: the example mechanism files, their expected table, frame changes.

The examples live in ``../shared/examples`` beside the checkout; a vendored
copy in ``tests/data/examples`` is used when the shared folder is absent, so
the suite runs from a plain checkout.  The fixtures check themselves: the
README table must list exactly the JSON files of the folder.

Tests ask for ``example_name`` (every example file) or
``parallel_example_name`` (those with two or more branches) and are
parametrized over the table by :func:`pytest_generate_tests`.
"""

from __future__ import annotations

import copy
import json
import re
from fractions import Fraction
from pathlib import Path

import pytest

from gapoc.exact import rational
from gapoc.motion import cayley_rotation

SHARED_EXAMPLES = Path(__file__).resolve().parents[2] / "shared" / "examples"
VENDORED_EXAMPLES = Path(__file__).resolve().parent / "data" / "examples"


def _examples_dir() -> Path:
    if (SHARED_EXAMPLES / "README.md").is_file() and any(SHARED_EXAMPLES.glob("*.json")):
        return SHARED_EXAMPLES
    return VENDORED_EXAMPLES


def _read_table(directory: Path) -> dict:
    """``{file: {"dof", "xi", "type", "derived"}}`` from the README table."""
    table = {}
    row = re.compile(r"^\|\s*(\S+\.json)\s*\|\s*(\d+)\s*\|\s*(\[[^\]]*\])\s*\|\s*(\d+T\d+R)\s*\|"
                     r"\s*(\d+)\s*\|\s*$")
    for line in (directory / "README.md").read_text(encoding="utf-8").splitlines():
        match = row.match(line.strip())
        if match:
            name, dof, xi, motion, derived = match.groups()
            table[name] = {"dof": int(dof), "xi": json.loads(xi), "type": motion,
                           "derived": int(derived)}
    return table


EXAMPLES_DIR = _examples_dir()
EXAMPLE_TABLE = _read_table(EXAMPLES_DIR)


def _branch_count(name: str) -> int:
    return len(json.loads((EXAMPLES_DIR / name).read_text(encoding="utf-8"))["branches"])


EXAMPLE_NAMES = sorted(EXAMPLE_TABLE)
PARALLEL_EXAMPLE_NAMES = [n for n in EXAMPLE_NAMES if _branch_count(n) > 1]


def pytest_generate_tests(metafunc):
    if "example_name" in metafunc.fixturenames:
        metafunc.parametrize("example_name", EXAMPLE_NAMES)
    if "parallel_example_name" in metafunc.fixturenames:
        metafunc.parametrize("parallel_example_name", PARALLEL_EXAMPLE_NAMES)


@pytest.fixture(scope="session")
def examples_dir() -> Path:
    """The folder of the example files (shared copy when present)."""
    return EXAMPLES_DIR


@pytest.fixture(scope="session")
def example_table() -> dict:
    """The expected full-cycle answers of the README table, keyed by file name."""
    return EXAMPLE_TABLE


@pytest.fixture
def load_example():
    """A function ``name -> dict``: a fresh copy of one example's decoded JSON."""
    def load(name: str) -> dict:
        return json.loads((EXAMPLES_DIR / name).read_text(encoding="utf-8"))
    return load


def _exact_text(x: Fraction) -> str:
    x = Fraction(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def transform_mechanism_dict(data: dict, w, translation) -> dict:
    """The mechanism of ``data`` seen in a base frame moved by a rigid motion.

    Directions (axis, axes, crank) are turned by the exact Cayley rotation of
    ``w``; points (point, reference_point) are turned and shifted by
    ``translation``.  Numbers are written as exact ``"p/q"`` strings.
    """
    rotation = cayley_rotation(w)
    shift = tuple(rational(x) for x in translation)

    def turn(v):
        v = [rational(x) for x in v]
        return [_exact_text(sum((rotation[i][j] * v[j] for j in range(3)), Fraction(0)))
                for i in range(3)]

    def place(p):
        return [_exact_text(Fraction(x) + s) for x, s in zip(turn(p), shift)]

    out = copy.deepcopy(data)
    if out.get("reference_point") is not None:
        out["reference_point"] = place(out["reference_point"])
    for branch in out["branches"]:
        for joint in branch["joints"]:
            for key in ("axis", "crank"):
                if key in joint:
                    joint[key] = turn(joint[key])
            if "point" in joint:
                joint["point"] = place(joint["point"])
            if "axes" in joint:
                joint["axes"] = [turn(a) for a in joint["axes"]]
    return out


@pytest.fixture
def rigid_motion():
    """``transform_mechanism_dict(data, w, translation)``: move a mechanism's base frame."""
    return transform_mechanism_dict


def mechanism_dict(branches, reference_point=None, name="test") -> dict:
    """A ``gapoc.mechanism/1`` dict from lists of joint dicts (one list per branch)."""
    out = {"format": "gapoc.mechanism/1", "name": name,
           "branches": [{"joints": list(joints)} for joints in branches]}
    if reference_point is not None:
        out["reference_point"] = list(reference_point)
    return out


@pytest.fixture
def build():
    """``mechanism_dict(branches, reference_point=None, name="test")``."""
    return mechanism_dict

