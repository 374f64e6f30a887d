"""The command line: ``gapoc analyze`` (and ``gapoc synthesize``), a thin layer over :mod:`gapoc.api`.

Every error a user can cause is printed as one line on standard error with
exit status 2; no traceback, nothing half-written.  Library errors name the
parameter (``reference_point``); :func:`flag_message` gives the flag instead.
"""

from __future__ import annotations

import json
import re
import sys
from typing import Mapping

import click

from .errors import GapocError

__all__ = ["main", "flag_message"]

_ANALYZE_FLAGS = {"reference_point": "--reference-point", "plot": "--plot"}


def flag_message(error: Exception, flags: Mapping[str, str]) -> str:
    """The message of a library error with parameter names replaced by their flags.

    A name is replaced where it is the subject of the message (``name must``,
    ``name:``, ``name =``, ``name is``), never inside ordinary words.

    >>> flag_message(ValueError("max_joints must be between 1 and 6, got 9"),
    ...              {"max_joints": "--max-joints"})
    '--max-joints must be between 1 and 6, got 9'
    >>> flag_message(ValueError("branches: 1 is too few; two branches at least"),
    ...              {"branches": "--branches"})
    '--branches: 1 is too few; two branches at least'
    """
    text = str(error)
    for name, flag in flags.items():
        text = re.sub(rf"(?<![\w-]){re.escape(name)}(?=( must|:| =| is ))", flag, text)
    return text


def fail(error: Exception, flags: Mapping[str, str] = _ANALYZE_FLAGS):
    """Print ``error: <message>`` on standard error and exit with status 2."""
    click.echo(f"error: {flag_message(error, flags)}", err=True)
    sys.exit(2)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="gapoc")
def main():
    """gapoc: POC sets of robot mechanisms, computed exactly in geometric algebra."""


@main.command()
@click.argument("mechanism")
@click.option("--json", "as_json", is_flag=True, help="Print the SPEC §3 JSON report.")
@click.option("--derive", is_flag=True,
              help="Also print the symbolic derivation (joint vectors, outer and shuffle products).")
@click.option("--reference-point", metavar="X,Y,Z",
              help="The reference point o′ on the output link (default: the file's, or a generic one).")
@click.option("--plot", metavar="FILE.svg",
              help="Also draw the mechanism (a kinematic sketch) into this SVG file.")
def analyze(mechanism, as_json, derive, reference_point, plot):
    """What motion does MECHANISM have?

    MECHANISM is a gapoc.mechanism/1 file, a catalogue name (delta, 3-RPS, ...)
    or a structure notation ('R∥R∥R', '3-{-R⊥P-S-}[1⊥d]').
    """
    from . import api

    try:
        model = api.load(mechanism)
        report = api.analyze(model, reference_point=reference_point)
        text = None
        if derive:
            from .derivation import format_derivation

            text = format_derivation(api.derive(model, reference_point=reference_point))
        if plot is not None:
            from .sketch import write_sketch

            if not plot.lower().endswith(".svg"):
                raise GapocError(f"plot: a sketch is an SVG file; give a name ending in .svg, "
                                 f"got {plot!r}")
            write_sketch(model, plot, title=model.name)
    except GapocError as error:
        fail(error)
    if as_json:
        payload = report.to_dict()
        if text is not None:
            payload["derivation"] = text
        click.echo(json.dumps(payload, ensure_ascii=False, indent=1))
        return
    if text is not None:
        click.echo(text)
        click.echo("")
    click.echo(report.text())


@main.command(name="synthesize", context_settings={"ignore_unknown_options": True,
                                                   "allow_extra_args": True})
@click.pass_context
def synthesize_subcommand(ctx):
    """Which mechanisms have this motion? (same as the ``synthesize`` command)"""
    from gapoc.synth.cli import synthesize

    synthesize.main(args=ctx.args, prog_name="gapoc synthesize", standalone_mode=True)


if __name__ == "__main__":  # pragma: no cover
    main()
