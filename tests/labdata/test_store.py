"""The user store of imported material test data (silocheck.labdata.store).

Regression tests: the workbooks are built directly from the model dataclasses (no reader, no
reduction), so these tests guard the store alone.
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import sqlite3
import time
from datetime import datetime

import pytest

from silocheck.errors import MaterialNotFound
from silocheck.labdata.model import (
    CellRef,
    Compressibility,
    DensityPoint,
    Fit,
    FlowFunctionFit,
    FlowFunctionRow,
    LabWorkbook,
    LocusResult,
    ReducedMaterial,
    ShearPoint,
    WallResult,
    WallTest,
    YieldLocusTest,
)
from silocheck.labdata.store import (
    EXPORT_FORMAT,
    ImportOutcome,
    MaterialStore,
    StoreError,
    default_store_path,
    export_version,
    reduced_from_json,
    to_jsonable,
    workbook_from_json,
)


def _point(sigma: float, tau: float, row: int, sheet: str = "Shear") -> ShearPoint:
    return ShearPoint(sigma=sigma, tau=tau, ref=CellRef(sheet, row))


def make_workbook(name: str = "Fly ash", sha: str = "a" * 64, file_name: str = "fly-ash.xlsx", tau_scale: float = 1.0) -> LabWorkbook:
    """A workbook using every model type; ``sha``/``tau_scale`` make "another file" of the same material."""
    return LabWorkbook(
        name=name,
        properties={
            "name": name,
            "bulk_density": 950.0,
            "source": "test lab",
            "test_date": "2026-03-01",
            "particle_size": 2.0e-5,
            "moisture": 0.4,
        },
        loci=(
            YieldLocusTest(
                test="L1",
                preshear=_point(4000.0, 2900.0 * tau_scale, 5),
                points=(
                    _point(1000.0, 1200.0 * tau_scale, 6),
                    _point(2000.0, 1800.0 * tau_scale, 7),
                    _point(3000.0, 2400.0 * tau_scale, 8),
                ),
            ),
            YieldLocusTest(test="L1-24h", preshear=_point(4000.0, 2950.0, 10), points=(_point(1500.0, 1700.0, 11),), storage_time_h=24.0),
        ),
        walls=(WallTest(wall="steel 2B", points=(_point(1000.0, 400.0, 3, "Wall"), _point(3000.0, 1000.0, 4, "Wall"))),),
        density=(DensityPoint(sigma_1=4000.0, bulk_density=960.0, ref=CellRef("Density", 3, "B")),),
        flow_function=(FlowFunctionRow(sigma_1=8000.0, f_c=1500.0, ref=CellRef("FlowFunction", 4), bulk_density=980.0, delta=41.0),),
        file_name=file_name,
        sha256=sha,
    )


def make_reduced(phi: float = 34.0) -> ReducedMaterial:
    fit = Fit(n_points=3, rms=12.5, r2=0.998)
    return ReducedMaterial(
        loci=(
            LocusResult(
                test="L1",
                storage_time_h=0.0,
                status="ok",
                sigma_1=9000.0,
                sigma_2=2100.0,
                f_c=1800.0,
                cohesion=480.0,
                phi_lin=phi,
                delta=41.0,
                phi_sf=36.0,
                ff_c=5.0,
                fit=fit,
                flags=("few points",),
                refs=(CellRef("Shear", 5), CellRef("Shear", 6)),
            ),
            LocusResult(test="L1-24h", storage_time_h=24.0, status="failed", reason="E lies above the fitted locus"),
        ),
        flow_functions=(
            FlowFunctionFit(
                storage_time_h=0.0, points=((9000.0, 1800.0), (15000.0, 2500.0)), linear=(0.12, 720.0), linear_fit=fit, power=(600.0, 0.5)
            ),
        ),
        walls=(
            WallResult(
                wall="steel 2B",
                slope_angle=16.7,
                adhesion=100.0,
                sigma_range=(1000.0, 3000.0),
                fit=Fit(2, 0.0, None),
                refs=(CellRef("Wall", 3),),
            ),
        ),
        compressibility=Compressibility(rho_1=900.0, beta=0.03, fit=Fit(1, 0.0), sigma_range=(4000.0, 4000.0)),
        design={
            "internal_friction_angle": phi,
            "effective_friction_angle": 41.0,
            "cohesion": 480.0,
            "bulk_density": 950.0,
            "flow_function": ((9000.0, 1800.0), (15000.0, 2500.0)),
            "time_flow_functions": {"24 h": ((9000.0, 2600.0),)},
        },
        design_basis={"internal_friction_angle": "locus L1 (sheet 'Shear', rows 5-8)", "cohesion": "locus L1"},
        flags=("wall: two points only",),
    )


WB1 = make_workbook()
WB2 = make_workbook(sha="b" * 64, file_name="fly-ash-rev2.xlsx", tau_scale=1.1)
RED1 = make_reduced()
RED2 = make_reduced(phi=35.0)


class Crash(Exception):
    """Stands for anything going wrong midway through an import."""


def _crash(self) -> None:
    raise Crash("injected between the material row and the version row")


def dump(path) -> list[str]:
    """Every row of the file as SQL text, read through a separate connection."""
    conn = sqlite3.connect(path)
    try:
        return list(conn.iterdump())
    finally:
        conn.close()


@pytest.fixture
def db(tmp_path):
    return tmp_path / "store" / "materials.db"


@pytest.fixture
def store(db):
    with MaterialStore(db, create=True) as s:
        yield s


# --------------------------------------------------------------------------- codec


def _has_tuple(value) -> bool:
    if isinstance(value, tuple):
        return True
    if isinstance(value, dict):
        return any(_has_tuple(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_tuple(v) for v in value)
    return False


@pytest.mark.parametrize(
    "obj, rebuild",
    [(WB1, workbook_from_json), (RED1, reduced_from_json), (ReducedMaterial(), reduced_from_json)],
    ids=["workbook", "reduced", "empty-reduced"],
)
def test_codec_round_trip_is_exact(obj, rebuild):
    data = to_jsonable(obj)
    assert not _has_tuple(data)
    back = rebuild(json.loads(json.dumps(data)))
    assert back == obj
    assert type(back.design if isinstance(obj, ReducedMaterial) else back.loci) is type(
        obj.design if isinstance(obj, ReducedMaterial) else obj.loci
    )


def test_codec_rejects_unknown_fields():
    data = to_jsonable(WB1)
    data["colour"] = "grey"
    with pytest.raises(ValueError, match="colour"):
        workbook_from_json(data)


# --------------------------------------------------------------------------- importing and reading


def test_import_and_read_back(store):
    outcome = store.import_material(WB1, RED1, note="first test series")
    assert outcome == ImportOutcome("new material", "Fly ash", "fly-ash", 1, None, outcome.message)
    assert "version 1" in outcome.message and "fly-ash.xlsx" in outcome.message
    got = store.get("fly ash")
    assert (got.name, got.slug, got.version, got.file_name, got.sha256, got.note) == (
        "Fly ash",
        "fly-ash",
        1,
        "fly-ash.xlsx",
        "a" * 64,
        "first test series",
    )
    assert got.workbook == WB1
    assert got.reduced == RED1
    assert datetime.fromisoformat(got.imported_at).utcoffset().total_seconds() == 0
    assert store.versions("FLY-ASH") == [got]


def test_round_trip_survives_reopening(db):
    with MaterialStore(db, create=True) as s:
        s.import_material(WB1, RED1)
    with MaterialStore(db) as s:
        assert s.get("Fly ash").workbook == WB1
        assert s.get("Fly ash").reduced == RED1


def test_same_file_is_already_imported(store, db):
    store.import_material(WB1, RED1)
    before = dump(db)
    first = store.get("Fly ash")
    again = store.import_material(WB1, RED1)
    assert again.status == "already imported"
    assert (again.version, again.previous_version) == (1, None)
    assert "version 1" in again.message and first.imported_at in again.message
    assert dump(db) == before


def test_same_sha_as_an_older_version_is_detected(store):
    store.import_material(WB1, RED1)
    store.import_material(WB2, RED2)
    renamed = dataclasses.replace(WB1, file_name="copy of fly-ash.xlsx")  # same bytes, other name
    again = store.import_material(renamed, RED1)
    assert (again.status, again.version) == ("already imported", 1)
    assert [v.version for v in store.versions("Fly ash")] == [1, 2]


def test_changed_file_becomes_version_2_and_keeps_version_1(store):
    store.import_material(WB1, RED1)
    v1 = store.get("Fly ash", 1)
    outcome = store.import_material(WB2, RED2)
    assert (outcome.status, outcome.version, outcome.previous_version) == ("new version", 2, 1)
    assert store.get("Fly ash", 1) == v1
    latest = store.get("Fly ash")
    assert (latest.version, latest.workbook, latest.reduced) == (2, WB2, RED2)
    [summary] = store.materials()
    assert (summary.name, summary.slug, summary.latest_version, summary.n_versions, summary.file_name) == (
        "Fly ash",
        "fly-ash",
        2,
        2,
        "fly-ash-rev2.xlsx",
    )
    assert summary.imported_at == latest.imported_at


def test_materials_lists_each_material(store):
    store.import_material(WB1, RED1)
    store.import_material(make_workbook(name="Wheat flour", sha="c" * 64, file_name="flour.xlsx"), RED1)
    assert [(m.slug, m.latest_version, m.n_versions) for m in store.materials()] == [("fly-ash", 1, 1), ("wheat-flour", 1, 1)]


def test_unknown_name_or_version_names_what_exists(store):
    with pytest.raises(MaterialNotFound, match="it is empty"):
        store.get("cement")
    store.import_material(WB1, RED1)
    store.import_material(WB2, RED2)
    with pytest.raises(MaterialNotFound, match=r"no material 'cement'.*fly-ash"):
        store.get("cement")
    with pytest.raises(MaterialNotFound, match=r"no version 7.*versions: 1, 2"):
        store.get("Fly ash", 7)


def test_name_without_letters_is_refused(store):
    with pytest.raises(StoreError, match="no letters or digits"):
        store.import_material(make_workbook(name=" -- "), RED1)


# --------------------------------------------------------------------------- failures midway roll back


def test_crash_midway_leaves_existing_store_as_it_was(store, db, monkeypatch):
    store.import_material(WB1, RED1)
    before_bytes, before_rows = db.read_bytes(), dump(db)
    monkeypatch.setattr(MaterialStore, "_between_writes", _crash)
    with pytest.raises(Crash):
        store.import_material(WB2, RED2)  # a new version of an existing material
    with pytest.raises(Crash):
        store.import_material(make_workbook(name="Cement", sha="d" * 64), RED1)  # a new material: its row must go too
    assert db.read_bytes() == before_bytes
    assert dump(db) == before_rows
    assert [m.slug for m in store.materials()] == ["fly-ash"]


def test_crash_in_first_import_into_a_fresh_file_leaves_no_half_material(db, monkeypatch):
    with MaterialStore(db, create=True) as s:
        fresh_bytes, fresh_rows = db.read_bytes(), dump(db)
        monkeypatch.setattr(s, "_between_writes", lambda: _crash(s))
        with pytest.raises(Crash):
            s.import_material(WB1, RED1)
        assert db.read_bytes() == fresh_bytes
        assert dump(db) == fresh_rows
        assert s.materials() == []
        monkeypatch.undo()
        assert s.import_material(WB1, RED1).version == 1  # the store is still usable
    conn = sqlite3.connect(db)
    try:
        assert conn.execute("SELECT count(*) FROM materials").fetchone() == (1,)
    finally:
        conn.close()


# --------------------------------------------------------------------------- concurrency


def _import_rounds(paths, workbook, reduced, barrier, results):
    """Child process: in each round, import ``workbook`` into ``paths[k]`` at the same moment as the other child.

    Any failure is reported through ``results`` and breaks the barrier, so neither the other
    child nor the test waits for a round that will not come.
    """
    try:
        for path in paths:
            barrier.wait(timeout=60)
            with MaterialStore(path, create=True) as s:
                s._between_writes = lambda: time.sleep(0.05)  # widen the window between reading the latest version and writing the next
                outcome = s.import_material(workbook, reduced)
            results.put((str(path), outcome.status, outcome.version))
    except BaseException as exc:
        barrier.abort()
        results.put(("error", workbook.file_name, repr(exc)))


def test_two_concurrent_importers_lose_neither(tmp_path):
    ctx = multiprocessing.get_context("spawn")
    paths = [tmp_path / f"round{k}" / "materials.db" for k in range(6)]
    for path in paths[::2]:  # half the rounds into an existing store, half racing to create it
        MaterialStore(path, create=True).close()
    barrier, results = ctx.Barrier(2), ctx.Queue()
    workers = [
        ctx.Process(target=_import_rounds, args=(paths, wb, red, barrier, results), daemon=True) for wb, red in ((WB1, RED1), (WB2, RED2))
    ]
    outcomes = []
    try:
        for w in workers:
            w.start()
        while len(outcomes) < 2 * len(paths):
            outcomes.append(results.get(timeout=120))
            assert outcomes[-1][0] != "error", outcomes[-1]
        for w in workers:
            w.join(timeout=60)
            assert w.exitcode == 0
    finally:
        for w in workers:
            if w.is_alive():
                w.terminate()
                w.join()
    for path in paths:
        mine = sorted((status, version) for p, status, version in outcomes if p == str(path))
        assert mine == [("new material", 1), ("new version", 2)], path
        with MaterialStore(path) as s:
            stored = s.versions("Fly ash")
        assert [v.version for v in stored] == [1, 2]
        assert {v.sha256 for v in stored} == {WB1.sha256, WB2.sha256}
        assert {v.sha256: v.workbook for v in stored} == {WB1.sha256: WB1, WB2.sha256: WB2}


# --------------------------------------------------------------------------- files that are not a store


def test_random_bytes_are_not_a_store(tmp_path):
    path = tmp_path / "junk.db"
    path.write_bytes(bytes(range(256)) * 64)
    for create in (False, True):
        with pytest.raises(StoreError, match=r"junk\.db is not a silocheck material store \(file is not a database\)"):
            MaterialStore(path, create=create)


def test_another_apps_database_is_not_a_store_and_is_left_alone(tmp_path):
    path = tmp_path / "other.sqlite"
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE photos (id INTEGER PRIMARY KEY, title TEXT)")
    conn.commit()
    conn.close()
    before = dump(path)
    for create in (False, True):
        with pytest.raises(
            StoreError, match=r"other\.sqlite is not a silocheck material store \(it has no 'meta' table; its tables are photos\)"
        ):
            MaterialStore(path, create=create)
    assert dump(path) == before


def _make_store_then(path, sql: str) -> None:
    MaterialStore(path, create=True).close()
    conn = sqlite3.connect(path)
    conn.execute(sql)
    conn.commit()
    conn.close()


def test_newer_schema_is_refused(tmp_path):
    path = tmp_path / "future.db"
    _make_store_then(path, "UPDATE meta SET value = '2' WHERE key = 'schema_version'")
    with pytest.raises(StoreError, match=r"future\.db was written by a newer silocheck \(schema 2\)"):
        MaterialStore(path)


@pytest.mark.parametrize(
    "sql, match",
    [
        ("DELETE FROM meta", "no valid schema_version"),
        ("UPDATE meta SET value = 'one' WHERE key = 'schema_version'", "no valid schema_version"),
        ("DROP TABLE versions", "no 'versions' table"),
    ],
    ids=["no-version", "bad-version", "no-versions-table"],
)
def test_damaged_schema_is_refused(tmp_path, sql, match):
    path = tmp_path / "damaged.db"
    _make_store_then(path, sql)
    with pytest.raises(StoreError, match=r"damaged\.db is not a silocheck material store .*" + match):
        MaterialStore(path)


# --------------------------------------------------------------------------- missing store and dry runs


def test_missing_store_reads_empty_and_is_not_created(db):
    with MaterialStore(db) as s:
        assert s.materials() == []
        with pytest.raises(MaterialNotFound, match="it is empty"):
            s.versions("Fly ash")
        with pytest.raises(StoreError, match="does not exist"):
            s.import_material(WB1, RED1)
    assert not db.exists()
    assert not db.parent.exists()


def test_create_makes_folders_and_schema(db):
    with MaterialStore(db, create=True) as s:
        assert s.materials() == []
    assert db.is_file()
    assert any("schema_version" in line for line in dump(db))


def test_dry_run_on_missing_store_creates_nothing(db):
    with MaterialStore(db) as s:
        outcome = s.import_material(WB1, RED1, dry_run=True)
    assert (outcome.status, outcome.version) == ("new material", 1)
    assert outcome.message.startswith("Would import")
    assert not db.parent.exists()


def test_dry_run_writes_nothing(store, db):
    store.import_material(WB1, RED1)
    before = db.read_bytes()
    new = store.import_material(WB2, RED2, dry_run=True)
    same = store.import_material(WB1, RED1, dry_run=True)
    assert (new.status, new.version, new.previous_version) == ("new version", 2, 1)
    assert (same.status, same.version) == ("already imported", 1)
    assert db.read_bytes() == before
    assert [v.version for v in store.versions("Fly ash")] == [1]


def test_context_manager_closes_the_connection(db):
    with MaterialStore(db, create=True) as s:
        s.import_material(WB1, RED1)
    assert s._conn is None
    s.close()  # idempotent


# --------------------------------------------------------------------------- default path


def test_default_path_honours_silocheck_db(monkeypatch, tmp_path):
    monkeypatch.setenv("SILOCHECK_DB", str(tmp_path / "lab.db"))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    assert default_store_path() == tmp_path / "lab.db"


def test_default_path_honours_xdg_data_home(monkeypatch, tmp_path):
    monkeypatch.setenv("SILOCHECK_DB", "")  # empty counts as unset
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    assert default_store_path() == tmp_path / "xdg" / "silocheck" / "materials.db"


def test_default_path_falls_back_to_home(monkeypatch, tmp_path):
    monkeypatch.delenv("SILOCHECK_DB", raising=False)
    monkeypatch.delenv("XDG_DATA_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert default_store_path() == tmp_path / ".local" / "share" / "silocheck" / "materials.db"


# --------------------------------------------------------------------------- export


def test_export_is_a_reviewable_document(store):
    store.import_material(WB1, RED1, note="series A")
    doc = export_version(store.get("Fly ash"))
    assert json.loads(json.dumps(doc)) == doc
    assert (doc["format"], doc["name"], doc["version"], doc["note"]) == (EXPORT_FORMAT, "Fly ash", 1, "series A")
    assert doc["provenance"]["file"] == "fly-ash.xlsx" and doc["provenance"]["sha256"] == "a" * 64
    assert doc["properties"]["bulk_density"] == 950.0
    assert doc["raw"]["loci"][0]["points"][0]["ref"] == {"sheet": "Shear", "row": 6, "column": ""}
    assert doc["raw"]["density"][0]["ref"] == {"sheet": "Density", "row": 3, "column": "B"}
    assert doc["reduced"]["loci"][0]["phi_lin"] == 34.0
    assert doc["design"]["internal_friction_angle"] == {"value": 34.0, "basis": "locus L1 (sheet 'Shear', rows 5-8)"}
    assert doc["design"]["bulk_density"] == {"value": 950.0, "basis": ""}
    assert doc["design"]["flow_function"]["value"] == [[9000.0, 1800.0], [15000.0, 2500.0]]
