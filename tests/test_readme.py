"""The README's Python examples run as doctests, so its numbers stay true."""

from __future__ import annotations

import doctest
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def _python_blocks(text: str) -> list:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_python_examples(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                 # catalogue.write("gapoc-catalogue") lands here
    monkeypatch.setenv("GAPOC_CACHE", str(tmp_path / "cache"))
    blocks = _python_blocks(README.read_text(encoding="utf-8"))
    assert blocks, "the README has no Python example"
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for number, block in enumerate(blocks, start=1):
        test = parser.get_doctest(block, {}, f"README block {number}", str(README), 0)
        runner.run(test)
    assert runner.summarize(verbose=False).failed == 0
    assert (tmp_path / "gapoc-catalogue" / "catalogue.csv").is_file()


def _shell_examples(text: str):
    """``(arguments, expected output)`` of every ``$ gapoc analyze ...`` in a text block."""
    import shlex

    for block in re.findall(r"```text\n(.*?)```", text, flags=re.S):
        command, output = None, []
        for line in block.splitlines() + ["$ end"]:
            if line.startswith("$ "):
                if command is not None:
                    yield command, "\n".join(output).rstrip("\n")
                words = shlex.split(line[2:])
                command = words[2:] if words[:2] == ["gapoc", "analyze"] and \
                    not any(w.endswith(".json") for w in words) else None
                output = []
            else:
                output.append(line)


def test_readme_analysis_examples_are_what_gapoc_prints():
    import subprocess
    import sys

    examples = list(_shell_examples(README.read_text(encoding="utf-8")))
    assert len(examples) >= 2
    for arguments, expected in examples:
        result = subprocess.run([sys.executable, "-m", "gapoc", "analyze", *arguments],
                                capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        assert result.stdout.rstrip("\n") == expected, arguments
