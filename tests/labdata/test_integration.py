"""Imported test data end to end: template, fill, import, show, export, and scenes that name the material.

What the issue asks of the user store and the commands: one command imports a workbook; the
reduced properties and the flow function appear in ``materials show`` and drive the methods of
a scene, with their provenance (file, hash, version); a re-import is detected; a changed file is
a new version; bad workbooks are rejected with nothing written.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import openpyxl
import pytest

from silocheck.cli import main
from silocheck.labdata.reduce import reduce_workbook
from silocheck.labdata.store import MaterialStore
from silocheck.labdata.workbook import read_workbook
from silocheck.plugins import load_registry
from silocheck.runner import run_scene
from silocheck.scene_io import scene_from_dict
from silocheck.units import G_STANDARD
from tests.labdata.workbooks import write_lab_workbook

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_WORKBOOK = ROOT / "examples" / "lab" / "coal_shear_tests.xlsx"
EXAMPLE_SCENE = ROOT / "examples" / "lab" / "coal_hopper_lab.toml"

MATERIAL = {"name": "Test coal", "bulk density [kg/m3]": 850, "lab": "test lab"}
LOCI = [  # (test, sigma_E, tau_E, shear points, storage time) [kPa, h]: loci tau = c + sigma tan 35 deg, E below them
    ("A", 2.0, 1.6, [(0.5, 0.65), (1.0, 1.0), (1.5, 1.35)], 0),
    ("B", 5.0, 3.7, [(1.25, 1.375), (2.5, 2.25), (3.75, 3.125)], 0),
    ("T", 2.0, 1.9, [(0.5, 0.85), (1.0, 1.2), (1.5, 1.55)], 24),
]
WALLS = {"stainless 2B": [(1.0, 0.5), (2.0, 0.9), (4.0, 1.7)], "mild steel": [(1.0, 0.7), (2.0, 1.3), (4.0, 2.5)]}


def cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _registry(db: Path, monkeypatch):
    monkeypatch.setenv("SILOCHECK_DB", str(db))
    return load_registry(environ={"SILOCHECK_PLUGINS": ""})


@pytest.fixture
def workbook(tmp_path):
    return write_lab_workbook(tmp_path / "coal.xlsx", MATERIAL, LOCI, walls=WALLS, density=[(1.0, 800.0), (4.0, 860.0)])


def _rows(db: Path) -> list:
    with sqlite3.connect(db) as conn:
        return conn.execute("SELECT slug, version, sha256, workbook_json FROM versions ORDER BY slug, version").fetchall()


# --- import, show, export ---------------------------------------------------------------------


def test_import_json_gives_the_public_names_per_locus_and_overall(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    code, out, err = cli(capsys, "materials", "import", workbook, "--db", db, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["status"] == "new material" and doc["version"] == 1 and doc["name"] == "Test coal"
    wb = read_workbook(workbook)
    assert doc["sha256"] == wb.sha256 and doc["file"] == "coal.xlsx"
    reduced = reduce_workbook(wb)
    # per locus, in kPa and deg, equal to the reduction itself
    by_test = {r["test"]: r for r in doc["loci"]}
    for lr in reduced.loci:
        row = by_test[lr.test]
        assert row["sigma_1"] == pytest.approx(lr.sigma_1 / 1000.0, rel=1e-12)
        assert row["f_c"] == pytest.approx(lr.f_c / 1000.0, rel=1e-12)
        assert row["cohesion"] == pytest.approx(lr.cohesion / 1000.0, rel=1e-12)
        assert row["internal_friction_angle"] == pytest.approx(lr.phi_lin, rel=1e-12)
        assert row["effective_friction_angle"] == pytest.approx(lr.delta, rel=1e-12)
    overall = doc["overall"]
    assert overall["design_locus"] == "A"  # the instantaneous locus with the lowest sigma_1
    assert overall["sigma_1"] == by_test["A"]["sigma_1"] and overall["f_c"] == by_test["A"]["f_c"]
    assert overall["effective_friction_angle"] == by_test["A"]["effective_friction_angle"]
    assert overall["bulk_density"] == 850.0
    assert set(overall["wall_friction_angle"]) == {"stainless 2B", "mild steel"}
    assert doc["units"]["sigma_1"] == "kPa" and doc["units"]["wall_friction_angle"] == "deg"


def test_round_trip_template_fill_import_show_export(tmp_path, capsys):
    template, db = tmp_path / "template.xlsx", tmp_path / "store.db"
    code, out, _ = cli(capsys, "materials", "template", template)
    assert code == 0 and template.exists()
    book = openpyxl.load_workbook(template)  # fill it as lab staff would: the name, then rows under the headers
    book["Material"]["B2"] = "Round trip limestone"
    ws = book["Yield loci"]
    header = next(r for r in range(1, ws.max_row + 1) if ws.cell(r, 1).value)
    for i, (sigma, tau) in enumerate([(0.5, 0.65), (1.0, 1.0), (1.5, 1.35)]):
        for col, value in enumerate(("A", 2.0, 1.6, sigma, tau, 0), start=1):
            ws.cell(header + 1 + i, col, value)
    book.save(template)
    code, out, err = cli(capsys, "materials", "import", template, "--db", db)
    assert code == 0, err
    assert "new material (version 1)" in out
    code, out, err = cli(capsys, "materials", "show", "round trip limestone", "--db", db)
    assert code == 0, err
    assert "lab/round-trip-limestone" in out and "template.xlsx" in out and "version 1 of 1" in out
    assert "effective_friction_angle" in out and "flow_function" in out
    export = tmp_path / "export.json"
    code, out, err = cli(capsys, "materials", "export", "Round trip limestone", "--db", db, "-o", export)
    assert code == 0, err
    doc = json.loads(export.read_text())
    assert doc["format"] == "silocheck-material/1" and doc["version"] == 1
    assert doc["provenance"]["file"] == "template.xlsx" and len(doc["provenance"]["sha256"]) == 64
    # the raw rows come back with their sheet and row references
    rows = doc["raw"]["loci"][0]["points"]
    assert [(p["sigma"], p["tau"]) for p in rows] == [(500.0, 650.0), (1000.0, 1000.0), (1500.0, 1350.0)]
    assert all(p["ref"]["sheet"] == "Yield loci" for p in rows)
    assert doc["design"]["effective_friction_angle"]["basis"].startswith("delta of locus 'A'")


def test_same_file_again_is_detected_and_nothing_is_written(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    before = _rows(db)
    code, out, _ = cli(capsys, "materials", "import", workbook, "--db", db)
    assert code == 0 and "already imported" in out and "version 1" in out
    assert _rows(db) == before


def test_a_changed_file_is_a_new_version_and_a_scene_can_pin_either(tmp_path, workbook, capsys, monkeypatch):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    changed = write_lab_workbook(tmp_path / "coal.xlsx", {**MATERIAL, "bulk density [kg/m3]": 900}, LOCI, walls=WALLS)
    code, out, _ = cli(capsys, "materials", "import", changed, "--db", db)
    assert code == 0 and "version 2" in out
    rows = _rows(db)
    assert [r[1] for r in rows] == [1, 2] and rows[0][2] != rows[1][2]  # version 1 kept as it was
    registry = _registry(db, monkeypatch)
    scene = {"material": {"name": "test coal"}, "wall": {"friction_angle": 20.0}, "bunker": {"diameter": 2.0, "height": 5.0}}
    latest = scene_from_dict(scene, registry.materials)
    pinned = scene_from_dict({**scene, "material": {"name": "test-coal@1"}}, registry.materials)
    assert latest.material.weight_density == pytest.approx(900.0 * G_STANDARD)
    assert pinned.material.weight_density == pytest.approx(850.0 * G_STANDARD)
    assert "version 2" in latest.material.source and "version 1" in pinned.material.source
    assert pinned.material.name == "lab/test-coal@1"
    code, out, _ = cli(capsys, "materials", "show", "test coal", "--version", "1", "--db", db)
    assert code == 0 and "version 1 of 2" in out
    code, _, err = cli(capsys, "materials", "show", "test coal", "--version", "3", "--db", db)
    assert code == 2 and "version 3" in err


def test_dry_run_writes_nothing_and_creates_no_store(tmp_path, workbook, capsys):
    db = tmp_path / "sub" / "store.db"
    code, out, err = cli(capsys, "materials", "import", workbook, "--db", db, "--dry-run")
    assert code == 0, err
    assert "dry run, nothing written" in out and "new material" in out
    assert not db.exists()


def test_list_and_show_work_without_a_store(tmp_path, capsys):
    db = tmp_path / "missing.db"
    code, out, err = cli(capsys, "materials", "list", "--db", db)
    assert code == 0, err
    assert "lab: imported test data" in out and "(none)" in out
    code, out, _ = cli(capsys, "materials", "show", "wheat", "--db", db)
    assert code == 0 and "en1991-4/wheat" in out
    assert not db.exists()


def test_a_rejected_workbook_leaves_the_store_as_it_was(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    before = db.read_bytes()
    bad = write_lab_workbook(tmp_path / "bad.xlsx", {"name": "Bad coal"}, LOCI)
    book = openpyxl.load_workbook(bad)
    book["Yield loci"]["D3"] = "about one"
    book.save(bad)
    code, out, err = cli(capsys, "materials", "import", bad, "--db", db)
    assert code == 2 and out == ""
    assert "sheet 'Yield loci', cell D3" in err and "'about one'" in err and "expected a number" in err
    assert db.read_bytes() == before


def test_a_corrupt_store_is_a_clear_error_for_every_command(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    db.write_bytes(b"this is not a database" * 100)
    for argv in (("materials", "list"), ("materials", "import", workbook), ("materials", "show", "wheat")):
        code, out, err = cli(capsys, *argv, "--db", db)
        assert code == 2, argv
        assert f"{db} is not a silocheck material store" in err, err
        assert "Traceback" not in err
    assert db.read_bytes() == b"this is not a database" * 100


# --- scenes that name an imported material -----------------------------------------------------


def test_the_methods_read_every_property_from_the_store(tmp_path, workbook, capsys, monkeypatch):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    registry = _registry(db, monkeypatch)
    reduced = reduce_workbook(read_workbook(workbook))
    d = reduced.design
    scene = scene_from_dict(
        {
            "material": {"name": "Test coal"},
            "wall": {"surface": "Stainless  2B"},  # case and spacing do not matter
            "hopper": {"shape": "conical", "half_angle": 10.0, "outlet": 0.3, "height": 2.0},
        },
        registry.materials,
    )
    m = scene.material
    assert m.internal_friction_angle == pytest.approx(d["internal_friction_angle"], rel=1e-12)
    assert m.effective_friction_angle == pytest.approx(d["effective_friction_angle"], rel=1e-12)
    assert m.cohesion == pytest.approx(d["cohesion"], rel=1e-12)
    assert m.weight_density == pytest.approx(850.0 * G_STANDARD, rel=1e-12)
    assert [c for p in m.flow_function for c in p] == pytest.approx([c for p in d["flow_function"] for c in p], rel=1e-12)
    assert list(m.time_flow_functions) == ["24 h"]
    for field in ("internal_friction_angle", "effective_friction_angle", "cohesion", "flow_function", "time_flow_functions", "weight_density"):
        assert "coal.xlsx version 1" in m.provenance[field], field
    assert "locus 'A'" in m.provenance["effective_friction_angle"]
    (wall,) = [w for w in reduced.walls if w.wall == "stainless 2B"]
    assert scene.wall.friction_angle == pytest.approx(wall.slope_angle, rel=1e-12)
    assert scene.wall.adhesion == pytest.approx(wall.adhesion, rel=1e-12)
    assert "wall test 'stainless 2B'" in scene.wall.provenance["friction_angle"]
    report = run_scene(scene, registry, methods=["jenike"])
    (jenike,) = report.results
    assert jenike.status == "ok", jenike.reason
    # the flow function and time flow function from the store were used, and the wall friction at the outlet reported
    assert jenike.values["governing_flow_function"] in ("instantaneous", "24 h")
    assert jenike.values["wall_friction_angle_used"] > wall.slope_angle
    assert "coal.xlsx version 1" in report.material["provenance"]["flow_function"]


def test_scene_fields_override_the_store_and_say_so(tmp_path, workbook, capsys, monkeypatch):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    registry = _registry(db, monkeypatch)
    scene = scene_from_dict(
        {"material": {"name": "Test coal", "cohesion": 0.0}, "wall": {"surface": "mild steel", "friction_angle": 25.0}, "bunker": {"diameter": 2.0, "height": 5.0}},
        registry.materials,
    )
    assert scene.material.cohesion == 0.0 and "cohesion" not in scene.material.provenance
    assert "effective_friction_angle" in scene.material.provenance
    # the wall test is one measured locus: a scene that gives phi_w takes neither phi_w' nor c_w from it
    assert scene.wall.friction_angle == 25.0 and scene.wall.adhesion == 0.0
    assert "friction_angle" not in scene.wall.provenance and "adhesion" not in scene.wall.provenance


def test_an_unknown_wall_surface_names_the_ones_measured(tmp_path, workbook, capsys, monkeypatch):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    scene = tmp_path / "scene.toml"
    scene.write_text('[material]\nname = "Test coal"\n[wall]\nsurface = "PTFE"\n[bunker]\ndiameter = 2.0\nheight = 5.0\n')
    code, _, err = cli(capsys, "run", scene, "--db", db)
    assert code == 2
    assert "wall.surface = 'PTFE'" in err and "'stainless 2B'" in err and "'mild steel'" in err
    scene.write_text('[material]\nweight_density = 8\ninternal_friction_angle = 30\n[wall]\nsurface = "PTFE"\n[bunker]\ndiameter = 2.0\nheight = 5.0\n')
    code, _, err = cli(capsys, "run", scene, "--db", db)
    assert code == 2 and "needs material.name" in err


def test_the_bundled_example_imports_runs_and_reports_its_provenance(tmp_path, capsys):
    db = tmp_path / "store.db"
    code, out, err = cli(capsys, "materials", "import", EXAMPLE_WORKBOOK, "--db", db)
    assert code == 0, err
    xlsx = tmp_path / "lab.xlsx"
    code, out, err = cli(capsys, "run", EXAMPLE_SCENE, "--db", db, "--xlsx", xlsx)
    assert code in (0, 1), err  # 1: a design check fails (the outlet is too small for the 24 h flow function)
    with MaterialStore(db) as store:
        stored = store.get("Coal (lab)")
    inputs = openpyxl.load_workbook(xlsx)["Inputs"]
    sources = [str(row[4].value or "") for row in inputs.iter_rows(min_row=2)]
    assert any(f"coal_shear_tests.xlsx version {stored.version}, sha256 {stored.sha256[:12]}" in s for s in sources)
    assert any(stored.sha256 in str(row[2].value or "") for row in inputs.iter_rows(min_row=2))  # material.source: the full hash
    assert any("wall test 'stainless 2B'" in s for s in sources)


def test_the_store_option_works_before_and_after_the_action(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    for argv in (("materials", "--db", db, "list"), ("materials", "list", "--db", db)):
        code, out, _ = cli(capsys, *argv)
        assert code == 0 and "lab/test-coal" in out and str(db) in out, argv
    code, out, _ = cli(capsys, "materials", "--db", db, "export", "test coal")  # to standard output
    assert code == 0 and json.loads(out)["name"] == "Test coal"


def test_a_locus_with_one_point_is_named_and_a_workbook_with_nothing_usable_is_refused(tmp_path, capsys):
    db = tmp_path / "store.db"
    lonely = ("A", 2.0, 1.6, [(0.5, 0.65)], 0)
    only = write_lab_workbook(tmp_path / "only.xlsx", {"name": "Lonely"}, [lonely])
    code, out, err = cli(capsys, "materials", "import", only, "--db", db)
    assert code == 2 and out == "" and not db.exists()
    assert "nothing was imported" in err and "locus 'A': 1 shear point (sheet 'Yield loci', row 2)" in err and "at least 2" in err
    mixed = write_lab_workbook(tmp_path / "mixed.xlsx", {"name": "Mixed", "bulk density [kg/m3]": 800}, [lonely, LOCI[1]])
    code, out, err = cli(capsys, "materials", "import", mixed, "--db", db, "--json")
    assert code == 0, err
    doc = json.loads(out)
    failed = [r for r in doc["loci"] if r["status"] == "failed"]
    assert [r["test"] for r in failed] == ["A"] and "sheet 'Yield loci', row 2" in failed[0]["reason"]
    assert doc["overall"]["design_locus"] == "B"  # the usable locus still gives the design values


@pytest.mark.parametrize("units", [{"stress": "kPa"}, {"stress": "Pa"}], ids=["kPa", "Pa"])
def test_a_synthetic_workbook_reduces_to_the_exact_answers(tmp_path, units):
    """Known loci written to Excel and read back: E on each locus, so N92's closed forms (6.6.5)-(6.6.8) are exact."""
    import math

    phi = 35.0
    t = math.tan(math.radians(phi))
    levels = [("A", 2.0, 0.4), ("B", 5.0, 0.6), ("C", 10.0, 0.9)]  # (test, sigma_E [kPa], c [kPa])
    loci = [(name, sig, c + sig * t, [(f * sig, c + f * sig * t) for f in (0.3, 0.5, 0.7)], 0) for name, sig, c in levels]
    path = write_lab_workbook(tmp_path / "exact.xlsx", {"name": "Exact"}, loci, walls={"w": [(1.0, 0.2 + t), (3.0, 0.2 + 3 * t)]}, units=units)
    reduced = reduce_workbook(read_workbook(path))
    for (name, sig, c), lr in zip(levels, reduced.loci):
        assert lr.test == name and lr.status == "ok", lr.reason
        sigma_e, tau_e = sig * 1e3, (c + sig * t) * 1e3
        tan_l = tau_e / sigma_e
        sec = 1.0 / math.cos(math.radians(phi))
        sigma_1 = sigma_e * (1 + tan_l * (t + sec))  # (6.6.5)
        sigma_3 = sigma_e * (1 + tan_l * (t - sec))  # (6.6.6)
        delta = math.degrees(math.asin(tan_l * sec / (1 + tan_l * t)))  # (6.6.7)
        f_c = 2 * c * 1e3 * (1 + math.sin(math.radians(phi))) / math.cos(math.radians(phi))
        assert lr.cohesion == pytest.approx(c * 1e3, rel=1e-6)
        assert lr.phi_lin == pytest.approx(phi, rel=1e-6)
        assert lr.sigma_1 == pytest.approx(sigma_1, rel=1e-6)
        assert lr.sigma_2 == pytest.approx(sigma_3, rel=1e-6)
        assert lr.delta == pytest.approx(delta, rel=1e-6)
        assert lr.f_c == pytest.approx(f_c, rel=1e-6)
        assert lr.phi_sf == pytest.approx(math.degrees(math.atan(tan_l)), rel=1e-6)
    (wall,) = reduced.walls
    assert wall.slope_angle == pytest.approx(phi, rel=1e-6) and wall.adhesion == pytest.approx(200.0, rel=1e-6)
    assert [p for pair in reduced.design["flow_function"] for p in pair] == pytest.approx(
        [v for lr in reduced.loci for v in (lr.sigma_1, lr.f_c)], rel=1e-12
    )


