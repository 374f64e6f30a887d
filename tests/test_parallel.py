"""Running tasks in this process, with joblib (loky) and on dask: same results, same order."""

from __future__ import annotations

import io

import pytest

from gapoc.errors import GapocError
from gapoc.synth.parallel import _progress, chunked, run_tasks


def _square(x):
    return x * x


def _slow_first(x):
    # later tasks finish first: the order of the results must still be the tasks'
    import time

    time.sleep(0.05 if x == 0 else 0)
    return -x


@pytest.mark.parametrize("size", [1, 2, 3, 7, 10])
def test_chunks_cover_the_items_in_order(size):
    items = list(range(7))
    chunks = chunked(items, size)
    assert [x for chunk in chunks for x in chunk] == items
    assert all(1 <= len(c) <= size for c in chunks)


def test_no_items_no_chunks():
    assert chunked([], 3) == []


@pytest.mark.parametrize("jobs", [1, 2])
def test_loky_keeps_the_order(jobs):
    tasks = list(range(9))
    assert run_tasks(_slow_first, tasks, jobs=jobs) == [-x for x in tasks]
    assert run_tasks(_square, tasks, jobs=jobs) == [x * x for x in tasks]


def test_dask_gives_the_same_results():
    distributed = pytest.importorskip("distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                            dashboard_address=None) as client:
        assert run_tasks(_slow_first, list(range(6)), backend="dask", scheduler=client) == \
            run_tasks(_slow_first, list(range(6)), jobs=1)


def test_dask_needs_a_scheduler():
    pytest.importorskip("distributed")
    with pytest.raises(GapocError, match="scheduler"):
        run_tasks(_square, [1, 2], backend="dask")


def test_unknown_backend_is_refused_by_name():
    with pytest.raises(GapocError, match="unknown backend 'spark'"):
        run_tasks(_square, [1], backend="spark")


def test_progress_bar_draws_and_clears():
    out = io.StringIO()
    assert list(_progress(range(4), 4, "stage", True, out)) == [0, 1, 2, 3]
    text = out.getvalue()
    assert "4/4" in text and text.endswith("\r")
    quiet = io.StringIO()
    assert list(_progress(range(4), 4, "stage", False, quiet)) == [0, 1, 2, 3]
    assert quiet.getvalue() == ""
