"""The catalogue page in a real browser (headless Chromium), against the CSV.

The page's filters (JavaScript) and :func:`gapoc.synth.ranking.filter_rows`
(Python) are two implementations of one rule; the tests compare them row by
row.  The page reads its filters from the address, so a test sets them in the
URL and reads the DOM after the script ran (``--dump-dom``).

The browser tests skip when no Chromium is found, unless the environment sets
``GAPOC_REQUIRE_BROWSER=1`` (CI does), then they fail.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import pytest

from gapoc.catalogue.csv_io import read_catalogue
from gapoc.synth.ranking import filter_rows

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesize_command  # noqa: E402,F401

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars")


def _browser():
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    if os.environ.get("GAPOC_REQUIRE_BROWSER") == "1":
        pytest.fail(f"GAPOC_REQUIRE_BROWSER=1 but none of {', '.join(BROWSERS)} is on PATH")
    pytest.skip("no Chromium on PATH (set GAPOC_REQUIRE_BROWSER=1 to make this a failure)")


@pytest.fixture(scope="module")
def browser():
    return _browser()


@pytest.fixture(scope="module")
def site(cli_env, tmp_path_factory):
    """A two-target catalogue written by the command, with its page."""
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run(synthesize_command() + ["--target", "2T0R", "--target", "1T0R",
                                                  "--max-joints", "3", "--jobs", "2",
                                                  "--out", str(out), "--quiet"],
                          env=cli_env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def csv_rows(site):
    return read_catalogue(site / "catalogue.csv")


def _run(browser, *args):
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=180)


class _Dom(HTMLParser):
    """Rows (id, hidden, family, sketch drawn), the visible count and body attributes."""

    def __init__(self, text):
        super().__init__()
        self.rows, self.families, self.body, self.count, self._count = [], [], {}, None, False
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body":
            self.body = a
        elif tag == "tr" and a.get("class") == "row":
            self.rows.append({"id": a["data-id"], "hidden": "hidden" in a,
                              "family": a["data-family"], "drawn": None})
        elif tag == "tr" and a.get("class") == "family":
            self.families.append({"family": a["data-family"], "hidden": "hidden" in a})
        elif tag == "img" and self.rows:
            self.rows[-1]["drawn"] = a.get("data-drawn")
        self._count = a.get("id") == "visible-count"

    def handle_data(self, data):
        if self._count:
            self.count, self._count = int(data), False


def _dom(browser, site, address=""):
    done = _run(browser, "--virtual-time-budget=20000", "--dump-dom",
                (site / "index.html").as_uri() + address)
    assert done.returncode == 0, done.stderr[-2000:]
    dom = _Dom(done.stdout)
    assert dom.body.get("data-ready") == "1", "the page's script did not finish"
    return dom


def _shown(dom):
    return [r["id"] for r in dom.rows if not r["hidden"]]


def test_every_csv_row_is_on_the_page_once(browser, site, csv_rows):
    dom = _dom(browser, site, "#group=0")
    assert [r["id"] for r in dom.rows] == [r["id"] for r in csv_rows]   # the CSV's order
    assert dom.count == len(csv_rows) and not any(r["hidden"] for r in dom.rows)
    grouped = _dom(browser, site)                                     # grouped by family
    assert sorted(r["id"] for r in grouped.rows) == sorted(r["id"] for r in csv_rows)
    seen, previous = set(), None
    for row in grouped.rows:                                          # each family contiguous
        if row["family"] != previous:
            assert row["family"] not in seen, row["family"]
            seen.add(row["family"])
            previous = row["family"]


def _low_over_constraints(rows):
    return min(int(r["over_constraints"]) for r in rows)


@pytest.mark.parametrize("address, filters", [
    ("?max_oc=LOW", {"max_over_constraints": "LOW"}),
    ("?base=1", {"base_actuated_only": True}),
    ("#no_pa=1&max_joints=2", {"no_parallelogram": True, "max_joints_per_leg": 2}),
    ("?max_kappa=0&no_pa=1", {"max_kappa": 0, "no_parallelogram": True}),
    ("#no_inactive=1", {"no_inactive": True}),
], ids=["over-constraints", "base", "no-pa-joints", "kappa", "no-inactive"])
def test_a_filter_hides_what_filter_rows_drops(browser, site, csv_rows, address, filters):
    low = _low_over_constraints(csv_rows)
    address = address.replace("LOW", str(low))
    filters = {k: (low if v == "LOW" else v) for k, v in filters.items()}
    dom = _dom(browser, site, address)
    expected = {r["id"] for r in filter_rows(csv_rows, **filters)}
    assert set(_shown(dom)) == expected
    assert dom.count == len(expected)
    if address.startswith(("?max_oc", "#no_inactive")):
        assert 0 < len(expected) < len(csv_rows)                      # the test can fail
    shown_families = {r["family"] for r in dom.rows if not r["hidden"]}
    for head in dom.families:                                        # empty families hidden
        assert head["hidden"] == (head["family"] not in shown_families)


def test_target_and_text_filters(browser, site, csv_rows):
    dom = _dom(browser, site, "?target=1T0R")
    assert set(_shown(dom)) == {r["id"] for r in csv_rows if r["target"] == "1T0R"}
    dom = _dom(browser, site, "?q=Pa%E2%8A%A5C")                      # "Pa⊥C"
    expected = {r["id"] for r in csv_rows if "pa⊥c" in " ".join(
        r[k] for k in ("structure", "family", "branch_poc", "platform_poc", "known_mechanism",
                       "assembly", "variants", "special_cases")).lower()}
    assert expected and set(_shown(dom)) == expected


def test_sorting_a_column(browser, site, csv_rows):
    order = {r["id"]: k for k, r in enumerate(csv_rows)}
    oc = {r["id"]: int(r["over_constraints"]) for r in csv_rows}
    dom = _dom(browser, site, "#sort=oc&group=0")
    ids = [r["id"] for r in dom.rows]
    assert ids == sorted(ids, key=lambda i: (oc[i], order[i]))
    dom = _dom(browser, site, "#sort=oc&desc=1&group=0")
    ids = [r["id"] for r in dom.rows]
    assert ids == sorted(ids, key=lambda i: (-oc[i], order[i]))
    assert [oc[i] for i in ids] != sorted(oc[i] for i in ids)         # the order changed
    inactive = {r["id"]: r["inactive_joints"] for r in csv_rows}
    dom = _dom(browser, site, "#sort=inactive&group=0")               # a text column
    ids = [r["id"] for r in dom.rows]
    assert ids == sorted(ids, key=lambda i: (inactive[i], order[i]))


def test_every_sketch_has_a_drawing(browser, site, csv_rows):
    dom = _dom(browser, site, "?eager=1")
    undrawn = [r["id"] for r in dom.rows if not r["drawn"] or int(r["drawn"]) <= 0]
    assert not undrawn, undrawn[:10]
    for row in csv_rows:
        root = ET.parse(site / "sketches" / f"{row['id']}.svg").getroot()
        shapes = [e for e in root.iter() if e.tag.rsplit("}", 1)[-1] in ("path", "circle")]
        assert len(shapes) > 4, row["id"]


def test_sketches_load_as_their_rows_come_near_the_view(browser, site, csv_rows):
    dom = _dom(browser, site)
    drawn = [r["id"] for r in dom.rows if r["drawn"] and int(r["drawn"]) > 0]
    assert drawn and len(drawn) < len(csv_rows) / 2        # the first rows, not all
    assert set(drawn) <= {r["id"] for r in dom.rows[:len(drawn) + 10]}


def test_the_page_is_offline_and_small(site, csv_rows):
    text = (site / "index.html").read_text(encoding="utf-8")
    assert "<link" not in text and "src=\"http" not in text and "src=http" not in text
    assert "https://" not in text and "http://" not in text.replace("http://www.w3.org", "")
    assert len(text.encode()) < 2000 * len(csv_rows) + 30_000
    sketches = sum(p.stat().st_size for p in (site / "sketches").iterdir())
    assert sketches < 15_000 * len(csv_rows)


def test_a_screenshot_shows_the_page(browser, site, tmp_path):
    shot = tmp_path / "page.png"
    done = _run(browser, f"--screenshot={shot}", "--window-size=1280,900",
                "--virtual-time-budget=10000", (site / "index.html").as_uri())
    assert done.returncode == 0, done.stderr[-2000:]
    data = shot.read_bytes()
    assert data.startswith(b"\x89PNG") and len(data) > 20_000        # not a blank page


def test_the_page_shows_inactive_joints_variants_and_special_cases(site, csv_rows):
    text = (site / "index.html").read_text(encoding="utf-8")
    assert "<th data-sort=\"inactive\">inactive joints</th>" in text
    assert "id=f-no_inactive" in text
    flagged = [r for r in csv_rows if r["inactive_joints"]]
    assert flagged and all(f'data-inactive="{r["inactive_joints"]}"' in text for r in flagged)
    for column, label in (("variants", "also written"), ("special_cases", "special cases")):
        listed = [r for r in csv_rows if r[column]]
        assert listed, column                                         # the data has some
        assert text.count(f"<span class=listed>{label} (") == len(listed)
