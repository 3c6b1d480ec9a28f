"""The user store of imported material test data: one SQLite file, versioned and transactional.

Each import of a lab workbook becomes one *version* of a material, kept with the file's name,
its SHA-256, the time of import (ISO 8601, UTC), the workbook as read and what it reduced to.
A version is never overwritten: re-importing the same file is detected by its hash, and a
changed file becomes the next version number.

Schema (``SCHEMA_VERSION`` = 1)::

    meta(key TEXT PRIMARY KEY, value TEXT)                 -- ('schema_version', '1')
    materials(slug TEXT PRIMARY KEY, name TEXT, created_at TEXT)
    versions(slug, version, file_name, sha256, imported_at,
             workbook_json, reduced_json, properties_json, note,
             PRIMARY KEY (slug, version))

``workbook_json`` and ``reduced_json`` hold :func:`to_jsonable` of the model dataclasses;
``properties_json`` holds the workbook's ``Material`` sheet properties (for queries without
decoding the whole workbook). Every import runs in one ``BEGIN IMMEDIATE`` transaction, so two
importers of the same material wait for each other instead of both taking the same number,
and a failure midway leaves the file as it was.

Only the standard library's :mod:`sqlite3` is used. Values inside are SI, as in
:mod:`silocheck.labdata.model`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import sqlite3
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from functools import cache
from pathlib import Path
from typing import Any

from silocheck.errors import MaterialNotFound, SilocheckError
from silocheck.labdata.model import LabWorkbook, ReducedMaterial
from silocheck.materials.api import _slug

SCHEMA_VERSION = 1
EXPORT_FORMAT = "silocheck-material/1"

#: The columns each table must have for a file to count as a material store.
_TABLES: dict[str, tuple[str, ...]] = {
    "meta": ("key", "value"),
    "materials": ("slug", "name", "created_at"),
    "versions": ("slug", "version", "file_name", "sha256", "imported_at", "workbook_json", "reduced_json", "properties_json", "note"),
}

_SCHEMA_SQL = (
    "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE IF NOT EXISTS materials (slug TEXT PRIMARY KEY, name TEXT NOT NULL, created_at TEXT NOT NULL)",
    "CREATE TABLE IF NOT EXISTS versions ("
    " slug TEXT NOT NULL REFERENCES materials(slug),"
    " version INTEGER NOT NULL,"
    " file_name TEXT NOT NULL,"
    " sha256 TEXT NOT NULL,"
    " imported_at TEXT NOT NULL,"
    " workbook_json TEXT NOT NULL,"
    " reduced_json TEXT NOT NULL,"
    " properties_json TEXT NOT NULL,"
    " note TEXT NOT NULL DEFAULT '',"
    " PRIMARY KEY (slug, version))",
)


class StoreError(SilocheckError):
    """The material store file cannot be opened, read or written; the message names the file."""


# --------------------------------------------------------------------------- where the store lives


STORE_VAR = "SILOCHECK_DB"


@contextlib.contextmanager
def using_store(path: str | os.PathLike[str] | None):
    """Within the block, the user store is ``path`` (``SILOCHECK_DB``), as ``--db`` sets it; restored after. None changes nothing."""
    if path is None or str(path) == "":
        yield
        return
    old = os.environ.get(STORE_VAR)
    os.environ[STORE_VAR] = str(path)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(STORE_VAR, None)
        else:
            os.environ[STORE_VAR] = old


def default_store_path(environ: Mapping[str, str] | None = None) -> Path:
    """The user store's file: ``$SILOCHECK_DB``, else ``$XDG_DATA_HOME/silocheck/materials.db``, else ``~/.local/share/silocheck/materials.db``.

    Empty variables count as unset. ``environ`` defaults to :data:`os.environ`.

    >>> default_store_path({"SILOCHECK_DB": "/data/lab.db"}).as_posix()
    '/data/lab.db'
    >>> default_store_path({"XDG_DATA_HOME": "/xdg"}).as_posix()
    '/xdg/silocheck/materials.db'
    """
    env = os.environ if environ is None else environ
    if env.get(STORE_VAR):
        return Path(env[STORE_VAR]).expanduser()
    if env.get("XDG_DATA_HOME"):
        return Path(env["XDG_DATA_HOME"]).expanduser() / "silocheck" / "materials.db"
    return Path.home() / ".local" / "share" / "silocheck" / "materials.db"


# --------------------------------------------------------------------------- codec


def to_jsonable(obj: Any) -> Any:
    """A model dataclass (or any value built of them) as JSON-ready data: dataclasses become dicts, tuples lists.

    >>> from silocheck.labdata.model import CellRef, ShearPoint
    >>> to_jsonable(ShearPoint(sigma=2000.0, tau=1500.0, ref=CellRef("Shear", 12)))
    {'sigma': 2000.0, 'tau': 1500.0, 'ref': {'sheet': 'Shear', 'row': 12, 'column': ''}}
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        obj = dataclasses.asdict(obj)
    return _lists(obj)


