"""The ``synthesize`` command: deterministic files, backends, several targets, errors.

The command runs as a subprocess (the installed console script) with
``GAPOC_CACHE`` pointing at the session's temporary library cache.
"""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from gapoc.mechanism_file import dumps_mechanism, load_mechanism
from gapoc.synth.output import write_outputs
from gapoc.synth.search import synthesize
from gapoc.synth.targets import ACCEPTED_TARGETS, parse_target

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesis, synthesize_command  # noqa: E402,F401


def run_cli(args, env, timeout=300):
    return subprocess.run(synthesize_command() + [str(a) for a in args], env=env,
                          capture_output=True, text=True, timeout=timeout)


def folder_bytes(folder: Path) -> dict:
    """Every file under ``folder`` (relative path -> bytes)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


def leftovers(folder: Path) -> list:
    """Staging folders (``.gapoc-staging-*``) and temporary files (``.tmp-*.part``)."""
    return [p.name for p in folder.rglob("*") if p.name.startswith(".") or p.name.endswith(".part")]


def read_rows(folder: Path) -> list:
    with open(folder / "catalogue.csv", encoding="utf-8", newline="") as handle:
        return list(csv.DictReader(handle))


# --------------------------------------------------------------------------
# determinism


@pytest.fixture(scope="module")
def jobs_runs(tmp_path_factory, cli_env):
    """``--jobs 1`` and ``--jobs 2`` runs of 1T0R, max 3 joints."""
    base = tmp_path_factory.mktemp("cli-jobs")
    folders = {}
    for jobs in (1, 2):
        out = base / f"jobs{jobs}"
        # the second run computes everything again: nothing read from the first's caches
        fresh = ["--no-cache"] if jobs == 2 else []
        done = run_cli(["--target", "1T0R", "--max-joints", 3, "--out", out, "--jobs", jobs]
                       + fresh, cli_env)
        assert done.returncode == 0, done.stderr
        assert "wrote" in done.stdout and "1T0R:" in done.stdout
        folders[jobs] = out
    return folders


def test_jobs_do_not_change_the_bytes(jobs_runs):
    one, two = folder_bytes(jobs_runs[1]), folder_bytes(jobs_runs[2])
    assert "catalogue.csv" in one and len(one) > 10
    assert one == two
    rows = read_rows(jobs_runs[1])
    assert sorted(f"mechanisms/{r['id']}.json" for r in rows) == \
        sorted(k for k in one if k.startswith("mechanisms/"))
    assert all(r["mechanism_file"] == f"mechanisms/{r['id']}.json" for r in rows)
    assert not leftovers(jobs_runs[1]) and not leftovers(jobs_runs[2])


def test_cli_matches_the_library_call(jobs_runs, synthesis, tmp_path):
    """The command writes exactly what write_outputs writes for the same synthesis."""
    result = synthesis("1T0R", max_joints=3)
    write_outputs([result], tmp_path)
    assert folder_bytes(tmp_path) == folder_bytes(jobs_runs[2])


def test_rerun_gives_the_same_bytes_and_no_temporary_files(jobs_runs, cli_env):
    out = jobs_runs[2]
    before = folder_bytes(out)
    stale = out / "mechanisms" / "1T0R-9999.json"
    stale.write_text("{}", encoding="utf-8")
    done = run_cli(["--target", "1T0R", "--max-joints", 3, "--out", out, "--jobs", 2,
                    "--quiet"], cli_env)
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""                       # --quiet
    assert folder_bytes(out) == before             # the stale file of another run is gone
    assert not leftovers(out)
    assert sorted(p.name for p in out.iterdir()) == ["catalogue.csv", "index.html", "mechanisms",
                                                    "sketches"]


def test_dask_backend_gives_the_same_rows(synthesis, synth_cache):
    distributed = pytest.importorskip("distributed")
    reference = synthesis("1T0R", max_joints=3)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        result = synthesize("1T0R", max_joints=3, backend="dask", cache=False,
                            scheduler=cluster.scheduler_address)

    def public(rows):
        return [{k: v for k, v in row.items() if not k.startswith("_")} for row in rows]

    assert public(result.rows) == public(reference.rows)
    assert [dumps_mechanism(result.mechanisms[r["id"]]) for r in result.rows] == \
        [dumps_mechanism(reference.mechanisms[r["id"]]) for r in reference.rows]


def test_several_targets_write_one_catalogue(tmp_path, cli_env):
    targets_file = tmp_path / "targets.txt"
    targets_file.write_text("# two targets\n0T1R   # a rotation\n\n1T0R\n", encoding="utf-8")
    out = tmp_path / "out"
    done = run_cli(["--target", "1T0R", "--targets-file", targets_file, "--max-joints", 2,
                    "--out", out, "--jobs", 1], cli_env)
    assert done.returncode == 0, done.stderr
    rows = read_rows(out)
    targets = [r["target"] for r in rows]
    assert set(targets) == {"1T0R", "0T1R"}
    assert targets == sorted(targets, key=["1T0R", "0T1R"].index)   # --target first, once
    assert len({r["id"] for r in rows}) == len(rows)
    for row in rows:
        assert row["type"] == row["target"] and row["verified"] == "true"
        mechanism = load_mechanism(out / row["mechanism_file"])
        assert len(mechanism.branches) == int(row["n_branches"])
    assert sorted(p.name for p in (out / "mechanisms").iterdir()) == \
        sorted(f"{r['id']}.json" for r in rows)


# --------------------------------------------------------------------------
# targets and errors


def test_every_accepted_target_parses():
    expected = {f"{a}T{b}R" for a in range(4) for b in range(4) if 1 <= a + b <= 6}
    assert set(ACCEPTED_TARGETS) == expected and len(expected) == 15
    for a in range(4):
        for b in range(4):
            if 1 <= a + b <= 6:
                assert parse_target(f"{a}T{b}R") == (a, b)
                assert parse_target(f" {a}t{b}r ") == (a, b)


def _assert_clean_error(done, out, *words):
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and "Traceback" not in done.stdout
    assert done.stderr.startswith("error: ")
    for word in words:
        assert word in done.stderr, (word, done.stderr)
    assert not (out / "catalogue.csv").exists()


@pytest.mark.parametrize("target", ["4T0R", "0T0R", "3T", "xyz"])
def test_malformed_targets_exit_2(target, tmp_path, cli_env):
    out = tmp_path / "out"
    done = run_cli(["--target", target, "--out", out, "--max-joints", 2, "--jobs", 1], cli_env)
    _assert_clean_error(done, out, repr(target), *ACCEPTED_TARGETS)


def test_a_malformed_target_in_a_file_exits_2(tmp_path, cli_env):
    targets_file = tmp_path / "targets.txt"
    targets_file.write_text("1T0R\n4T0R\n", encoding="utf-8")
    out = tmp_path / "out"
    done = run_cli(["--targets-file", targets_file, "--out", out, "--max-joints", 2], cli_env)
    _assert_clean_error(done, out, "'4T0R'", "3T0R")


@pytest.mark.parametrize("args, words", [
    (["--max-joints", 7], ["--max-joints", "7"]),
    (["--jobs", 0], ["--jobs", "0"]),
    (["--backend", "dask"], ["--scheduler"]),
    (["--branches", 1], ["--branches", "1"]),
    (["--joints", "R,Q"], ["Q", "R, P, Pa, H"]),
    ([], ["--target"]),                                   # no target at all
    (["--targets-file", "/nonexistent/targets.txt"], ["--targets-file"]),
    (["--max-perpendicular", -1], ["--max-perpendicular", "-1", "≥ 0"]),
])
def test_bad_options_exit_2(args, words, tmp_path, cli_env):
    out = tmp_path / "out"
    target = [] if not args or args[0] == "--targets-file" else ["--target", "1T0R"]
    done = run_cli(target + list(args) + ["--out", out], cli_env)
    _assert_clean_error(done, out, *words)


def test_max_perpendicular_that_is_not_a_number_exits_2(tmp_path, cli_env):
    out = tmp_path / "out"
    done = run_cli(["--target", "1T0R", "--max-perpendicular", "two", "--out", out], cli_env)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "--max-perpendicular" in done.stderr and not out.exists()


def test_max_perpendicular_reaches_the_enumeration(tmp_path, cli_env):
    from gapoc.synth.patterns import enumerate_patterns

    counts = {}
    for n in (0, 2):
        done = run_cli(["--target", "2T0R", "--max-joints", 2, "--max-perpendicular", n,
                        "--out", tmp_path / f"p{n}", "--jobs", 1, "--no-page"], cli_env)
        assert done.returncode == 0, done.stderr
        counts[n] = int(done.stdout.split("(")[1].split(" branch patterns")[0])
    for n, count in counts.items():
        assert count == sum(1 for _ in enumerate_patterns(2, max_perpendicular=n))
    assert counts[0] < counts[2]
