"""``python -m gapoc.synth``: the ``synthesize`` command through the running interpreter."""

from gapoc.synth.cli import synthesize

if __name__ == "__main__":  # pragma: no cover - exercised by the CLI tests in a subprocess
    synthesize(prog_name="synthesize")