def _lists(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _lists(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_lists(v) for v in value]
    return value


def workbook_from_json(data: Mapping[str, Any]) -> LabWorkbook:
    """Rebuild a :class:`LabWorkbook` from :func:`to_jsonable` output (``workbook_from_json(to_jsonable(wb)) == wb``).

    Lists inside the free-form ``properties`` come back as tuples, the model's convention for
    immutable sequences.
    """
    return _build(LabWorkbook, data)


def reduced_from_json(data: Mapping[str, Any]) -> ReducedMaterial:
    """Rebuild a :class:`ReducedMaterial` from :func:`to_jsonable` output (``reduced_from_json(to_jsonable(r)) == r``).

    Lists inside the free-form ``design`` values (the flow function pairs) come back as
    tuples, the model's convention for immutable sequences.
    """
    return _build(ReducedMaterial, data)


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _build(tp: Any, value: Any) -> Any:
    """Rebuild a value of type ``tp`` from its JSON form, following the dataclass type hints."""
    if value is None:
        return None
    if tp is Any:
        return _frozen(value)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, Mapping):
            raise ValueError(f"{tp.__name__} is stored as {type(value).__name__}, expected an object")
        hints = _hints(tp)
        names = {f.name for f in dataclasses.fields(tp)}
        unknown = sorted(set(value) - names)
        if unknown:
            raise ValueError(f"{tp.__name__} has no field {', '.join(map(repr, unknown))}")
        return tp(**{k: _build(hints[k], v) for k, v in value.items()})
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        options = [a for a in args if a is not type(None)]
        return _build(options[0], value) if len(options) == 1 else _frozen(value)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_build(args[0], v) for v in value)
        if len(args) != len(value):
            raise ValueError(f"expected {len(args)} items, found {len(value)}")
        return tuple(_build(a, v) for a, v in zip(args, value))
    if origin is dict:
        value_type = args[1] if args else Any
        return {k: _build(value_type, v) for k, v in value.items()}
    return value


