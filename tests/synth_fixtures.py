"""Shared fixtures of the synthesiser tests (``tests/test_synth_*.py``).

The test files import this module by name (``tests/`` is put on
``sys.path`` by each of them: the suite runs with ``--import-mode=importlib``).

* ``synth_cache`` (session): one temporary branch-library cache for the
  whole session, exported as ``GAPOC_CACHE`` so no test touches
  ``~/.cache``.  pytest makes one fixture definition per module that imports
  it, so the folder itself is memoised here: every module gets the same
  folder and a library computed by one module serves the others.
* ``synthesis(target, **options)``: :func:`gapoc.synth.search.synthesize`
  memoised for the session (results are values; the tests only read them).
* ``cli_env``: the environment for a ``synthesize`` subprocess (same cache).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

_STATE = {}


def _cache_dir(tmp_path_factory) -> Path:
    if "cache" not in _STATE:
        _STATE["cache"] = tmp_path_factory.mktemp("gapoc-cache")
    return _STATE["cache"]


def synthesize_command() -> list:
    """The ``synthesize`` command through the running interpreter.

    ``python -m gapoc.synth`` needs neither PATH nor a fixed path, so the
    tests run the same on a fresh machine as in any virtual environment.
    """
    return [sys.executable, "-m", "gapoc.synth"]


@pytest.fixture(scope="session")
def synth_cache(tmp_path_factory):
    """The session's library cache folder, set as ``GAPOC_CACHE``."""
    folder = _cache_dir(tmp_path_factory)
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("GAPOC_CACHE", str(folder))
        yield folder


@pytest.fixture(scope="session")
def synthesis(synth_cache):
    """``synthesis(target, **options)``: a memoised synthesis run (jobs=2 by default)."""
    from gapoc.synth.search import synthesize

    def run(target, **options):
        options.setdefault("jobs", 2)
        key = (target, tuple(sorted((k, repr(v)) for k, v in options.items())))
        if key not in _STATE:
            _STATE[key] = synthesize(target, **options)
        return _STATE[key]

    return run


@pytest.fixture(scope="session")
def cli_env(synth_cache):
    """Environment variables for a ``synthesize`` subprocess sharing the cache."""
    env = dict(os.environ)
    env["GAPOC_CACHE"] = str(synth_cache)
    return env
