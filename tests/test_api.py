"""The Python API (``gapoc.analyze``, ``gapoc.load``, ``gapoc.synthesize``, …) and its
agreement with the command line: ``to_dict()`` is ``gapoc analyze --json``, ``text()`` the
human report, ``Catalogue.write`` the files of ``synthesize --out``."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synth_fixtures import cli_env, synth_cache, synthesis  # noqa: E402,F401

import gapoc
from gapoc.catalogue.csv_io import read_catalogue
from gapoc.errors import GapocError, MechanismError
from gapoc.mechanism_file import load_mechanism

EXAMPLES = Path(__file__).resolve().parent / "data" / "examples"


def _cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "gapoc", *map(str, args)], capture_output=True,
                          text=True, env=env)


@pytest.mark.parametrize("spec", ["delta", "3-{-R⊥P-S-}[1⊥d]", "R∥R∥R",
                                  str(EXAMPLES / "3-RPS.json")])
def test_to_dict_is_the_cli_json(spec):
    result = _cli("analyze", spec, "--json")
    assert result.returncode == 0, result.stderr
    assert gapoc.analyze(spec).to_dict() == json.loads(result.stdout)


def test_text_is_the_cli_report():
    result = _cli("analyze", "3-RPS")
    assert result.returncode == 0, result.stderr
    assert gapoc.analyze("3-RPS").text() == result.stdout.rstrip("\n")


def test_every_input_form_gives_the_same_analysis():
    path = EXAMPLES / "delta-RRPaR.json"
    by_path = gapoc.analyze(path)
    by_text = gapoc.analyze(str(path))
    by_model = gapoc.analyze(load_mechanism(str(path)))
    assert by_path == by_text == by_model
    assert gapoc.load(path).name == load_mechanism(str(path)).name


def test_report_attributes_read_the_json():
    report = gapoc.analyze("delta")
    data = report.to_dict()
    assert report.dof == data["dof"] == 3
    assert report.xi == tuple(data["xi"])
    assert report.platform.type == "3T0R" and report.platform.translations == 3
    assert report.platform.translation_span - report.platform.translations == \
        report.platform.derived
    assert [b.name for b in report.branches] == [b["name"] for b in data["branches"]]
    assert report.at_configuration.platform == report.platform
    assert report.actuation.valid and report.actuation.joints == tuple(data["actuation"]["joints"])
    assert report.coupling["kappa"] == data["coupling"]["kappa"]
    assert report.full_cycle["poses_agree"] is True
    assert report.inactive_joints == tuple(data["full_cycle"]["inactive_joints"]) == ()
    assert report.reference_point == (14, -7, Fraction(17, 2))


def test_report_is_frozen():
    report = gapoc.analyze("R∥R∥R")
    with pytest.raises(dataclasses.FrozenInstanceError):
        report.dof = 5
    with pytest.raises(TypeError):
        report.full_cycle["moved"] = False
    first = report.to_dict()
    first["dof"] = 99
    assert report.to_dict()["dof"] == 3


@pytest.mark.parametrize("point", ["1,2,3", (1, 2, 3), ("1", "2", "3"), (1.0, 2, Fraction(3))])
def test_reference_point_forms(point):
    report = gapoc.analyze("R∥R∥R", reference_point=point)
    assert report.reference_point == (1, 2, 3)
    assert report.reference_point_chosen is False


@pytest.mark.parametrize("point, words", [("1,2", "three numbers"), ((1, 2), "three numbers"),
                                          ("1,x,3", "reference_point"), (5, "three numbers")])
def test_bad_reference_point_names_the_parameter(point, words):
    with pytest.raises(MechanismError, match="reference_point") as error:
        gapoc.analyze("R∥R∥R", reference_point=point)
    assert words in str(error.value)


def test_cli_names_the_flag_not_the_parameter():
    result = _cli("analyze", "R∥R∥R", "--reference-point", "1,2")
    assert result.returncode == 2
    assert result.stderr.startswith("error: --reference-point:")
    assert "Traceback" not in result.stderr and result.stdout == ""


@pytest.mark.parametrize("bad", ["no such thing", "missing.json", 42])
def test_load_refuses_what_it_cannot_read(bad):
    with pytest.raises(MechanismError):
        gapoc.load(bad)


def test_derive_and_notation_calls():
    structure = gapoc.parse_structure("3-{-R⊥P-S-}[1⊥d]")
    mechanism = gapoc.build_mechanism(structure)
    assert len(mechanism.branches) == 3
    derivation = gapoc.derive(mechanism)
    assert derivation.platform.generic.type == gapoc.analyze(mechanism).platform.type == "1T2R"


def test_synthesis_names_load_lazily():
    code = ("import sys, gapoc; gapoc.analyze('delta'); "
            "print(any(m.startswith('gapoc.synth') for m in sys.modules)); "
            "gapoc.synthesize; print('gapoc.synth.search' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.stdout.split() == ["False", "True"], result.stderr
    assert {"synthesize", "Catalogue", "CatalogueRow"} <= set(dir(gapoc))


# --- synthesis -------------------------------------------------------------

def test_catalogue_rows_are_the_csv_rows(tmp_path, synth_cache):
    catalogue = gapoc.synthesize("2T0R", max_joints=3, jobs=1)
    assert catalogue.counts["accepted"] == len(catalogue.rows) > 0
    catalogue.write(tmp_path / "out")
    written = read_catalogue(tmp_path / "out" / "catalogue.csv")
    assert [r["id"] for r in written] == [row.id for row in catalogue.rows]
    for row, text in zip(catalogue.rows, written):
        assert text["structure"] == row.structure and text["type"] == row.type == "2T0R"
        assert int(text["dof"]) == row.dof
        assert (tmp_path / "out" / row.mechanism_file).is_file()
        assert len(row.mechanism.branches) == row.n_branches
        assert (row.inactive_joints, row.variants, row.special_cases) == \
            (text["inactive_joints"], text["variants"], text["special_cases"])
    with pytest.raises(dataclasses.FrozenInstanceError):
        catalogue.rows[0].dof = 1


def test_catalogue_write_equals_the_cli_output(tmp_path, cli_env):
    gapoc.synthesize("1T0R", max_joints=3, jobs=1).write(tmp_path / "api")
    result = subprocess.run([sys.executable, "-m", "gapoc.synth", "--target", "1T0R",
                             "--max-joints", "3", "--jobs", "1", "--quiet",
                             "--out", str(tmp_path / "cli")], capture_output=True, text=True,
                            env=cli_env)
    assert result.returncode == 0, result.stderr
    api_files = sorted(p.relative_to(tmp_path / "api") for p in (tmp_path / "api").rglob("*")
                       if p.is_file())
    cli_files = sorted(p.relative_to(tmp_path / "cli") for p in (tmp_path / "cli").rglob("*")
                       if p.is_file())
    assert api_files == cli_files and api_files
    for name in api_files:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def test_several_targets(synth_cache):
    catalogue = gapoc.synthesize(["1T0R", "0T1R"], max_joints=2, jobs=1)
    assert catalogue.targets == ("1T0R", "0T1R")
    assert {row.target for row in catalogue.rows} == {"1T0R", "0T1R"}
    assert sum(c["accepted"] for c in catalogue.counts_by_target.values()) == len(catalogue.rows)
    with pytest.raises(GapocError, match="counts_by_target"):
        catalogue.counts


@pytest.mark.parametrize("target, options, words", [
    ("3T0R", {"max_joint": 3}, "unknown option max_joint"),
    ("3T0R", {"max_joints": 9}, "max_joints"),
    ("9T9R", {}, "9T9R"),
    ([], {}, "at least one target"),
])
def test_synthesis_errors_name_the_parameter(target, options, words):
    with pytest.raises(GapocError, match=words):
        gapoc.synthesize(target, **options)


@pytest.mark.parametrize("text, name", [
    ("R-R-R", "{-R-R-R-}"),            # notation: a general 3R, not the planar 3R of alias RRR
    ("3-R-P-S", "3-{-R-P-S-}"),        # notation: R and P general, not the Lee-Shah 3-R⊥P-S
    ("RRR", "serial-planar-3R"),       # an alias as written
    ("3-RPS", "3-RPS"),
    ("r||r||r", "serial-planar-3R"),   # an alias, ASCII and case aside
    ("Tsai", "3-UPU"),
])
def test_notation_is_not_captured_by_a_catalogue_alias(text, name):
    assert gapoc.load(text).name == name


def test_a_general_chain_is_analysed_as_written():
    assert gapoc.analyze("R-R-R").platform.type != gapoc.analyze("RRR").platform.type


def test_api_names_stay_functions_after_every_module_is_imported():
    # a submodule named like an API function would replace it on first import
    import importlib
    import pkgutil

    for info in pkgutil.walk_packages(gapoc.__path__, "gapoc."):
        importlib.import_module(info.name)
    for name in ("analyze", "load", "derive", "parse_structure", "build_mechanism",
                 "synthesize"):
        assert callable(getattr(gapoc, name)) and not isinstance(getattr(gapoc, name),
                                                                 type(gapoc)), name


def test_one_printer_writes_every_catalogue_text(synth_cache):
    # the structure column is the notation's canonical text, and each leg's text is what
    # the same printer writes for the branch read back from it
    from gapoc.notation import format_structure
    from gapoc.notation_printer import branch_text

    catalogue = gapoc.synthesize(["0T3R", "3T0R"], max_joints=3, jobs=1)
    assert catalogue.rows
    for row in catalogue.rows:
        structure = gapoc.parse_structure(row.structure)
        assert format_structure(structure) == row.structure
        assert branch_text(structure.branches[0]) == row.branch_structures
