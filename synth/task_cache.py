"""A persistent cache of the synthesiser's per-task results (assemblies, verification).

A task (:class:`gapoc.synth.search.AssemblyTask`, ``VerifyTask``) is a
small value that names everything its result depends on — the branch key,
the assembly, the target, the number of legs, the options — except the code
itself.  So the cache file is named by a digest of the code
(:func:`source_version`: every Python source of ``gapoc``,
``gapoc.synth`` and ``gapoc.rules``): any change to the code starts a new,
empty file and the stale ones are removed.  A result read from the cache
is the result the same code computed for the same task, so a warm run
writes the same rows, byte for byte, as a cold one.

The file lives beside the branch library (``$GAPOC_CACHE``, else
``~/.cache/gapoc``), is written atomically, and one that cannot be read
or written only costs time.  It is a pickle of the process's own results:
never point ``$GAPOC_CACHE`` at a folder others can write.

Examples
--------
>>> import tempfile
>>> folder = tempfile.mkdtemp()
>>> store = TaskCache(folder)
>>> cached_results(store, abs, [-3, 2], lambda f, tasks: [f(t) for t in tasks])
[3, 2]
>>> store.save()
>>> again = TaskCache(folder)
>>> sorted(again.results.items())
[(-3, 3), (2, 2)]
>>> cached_results(again, None, [2, -3], lambda f, tasks: [f(t) for t in tasks])
[2, 3]
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from functools import lru_cache
from pathlib import Path

__all__ = ["TaskCache", "cached_results", "source_version"]


@lru_cache(maxsize=1)
def source_version() -> str:
    """A digest of every Python source file of the package (``gapoc``, ``synth``, ``rules``)."""
    import gapoc
    import gapoc.rules
    import gapoc.synth

    digest = hashlib.sha256()
    for package in (gapoc, gapoc.synth, gapoc.rules):
        folder = Path(package.__file__).resolve().parent
        for path in sorted(folder.glob("*.py")):
            digest.update(f"{package.__name__}/{path.name}".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:20]


class TaskCache:
    """The results of one code version, by task, loaded from and saved to ``folder``.

    ``kind`` names the file (``tasks``: the search's; ``sketches``: the page's
    drawings), so each stage loads only its own results.
    """

    def __init__(self, folder: str, kind: str = "tasks"):
        self.folder = folder
        self.kind = kind
        self.path = os.path.join(folder, f"{kind}-{source_version()}.pickle")
        self.results = {}
        self.changed = False
        try:
            with open(self.path, "rb") as handle:
                loaded = pickle.load(handle)
            if isinstance(loaded, dict):
                self.results = loaded
        except (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError,
                TypeError, ValueError):
            pass  # no cache yet, or one this code cannot read: recompute

    def update(self, pairs) -> None:
        for task, result in pairs:
            self.results[task] = result
            self.changed = True

    def save(self) -> None:
        """Write the results (when new ones came) and remove the files of other code versions."""
        if not self.changed:
            return
        try:
            os.makedirs(self.folder, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=self.folder, prefix=".tmp-", suffix=".part")
            with os.fdopen(handle, "wb") as out:
                pickle.dump(self.results, out, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(temporary, self.path)
            for stale in Path(self.folder).glob(f"{self.kind}-*.pickle"):
                if str(stale) != self.path:
                    stale.unlink(missing_ok=True)
        except OSError:
            return  # a cache that cannot be written only costs time
        self.changed = False


def cached_results(store, function, tasks, run) -> list:
    """``[function(t) for t in tasks]``: what ``store`` holds is read, the rest computed by
    ``run(function, missing_tasks)`` and added to ``store`` (None: no cache)."""
    tasks = list(tasks)
    if store is None:
        return list(run(function, tasks))
    missing = list(dict.fromkeys(t for t in tasks if t not in store.results))
    if missing:
        store.update(zip(missing, run(function, missing)))
    return [store.results[t] for t in tasks]
