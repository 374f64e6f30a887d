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