def test_show_of_a_pinned_name_shows_that_version(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    changed = write_lab_workbook(tmp_path / "coal2.xlsx", {**MATERIAL, "bulk density [kg/m3]": 900}, LOCI)
    assert cli(capsys, "materials", "import", changed, "--db", db)[0] == 0
    code, out, _ = cli(capsys, "materials", "show", "test-coal@1", "--db", db)
    assert code == 0 and "version 1 of 2: coal.xlsx" in out
    code, out, _ = cli(capsys, "materials", "show", "test coal", "--db", db)
    assert code == 0 and "version 2 of 2: coal2.xlsx" in out


# --- found in review ---------------------------------------------------------------------------


def test_a_name_that_differs_only_in_case_is_refused_not_made_a_version(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    other = write_lab_workbook(tmp_path / "other.xlsx", {**MATERIAL, "name": "TEST COAL"}, LOCI)
    code, out, err = cli(capsys, "materials", "import", other, "--db", db)
    assert code == 2 and "names the material 'TEST COAL', but the store" in err and "holds 'Test coal' under the same key 'test-coal'" in err
    assert [r[1] for r in _rows(db)] == [1]
    at = write_lab_workbook(tmp_path / "at.xlsx", {**MATERIAL, "name": "coal@2"}, LOCI)
    code, _, err = cli(capsys, "materials", "import", at, "--db", db)
    assert code == 2 and "may not contain '@' or '/'" in err


def test_reimport_with_another_locus_model_is_refused_and_an_ignored_note_is_said(tmp_path, workbook, capsys):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    code, out, err = cli(capsys, "materials", "import", workbook, "--db", db, "--locus-model", "warren_spring", "--json")
    assert code == 2 and out == ""
    assert "already imported as version 1 with the linear locus model" in err and "warren_spring was not stored" in err
    code, out, _ = cli(capsys, "materials", "import", workbook, "--db", db, "--note", "report 42")
    assert code == 0 and "the note 'report 42' was not stored" in out


def test_a_damaged_record_leaves_other_materials_usable_and_is_named(tmp_path, workbook, capsys, monkeypatch):
    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    other = write_lab_workbook(tmp_path / "other.xlsx", {**MATERIAL, "name": "Other coal"}, LOCI)
    assert cli(capsys, "materials", "import", other, "--db", db)[0] == 0
    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE versions SET reduced_json = '{broken' WHERE slug = 'other-coal'")
    scene = tmp_path / "scene.toml"
    scene.write_text('[material]\nname = "wheat"\n[wall]\nfriction_angle = 20\n[bunker]\ndiameter = 2.0\nheight = 5.0\n')
    assert cli(capsys, "run", scene, "--db", db)[0] in (0, 1)  # the curated library and the other material still work
    scene.write_text('[material]\nname = "Test coal"\n[wall]\nfriction_angle = 20\n[bunker]\ndiameter = 2.0\nheight = 5.0\n')
    assert cli(capsys, "run", scene, "--db", db)[0] in (0, 1)
    scene.write_text('[material]\nname = "Other coal"\n[wall]\nfriction_angle = 20\n[bunker]\ndiameter = 2.0\nheight = 5.0\n')
    code, _, err = cli(capsys, "run", scene, "--db", db)
    assert code == 2 and "left out as unreadable: version 1 of 'Other coal'" in err
    code, out, _ = cli(capsys, "materials", "list", "--db", db)
    assert code == 0 and "left out: version 1 of 'Other coal'" in out


def test_a_flow_function_sheet_without_phi_still_gives_its_density(tmp_path, capsys, monkeypatch):
    db = tmp_path / "store.db"
    path = write_lab_workbook(
        tmp_path / "ff.xlsx", {"name": "Tester export", "bulk density [kg/m3]": 700}, flow_function=[(2.0, 1.0), (6.0, 2.0)]
    )
    assert cli(capsys, "materials", "import", path, "--db", db)[0] == 0
    registry = _registry(db, monkeypatch)
    scene = {"material": {"name": "Tester export"}, "wall": {"friction_angle": 20.0}, "bunker": {"diameter": 2.0, "height": 5.0}}
    with pytest.raises(Exception) as info:
        scene_from_dict(scene, registry.materials)
    assert "gives no angle of internal friction" in str(info.value) and "set material.internal_friction_angle" in str(info.value)
    given = scene_from_dict({**scene, "material": {"name": "Tester export", "internal_friction_angle": 30.0}}, registry.materials)
    assert given.material.weight_density == pytest.approx(700.0 * G_STANDARD)
    assert "ff.xlsx version 1" in given.material.provenance["weight_density"]


def test_an_ambiguous_or_falling_wall_surface_is_refused(tmp_path, capsys, monkeypatch):
    db = tmp_path / "store.db"
    walls = {"Steel": [(1.0, 0.4), (3.0, 1.2)], "steel": [(1.0, 0.2), (3.0, 0.6)], "falling": [(1.0, 0.6), (3.0, 0.4)]}
    path = write_lab_workbook(tmp_path / "walls.xlsx", MATERIAL, LOCI, walls=walls)
    assert cli(capsys, "materials", "import", path, "--db", db)[0] == 0
    registry = _registry(db, monkeypatch)
    base = {"material": {"name": "Test coal"}, "bunker": {"diameter": 2.0, "height": 5.0}}
    exact = scene_from_dict({**base, "wall": {"surface": "steel"}}, registry.materials)
    assert exact.wall.name == "steel" and exact.wall.friction_angle == pytest.approx(11.31, abs=0.01)  # atan(0.2), not Steel's 21.8
    with pytest.raises(Exception) as info:
        scene_from_dict({**base, "wall": {"surface": "STEEL"}}, registry.materials)
    assert "could mean any of the wall tests 'Steel', 'steel'" in str(info.value)
    with pytest.raises(Exception) as info:
        scene_from_dict({**base, "wall": {"surface": "falling"}}, registry.materials)
    assert "falling or flat fitted locus" in str(info.value) and "give wall.friction_angle instead" in str(info.value)


def test_the_python_api_resolves_imported_materials_from_the_store_it_is_given(tmp_path, workbook, capsys):
    import silocheck

    db = tmp_path / "store.db"
    assert cli(capsys, "materials", "import", workbook, "--db", db)[0] == 0
    scene = {"material": {"name": "Test coal"}, "wall": {"surface": "stainless 2B"}, "hopper": {"shape": "conical", "half_angle": 10.0, "outlet": 0.3, "height": 2.0}}
    report = silocheck.run(scene, db=db, methods=["jenike"])
    assert report.result("jenike").status == "ok" and "coal.xlsx version 1" in report.material["provenance"]["flow_function"]
    with pytest.raises(Exception, match="not in the material library"):
        silocheck.run(scene)  # without the store: the tests' default store does not exist
