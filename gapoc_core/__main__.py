"""``python -m gapoc``: the ``gapoc`` command through the running interpreter."""

from gapoc.cli import main

if __name__ == "__main__":  # pragma: no cover - exercised by the CLI tests in a subprocess
    main(prog_name="gapoc")
