"""The shape of the house: layers that hold, small modules, nothing of one machine.

* The engine (``gapoc_core/``, installed as ``gapoc``), ``rules/`` and
  ``catalogue/`` never import ``gapoc.synth``; only the package face
  (``gapoc/__init__.py``, lazily) and the command line may.
* No module over :data:`MAX_LINES` lines.
* No absolute path of any machine in the repository's files.
"""

from __future__ import annotations

import ast
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {"gapoc_core": "gapoc", "rules": "gapoc.rules", "catalogue": "gapoc.catalogue",
           "synth": "gapoc.synth"}
#: modules allowed to import the synthesiser from below it
SYNTH_IMPORTERS = {"gapoc_core/__init__.py", "gapoc_core/cli.py"}
MAX_LINES = 600


def _modules(folder):
    return sorted((ROOT / folder).glob("*.py"))


def _imports(path: Path) -> set:
    """The absolute module names a file imports (relative imports resolved)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = FOLDERS[path.parent.name]
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


@pytest.mark.parametrize("path", [p for f in ("gapoc_core", "rules", "catalogue")
                                  for p in _modules(f)], ids=lambda p: f"{p.parent.name}/{p.name}")
def test_lower_layers_never_import_the_synthesiser(path):
    relative = f"{path.parent.name}/{path.name}"
    if relative in SYNTH_IMPORTERS:
        return
    offending = sorted(n for n in _imports(path) if n == "gapoc.synth" or
                       n.startswith("gapoc.synth."))
    assert not offending, f"{relative} imports {offending}"


def test_the_import_reader_sees_relative_imports():
    assert "gapoc.synth.search" in _imports(ROOT / "synth" / "api.py")
    assert "gapoc.mechanism" in _imports(ROOT / "gapoc_core" / "api.py")


@pytest.mark.parametrize("path", [p for f in FOLDERS for p in _modules(f)],
                         ids=lambda p: f"{p.parent.name}/{p.name}")
def test_no_module_is_too_long(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{path.parent.name}/{path.name} has {lines} lines"


_MACHINE_PATH = re.compile(r"(?<![\w.])/(work|root|home/\w+|Users/\w+)/")


def test_no_absolute_path_of_a_machine():
    listed = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if listed.returncode != 0:  # pragma: no cover - a source tree without git
        pytest.skip("not a git checkout")
    found = []
    for name in listed.stdout.splitlines():
        path = ROOT / name
        if path.suffix in {".png", ".svg"} or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        found.extend(f"{name}:{n}" for n, line in enumerate(text.splitlines(), 1)
                     if _MACHINE_PATH.search(line))
    assert not found, found


def test_the_machine_path_pattern():
    slash = "/"  # not written out, or this file would hold the paths it looks for
    assert _MACHINE_PATH.search(f"see {slash}work{slash}shared/YANG.md")
    assert _MACHINE_PATH.search(f'Path("{slash}root{slash}venv/bin/x")')
    assert not _MACHINE_PATH.search("../shared/YANG.md and http://x.org/work/y")
