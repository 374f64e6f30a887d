"""Running many small tasks: in this process, with joblib (loky), or on dask.

Tasks are plain picklable values (canonical keys, small tuples); results come
back in the order of the tasks whatever the backend, so the output of a
run never depends on ``--jobs`` or the backend.

Examples
--------
>>> run_tasks(abs, [-3, 2, -1], jobs=1)
[3, 2, 1]
"""

from __future__ import annotations

import sys

from gapoc.errors import GapocError

__all__ = ["run_tasks", "chunked", "BACKENDS"]

BACKENDS = ("loky", "dask")


def chunked(items, size: int) -> list[list]:
    """Consecutive slices of ``items`` of at most ``size`` elements."""
    items = list(items)
    return [items[i:i + size] for i in range(0, len(items), size)]


def _progress(iterable, total, label, enabled, stream=None):
    """Yield from ``iterable``, drawing a one-line bar on ``stream`` when enabled.

    >>> import io
    >>> out = io.StringIO()
    >>> list(_progress([1, 2], 2, "work", True, out)), out.getvalue().count("2/2")
    ([1, 2], 1)
    """
    if not enabled or total == 0:
        yield from iterable
        return
    stream = stream or sys.stderr
    width = 30
    for done, item in enumerate(iterable, start=1):
        filled = width * done // total
        stream.write(f"\r{label:<13} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
        stream.flush()
        yield item
    stream.write("\r" + " " * (width + len(label) + 30) + "\r")
    stream.flush()


def run_tasks(function, tasks, *, jobs: int = 1, backend: str = "loky", scheduler=None,
              label: str = "", progress: bool = False) -> list:
    """``[function(t) for t in tasks]``, maybe in parallel; order kept."""
    tasks = list(tasks)
    if backend not in BACKENDS:
        raise GapocError(f"backend: unknown backend {backend!r}; choose one of "
                         f"{', '.join(BACKENDS)}")
    if backend == "dask":
        return _run_dask(function, tasks, scheduler, label, progress)
    if jobs == 1 or len(tasks) <= 1:
        return [function(t) for t in _progress(tasks, len(tasks), label, progress)]
    from joblib import Parallel, delayed

    runner = Parallel(n_jobs=jobs, backend="loky", return_as="generator")
    results = runner(delayed(function)(t) for t in tasks)
    return list(_progress(results, len(tasks), label, progress))


def _run_dask(function, tasks, scheduler, label, progress):
    if not scheduler:       # the missing parameter first, whether or not dask is installed
        raise GapocError("scheduler: the dask backend needs a scheduler address "
                         "(e.g. tcp://127.0.0.1:8786)")
    try:
        from distributed import Client
    except ImportError:
        raise GapocError("the dask backend needs the 'distributed' package: "
                         "pip install 'gapoc[dask]'") from None
    try:
        client = scheduler if hasattr(scheduler, "submit") else Client(scheduler, timeout=20)
    except (OSError, TimeoutError) as error:
        raise GapocError(f"scheduler: cannot reach the dask scheduler {scheduler}: "
                         f"{error}") from None
    try:
        futures = client.map(function, tasks, pure=False)
        results = client.gather(futures)
    finally:
        if client is not scheduler:
            client.close()
    return list(results)