def _frozen(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _frozen(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return tuple(_frozen(v) for v in value)
    return value


def _dumps(value: Any) -> str:
    return json.dumps(to_jsonable(value), ensure_ascii=False, sort_keys=False)


# --------------------------------------------------------------------------- records


@dataclass(frozen=True)
class ImportOutcome:
    """What an import did (or, with ``dry_run``, would do).

    ``status`` is "new material" (version 1), "new version" (``previous_version`` is the
    latest version before it) or "already imported" (``version`` is the version holding the
    same file, ``previous_version`` is None, nothing was written). ``message`` is one
    sentence for the CLI.
    """

    status: str
    name: str
    slug: str
    version: int
    previous_version: int | None
    message: str


@dataclass(frozen=True)
class StoredSummary:
    """One material in the store: its latest version, how many versions, and when and from which file the latest came."""

    name: str
    slug: str
    latest_version: int
    n_versions: int
    imported_at: str  #: of the latest version, ISO 8601 UTC
    file_name: str  #: of the latest version


@dataclass(frozen=True)
class StoredVersion:
    """One imported version of a material, with the workbook as read and what it reduced to (SI)."""

    name: str
    slug: str
    version: int
    file_name: str
    sha256: str
    imported_at: str  #: ISO 8601 UTC, e.g. "2026-12-18T11:40:00Z"
    workbook: LabWorkbook | None  #: None when read with ``get(..., with_workbook=False)``
    reduced: ReducedMaterial
    note: str = ""


# --------------------------------------------------------------------------- the store


class MaterialStore:
    """The user store at ``path`` (see :func:`default_store_path`).

    ``create=False`` never creates anything: a missing file reads as an empty store and an
    import raises :class:`StoreError`. ``create=True`` makes the parent folders, the file and
    the schema when the store is opened. A file that is not a silocheck store raises
    :class:`StoreError` at once. ``timeout`` [s] is how long a writer waits for another one.

    Use it as a context manager (or call :meth:`close`) to close the connection::

        with MaterialStore(default_store_path(), create=True) as store:
            outcome = store.import_material(workbook, reduced)
    """

    def __init__(self, path: str | os.PathLike[str], *, create: bool = False, timeout: float = 30.0) -> None:
        self.path = Path(path).expanduser()
        self.create = create
        self.timeout = timeout
        self._conn: sqlite3.Connection | None = None
        self._connection()

    # -- lifetime

    def close(self) -> None:
        """Close the connection (idempotent)."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> MaterialStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"MaterialStore({str(self.path)!r})"

    # -- opening and checking the file

    def _connection(self) -> sqlite3.Connection | None:
        """The open connection, or None while the file does not exist (or holds no tables) and create is False."""
        if self._conn is not None:
            return self._conn
        if not self.path.exists():
            if not self.create:
                return None
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise StoreError(f"cannot create the folder of the material store {self.path} ({exc.strerror or exc})") from exc
        mode = "rwc" if self.create else "rw"
        try:
            conn = sqlite3.connect(f"{self.path.resolve().as_uri()}?mode={mode}", uri=True, timeout=self.timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise StoreError(f"cannot open the material store {self.path} ({exc})") from exc
        try:
            conn.execute(f"PRAGMA busy_timeout = {int(self.timeout * 1000)}")
            if not self._check_schema(conn):
                conn.close()
                return None
        except sqlite3.DatabaseError as exc:
            conn.close()
            raise StoreError(f"{self.path} is not a silocheck material store ({exc})") from exc
        except BaseException:
            conn.close()
            raise
        self._conn = conn
        return conn

    def _check_schema(self, conn: sqlite3.Connection) -> bool:
        """True when ``conn`` holds our schema; False for a blank database with create False; creates it with create True."""
        tables = self._tables(conn)
        if not tables:
            if not self.create:
                return False
            conn.execute("BEGIN IMMEDIATE")
            try:
                if not self._tables(conn):  # another process may have made it meanwhile
                    for sql in _SCHEMA_SQL:
                        conn.execute(sql)
                    conn.execute("INSERT INTO meta (key, value) VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))
                conn.execute("COMMIT")
            except BaseException:
                conn.execute("ROLLBACK")
                raise
            tables = self._tables(conn)
        if "meta" not in tables:
            raise StoreError(
                f"{self.path} is not a silocheck material store (it has no 'meta' table; its tables are {', '.join(sorted(tables))})"
            )
        row = conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        try:
            schema = int(row[0]) if row is not None else None
        except (TypeError, ValueError):
            schema = None
        if schema is None or schema < 1:
            raise StoreError(f"{self.path} is not a silocheck material store (its meta table has no valid schema_version)")
        if schema > SCHEMA_VERSION:
            raise StoreError(
                f"{self.path} was written by a newer silocheck (schema {schema}); this silocheck reads schema {SCHEMA_VERSION}, so upgrade it to use this store"
            )
        for table, columns in _TABLES.items():
            if table not in tables:
                raise StoreError(f"{self.path} is not a silocheck material store (it has no {table!r} table)")
            missing = [c for c in columns if c not in tables[table]]
            if missing:
                raise StoreError(f"{self.path} is not a silocheck material store (table {table!r} lacks {', '.join(missing)})")
        return True

    @staticmethod
    def _tables(conn: sqlite3.Connection) -> dict[str, set[str]]:
        names = [r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")]
        return {n: {r[1] for r in conn.execute("SELECT * FROM pragma_table_info(?)", (n,))} for n in names}

    # -- test seam and clock

    def _between_writes(self) -> None:
        """Called inside the import transaction between the material row and the version row (tests make it raise)."""

    def _now(self) -> str:
        """The time of an import, ISO 8601 UTC to the second."""
        return datetime.now(UTC).isoformat(timespec="seconds").replace("+00:00", "Z")

    # -- importing

    def import_material(self, workbook: LabWorkbook, reduced: ReducedMaterial, *, note: str = "", dry_run: bool = False) -> ImportOutcome:
        """Store ``workbook`` and ``reduced`` as a version of the material named ``workbook.name``.

        The same file (same SHA-256 as any existing version) is "already imported" and writes
        nothing; a changed file becomes the next version; a new name becomes version 1. With
        ``dry_run`` the outcome is computed and nothing is written or created. ``sha256`` is
        the workbook's own, or the hash of its stored JSON when the reader gave none.
        """
        name = workbook.name.strip()
        slug = _slug(name)
        if not slug:
            raise StoreError(f"cannot store material {workbook.name!r} in {self.path} (its name has no letters or digits)")
        if "@" in name or "/" in name:
            raise StoreError(
                f"cannot store material {name!r}: a material name may not contain '@' or '/', which scenes use for versions "
                "('coal@2') and libraries ('lab/coal'); rename it on the Material sheet"
            )
        try:
            workbook_json = _dumps(workbook)
            reduced_json = _dumps(reduced)
            properties_json = _dumps(workbook.properties)
        except (TypeError, ValueError) as exc:
            raise StoreError(f"cannot store material {name!r} in {self.path} ({exc})") from exc
        sha256 = workbook.sha256 or hashlib.sha256(workbook_json.encode()).hexdigest()
        file_name = workbook.file_name

        if dry_run:
            try:
                conn = self._connection()
                return self._decide(conn, name, slug, sha256, file_name, dry_run=True)
            except sqlite3.Error as exc:
                raise StoreError(f"cannot read the material store {self.path} ({exc})") from exc

        conn = self._connection()
        if conn is None:
            raise StoreError(f"the material store {self.path} does not exist (open it with create=True to make it)")
        try:
            conn.execute("BEGIN IMMEDIATE")
            try:
                outcome = self._decide(conn, name, slug, sha256, file_name, dry_run=False)
                if outcome.status != "already imported":
                    now = self._now()
                    if conn.execute("SELECT 1 FROM materials WHERE slug = ?", (slug,)).fetchone() is None:
                        conn.execute("INSERT INTO materials (slug, name, created_at) VALUES (?, ?, ?)", (slug, name, now))
                    self._between_writes()
                    conn.execute(
                        "INSERT INTO versions (slug, version, file_name, sha256, imported_at, workbook_json, reduced_json, properties_json, note)"
                        " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        (slug, outcome.version, file_name, sha256, now, workbook_json, reduced_json, properties_json, note),
                    )
                conn.execute("COMMIT")
            except BaseException:
                if conn.in_transaction:
                    conn.execute("ROLLBACK")
                raise
        except sqlite3.Error as exc:
            raise StoreError(f"cannot import material {name!r} into {self.path} ({exc}); nothing was written") from exc
        return outcome

    def _decide(
        self, conn: sqlite3.Connection | None, name: str, slug: str, sha256: str, file_name: str, *, dry_run: bool
    ) -> ImportOutcome:
        rows = (
            []
            if conn is None
            else conn.execute("SELECT version, sha256, imported_at FROM versions WHERE slug = ? ORDER BY version", (slug,)).fetchall()
        )
        held = None if conn is None else conn.execute("SELECT name FROM materials WHERE slug = ?", (slug,)).fetchone()
        if held is not None and held[0] != name:
            raise StoreError(
                f"the workbook names the material {name!r}, but the store {self.path} holds {held[0]!r} under the same key {slug!r}: "
                f"use exactly {held[0]!r} on the Material sheet to add a version of it, or a distinct name for another material"
            )
        shown = f"{name!r}" + (f" from {file_name}" if file_name else "")
        for version, sha, imported_at in rows:
            if sha == sha256:
                return ImportOutcome(
                    "already imported",
                    name,
                    slug,
                    version,
                    None,
                    f"{shown} is already imported as version {version} (imported {imported_at}); nothing changed",
                )
        verb = "Would import" if dry_run else "Imported"
        if not rows:
            return ImportOutcome("new material", name, slug, 1, None, f"{verb} {shown} as a new material (version 1)")
        latest = rows[-1][0]
        return ImportOutcome(
            "new version", name, slug, latest + 1, latest, f"{verb} {shown} as version {latest + 1}; version {latest} and earlier are kept"
        )

    # -- reading

    def _read(self, sql: str, params: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
        conn = self._connection()
        if conn is None:
            return []
        try:
            return conn.execute(sql, params).fetchall()
        except sqlite3.Error as exc:
            raise StoreError(f"cannot read the material store {self.path} ({exc})") from exc

    def materials(self) -> list[StoredSummary]:
        """Every material in the store, by slug, with its latest version (empty for a missing store)."""
        rows = self._read(
            "SELECT m.name, m.slug, v.version, c.n, v.imported_at, v.file_name FROM materials m"
            " JOIN (SELECT slug, max(version) AS latest, count(*) AS n FROM versions GROUP BY slug) c ON c.slug = m.slug"
            " JOIN versions v ON v.slug = m.slug AND v.version = c.latest ORDER BY m.slug"
        )
        return [StoredSummary(*row) for row in rows]

    def versions(self, name: str) -> list[StoredVersion]:
        """Every version of the material ``name`` (matched by slug), oldest first; :class:`MaterialNotFound` if there is none."""
        slug = self._resolve(name)
        rows = self._read(
            "SELECT m.name, v.slug, v.version, v.file_name, v.sha256, v.imported_at, v.workbook_json, v.reduced_json, v.note"
            " FROM versions v JOIN materials m ON m.slug = v.slug WHERE v.slug = ? ORDER BY v.version",
            (slug,),
        )
        return [self._version(row) for row in rows]

    def get(self, name: str, version: int | None = None, *, with_workbook: bool = True) -> StoredVersion:
        """One version of the material ``name`` (the latest when ``version`` is None); :class:`MaterialNotFound` names what exists.

        Only that version is read. ``with_workbook=False`` leaves the raw rows undecoded
        (``workbook`` is None): what a material lookup needs, at a fraction of the cost.
        """
        slug = self._resolve(name)
        numbers = [r[0] for r in self._read("SELECT version FROM versions WHERE slug = ? ORDER BY version", (slug,))]
        wanted = numbers[-1] if version is None else version
        if wanted not in numbers:
            shown = self._read("SELECT name FROM materials WHERE slug = ?", (slug,))[0][0]
            raise MaterialNotFound(
                f"material {shown!r} has no version {version} in the user store {self.path} (versions: {', '.join(str(n) for n in numbers)})"
            )
        (row,) = self._read(
            "SELECT m.name, v.slug, v.version, v.file_name, v.sha256, v.imported_at, "
            + ("v.workbook_json" if with_workbook else "NULL")
            + ", v.reduced_json, v.note FROM versions v JOIN materials m ON m.slug = v.slug WHERE v.slug = ? AND v.version = ?",
            (slug, wanted),
        )
        return self._version(row)

    def _resolve(self, name: str) -> str:
        slug = _slug(name)
        names = [
            r[0]
            for r in self._read(
                "SELECT m.slug FROM materials m WHERE EXISTS (SELECT 1 FROM versions v WHERE v.slug = m.slug) ORDER BY m.slug"
            )
        ]
        if slug and slug in names:
            return slug
        held = f"it holds {', '.join(names)}" if names else "it is empty"
        raise MaterialNotFound(f"no material {name!r} in the user store {self.path} ({held})")

    def _version(self, row: tuple[Any, ...]) -> StoredVersion:
        name, slug, version, file_name, sha256, imported_at, workbook_json, reduced_json, note = row
        try:
            workbook = None if workbook_json is None else workbook_from_json(json.loads(workbook_json))
            reduced = reduced_from_json(json.loads(reduced_json))
        except (ValueError, TypeError, KeyError) as exc:
            raise StoreError(f"version {version} of {name!r} in {self.path} cannot be read ({exc})") from exc
        return StoredVersion(name, slug, version, file_name, sha256, imported_at, workbook, reduced, note)


# --------------------------------------------------------------------------- export


def export_version(v: StoredVersion) -> dict[str, Any]:
    """A reviewable, JSON-ready document of one stored version (format "silocheck-material/1", SI units).

    It holds the provenance (file, SHA-256, import time), the workbook's properties, the raw
    rows with their sheet and row, the reduced results, and each design value with its basis.
    """
    wb = to_jsonable(v.workbook)
    reduced = to_jsonable(v.reduced)
    design = reduced.pop("design")
    basis = reduced.pop("design_basis")
    return {
        "format": EXPORT_FORMAT,
        "name": v.name,
        "slug": v.slug,
        "version": v.version,
        "units": "SI: stresses Pa, densities kg/m^3, lengths m, angles deg, storage times h",
        "provenance": {"file": v.file_name, "sha256": v.sha256, "imported_at": v.imported_at},
        "note": v.note,
        "properties": wb["properties"],
        "raw": {key: wb[key] for key in ("loci", "walls", "density", "flow_function")},
        "reduced": reduced,
        "design": {key: {"value": value, "basis": basis.get(key, "")} for key, value in design.items()},
    }
