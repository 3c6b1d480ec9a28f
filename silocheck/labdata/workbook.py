"""Read a lab workbook of shear-tester results into :class:`~silocheck.labdata.model.LabWorkbook`, and write its template.

The layout, the units and the rules are documented in ``docs/excel-format.md``. In short:

- ``Material``: key/value rows (A key, B value, C unit when the key has no ``[unit]``).
- ``Yield loci``: one row per shear point; rows with the same ``test`` form one locus.
- ``Wall friction``, ``Density``, ``Flow function``: one row per point.

Headers carry their unit in brackets or parentheses; values are converted to SI once, here
(stresses Pa, densities kg/m^3, lengths m, angles deg, storage times h). Every problem is a
:class:`WorkbookError` whose message is one sentence naming the sheet, the cell and what was
expected. The tables that drive the reader (:data:`UNITS`, :data:`UNIT_SPELLINGS`,
:data:`SHEETS`, :data:`MATERIAL_KEYS`) are the reference for what is accepted.
"""

from __future__ import annotations

import datetime as dt
import difflib
import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from silocheck.errors import SilocheckError
from silocheck.labdata.model import (
    CellRef,
    DensityPoint,
    FlowFunctionRow,
    LabWorkbook,
    ShearPoint,
    WallTest,
    YieldLocusTest,
)
from silocheck.units import G_STANDARD


class WorkbookError(SilocheckError):
    """A lab workbook cannot be read: the message names the sheet, the cell and what was expected."""


# --------------------------------------------------------------------------------------------
# Units: factor from the unit to the SI unit used inside (stress Pa, density kg/m^3, length m,
# time h, angle deg, percent %). A weight density (kN/m3, N/m3) is divided by g.
# --------------------------------------------------------------------------------------------

#: Accepted units per kind of quantity, with the factor to the internal unit.
UNITS: dict[str, dict[str, float]] = {
    "stress": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6},
    "density": {"kg/m3": 1.0, "t/m3": 1e3, "g/cm3": 1e3, "kN/m3": 1e3 / G_STANDARD, "N/m3": 1.0 / G_STANDARD},
    "length": {"m": 1.0, "mm": 1e-3, "µm": 1e-6},
    "time": {"h": 1.0, "min": 1.0 / 60.0, "d": 24.0, "s": 1.0 / 3600.0},
    "angle": {"deg": 1.0},
    "percent": {"%": 1.0},
}

#: Other spellings of the units in :data:`UNITS` (matched after lowering the case).
UNIT_SPELLINGS: dict[str, str] = {
    "kg/m^3": "kg/m3",
    "kg/m³": "kg/m3",
    "t/m^3": "t/m3",
    "t/m³": "t/m3",
    "g/cm^3": "g/cm3",
    "g/cm³": "g/cm3",
    "kn/m^3": "kN/m3",
    "kn/m³": "kN/m3",
    "n/m^3": "N/m3",
    "n/m³": "N/m3",
    "n/m2": "Pa",
    "n/m^2": "Pa",
    "kn/m2": "kPa",
    "kn/m^2": "kPa",
    "um": "µm",
    "μm": "µm",  # Greek mu
    "micron": "µm",
    "hr": "h",
    "hrs": "h",
    "hour": "h",
    "hours": "h",
    "day": "d",
    "days": "d",
    "sec": "s",
    "minutes": "min",
    "°": "deg",
    "degree": "deg",
    "degrees": "deg",
    "percent": "%",
}

#: What a message says a kind of quantity is.
_NOUN = {
    "stress": "a stress",
    "density": "a density",
    "length": "a length",
    "time": "a time",
    "angle": "an angle",
    "percent": "a percentage",
}


def _canonical_unit(text: str, kind: str) -> str | None:
    """The key of ``UNITS[kind]`` that ``text`` spells, or None."""
    units = UNITS[kind]
    t = text.strip()
    if t in units:
        return t
    low = t.lower()
    for unit in units:
        if unit.lower() == low:
            return unit
    alias = UNIT_SPELLINGS.get(low) or UNIT_SPELLINGS.get(t)
    return alias if alias in units else None


# --------------------------------------------------------------------------------------------
# Sheets and columns
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Column:
    """One column a sheet may hold: its key, the header the template writes, its kind and its synonyms.

    ``kind`` is a key of :data:`UNITS`, or ``"text"``. ``minimum`` is the smallest valid value
    (in the internal unit), ``strict`` makes it exclusive and ``maximum`` bounds it above.
    """

    key: str
    header: str
    kind: str
    required: bool = True
    synonyms: tuple[str, ...] = ()
    minimum: float | None = None
    strict: bool = False
    maximum: float | None = None
    template_unit: str = ""


_SIGMA_1 = (
    "major principal stress",
    "major consolidation stress",
    "consolidation stress",
    "sigma 1",
    "sigma1",
    "σ1",
    "σ_1",
    "sigma_1",
    "s1",
)
_RHO = ("bulk density", "density", "rho b", "rho_b", "ρb", "ρ_b", "rho", "ρ")
_TIME = ("storage time", "time", "consolidation time", "time at rest", "t")

#: The data sheets: sheet name -> its columns (the header text of each is matched, after
#: normalising, against its key, its header and its synonyms).
SHEETS: dict[str, tuple[Column, ...]] = {
    "Yield loci": (
        Column("test", "test", "text", synonyms=("test id", "test no", "test name", "locus", "yield locus", "consolidation level")),
        Column(
            "preshear_sigma",
            "preshear normal stress",
            "stress",
            synonyms=(
                "preshear sigma",
                "sigma e",
                "sigma_e",
                "σe",
                "σ_e",
                "sigma pre",
                "preshear normal load stress",
                "preshear load",
                "consolidation stress",
                "consolidation normal stress",
            ),
            minimum=0.0,
            strict=True,
            template_unit="kPa",
        ),
        Column(
            "preshear_tau",
            "preshear shear stress",
            "stress",
            synonyms=("preshear tau", "preshear τ", "tau e", "tau_e", "τe", "τ_e", "tau pre", "steady state shear stress"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column(
            "sigma",
            "normal stress",
            "stress",
            synonyms=("sigma", "σ", "normal load stress", "shear normal stress", "sigma n", "σn"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column(
            "tau",
            "shear stress",
            "stress",
            synonyms=("tau", "τ", "shear point", "tau sh", "shear stress at failure"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column("storage_time", "storage time", "time", required=False, synonyms=_TIME, minimum=0.0, template_unit="h"),
    ),
    "Wall friction": (
        Column("wall", "wall", "text", synonyms=("wall material", "wall surface", "surface", "wall name")),
        Column(
            "sigma",
            "normal stress",
            "stress",
            synonyms=("wall normal stress", "sigma", "σ", "sigma w", "sigma_w", "σw", "σ_w", "normal load stress"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column(
            "tau",
            "shear stress",
            "stress",
            synonyms=("wall shear stress", "tau", "τ", "tau w", "tau_w", "τw", "τ_w"),
            minimum=0.0,
            template_unit="kPa",
        ),
    ),
    "Density": (
        Column(
            "sigma_1",
            "major principal stress",
            "stress",
            synonyms=_SIGMA_1 + ("sigma", "σ", "normal stress"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column("bulk_density", "bulk density", "density", synonyms=_RHO, minimum=0.0, strict=True, template_unit="kg/m3"),
    ),
    "Flow function": (
        Column("sigma_1", "major principal stress", "stress", synonyms=_SIGMA_1, minimum=0.0, strict=True, template_unit="kPa"),
        Column(
            "f_c",
            "unconfined yield strength",
            "stress",
            synonyms=("fc", "f_c", "f c", "σc", "σ_c", "sigma c", "sigma_c", "unconfined yield stress", "unconfined strength"),
            minimum=0.0,
            template_unit="kPa",
        ),
        Column("bulk_density", "bulk density", "density", required=False, synonyms=_RHO, minimum=0.0, strict=True, template_unit="kg/m3"),
        Column(
            "delta",
            "effective angle of internal friction",
            "angle",
            required=False,
            synonyms=("delta", "δ", "phi e", "phi_e", "φe", "φ_e", "effective friction angle", "effective angle of friction"),
            minimum=0.0,
            strict=True,
            maximum=90.0,
            template_unit="deg",
        ),
        Column(
            "phi_lin",
            "angle of internal friction",
            "angle",
            required=False,
            synonyms=(
                "phi lin",
                "phi_lin",
                "φlin",
                "φ_lin",
                "phi",
                "φ",
                "internal friction angle",
                "linearized angle of internal friction",
            ),
            minimum=0.0,
            strict=True,
            maximum=90.0,
            template_unit="deg",
        ),
        Column("storage_time", "storage time", "time", required=False, synonyms=_TIME, minimum=0.0, template_unit="h"),
    ),
}

#: The ``Material`` sheet's keys: canonical key -> (kind, synonyms, template unit). Any other
#: key is kept as text under the key as written.
MATERIAL_KEYS: dict[str, tuple[str, tuple[str, ...], str]] = {
    "name": ("text", ("name", "material", "material name", "bulk solid"), ""),
    "bulk_density": ("density", _RHO, "kg/m3"),
    "source": ("text", ("source", "reference", "supplier"), ""),
    "lab": ("text", ("lab", "laboratory", "tested by"), ""),
    "test_date": ("date", ("test date", "date", "date of test", "tested on"), ""),
    "particle_size": ("length", ("particle size", "median particle size", "particle diameter", "d50", "d_50", "x50"), "mm"),
    "moisture": ("percent", ("moisture", "moisture content", "water content"), "%"),
}
_MATERIAL_RANGES = {"bulk_density": (0.0, True, None), "particle_size": (0.0, True, None), "moisture": (0.0, False, 100.0)}

REQUIRED_SHEETS = ("Material",)
#: At least one of these must be present and hold data.
DATA_SHEETS = ("Yield loci", "Flow function")


def _norm(text: str) -> str:
    """Compare header texts without case, spaces, underscores or hyphens: ``'Sigma_1 '`` -> ``'sigma1'``."""
    return re.sub(r"[\s_\-]+", "", str(text)).lower()


_HEADER = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$", re.S)


def split_header(text: str) -> tuple[str, str | None]:
    """Split a header into its label and its unit (None when it has no bracketed unit).

    >>> split_header("Normal stress (kPa)")
    ('Normal stress', 'kPa')
    >>> split_header(" test ")
    ('test', None)
    """
    t = " ".join(str(text).split())
    m = _HEADER.match(t)
    if m:
        return m.group(1).strip(), m.group(2).strip()
    return t, None


def _lookup(columns: tuple[Column, ...]) -> dict[str, Column]:
    table: dict[str, Column] = {}
    for col in columns:
        for name in (col.key, col.header, *col.synonyms):
            table.setdefault(_norm(name), col)
    return table


_LOOKUPS = {sheet: _lookup(cols) for sheet, cols in SHEETS.items()}
_MATERIAL_LOOKUP = {_norm(s): key for key, (_, syns, _) in MATERIAL_KEYS.items() for s in (key, *syns)}


# --------------------------------------------------------------------------------------------
# Cells
# --------------------------------------------------------------------------------------------

_TEXT_NUMBER = re.compile(r"^[-+]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][-+]?\d+)?$")
#: Most data rows a sheet may hold (a shear tester's export has a few hundred).
MAX_ROWS = 20_000
#: Text such as '1,250': a decimal comma or a thousands separator; refused as ambiguous.
_THOUSANDS = re.compile(r"^[+-]?\d{1,3},\d{3}$")
_EXCEL_ERRORS = ("#DIV/0!", "#N/A", "#NAME?", "#NULL!", "#NUM!", "#REF!", "#VALUE!", "#SPILL!", "#CALC!")


class _Sheet:
    """A worksheet read twice: with cached values, and with formulas (to tell a formula from an empty cell)."""

    def __init__(self, values_ws: Any, formulas_ws: Any, path: Path | None = None) -> None:
        self.ws = values_ws
        self.fws = formulas_ws
        self.title: str = values_ws.title
        self.path = path
        self._blank: set[str] | None = None

    def blank_formulas(self) -> set[str]:
        """Cells (``'A8'``) of formulas whose saved value is empty text, e.g. ``=IF(B5="","",B5)``: empty cells, not missing values.

        openpyxl reads both a missing and an empty saved value as None, so the sheet's XML is
        read for its ``<v>`` elements, once, and only when a formula cell is empty.
        """
        if self._blank is None:
            self._blank = _blank_formula_cells(self.path, self.title) if self.path is not None else set()
        return self._blank

    def ref(self, row: int, column: int | str = "") -> CellRef:
        from openpyxl.utils import get_column_letter

        letter = get_column_letter(column) if isinstance(column, int) else column
        return CellRef(self.title, row, letter)

    def value(self, row: int, column: int) -> Any:
        """The cell's value; None for an empty cell; a formula with no cached value is an error."""
        v = self.ws.cell(row=row, column=column).value
        if isinstance(v, str) and not v.strip():
            v = None
        if v is None and self.fws is not None:
            f = self.fws.cell(row=row, column=column)
            if (
                f.data_type == "f"
                or (isinstance(f.value, str) and f.value.startswith("="))
                or type(f.value).__name__ in ("ArrayFormula", "DataTableFormula")
            ) and f.coordinate not in self.blank_formulas():
                raise WorkbookError(
                    f"{self.ref(row, column)} holds a formula with no saved value: open and save the workbook in Excel/LibreOffice so the values are stored"
                )
        return v


def _number(sheet: _Sheet, row: int, column: int, raw: Any, unit: str) -> float:
    """A cell's number, in the header's unit (text with a decimal comma is accepted)."""
    ref = sheet.ref(row, column)
    if isinstance(raw, bool):
        raise WorkbookError(f"{ref} holds {str(raw).upper()}: expected a number in {unit}")
    if isinstance(raw, (int, float)):
        value = float(raw)
    elif isinstance(raw, (dt.datetime, dt.date, dt.time)):
        raise WorkbookError(f"{ref} holds a date or time ({raw}): expected a number in {unit}")
    elif isinstance(raw, str) and raw.strip() in _EXCEL_ERRORS:
        raise WorkbookError(f"{ref} holds the error value {raw.strip()}: expected a number in {unit}")
    elif isinstance(raw, str) and _THOUSANDS.match(raw.strip()):
        raise WorkbookError(
            f"{ref} holds the text {raw.strip()!r}, which could be {raw.strip().replace(',', '.')} (decimal comma) or "
            f"{raw.strip().replace(',', '')} (thousands separator): expected a number in {unit}, entered as a number"
        )
    elif isinstance(raw, str) and _TEXT_NUMBER.match(raw.strip()):
        value = float(raw.strip().replace(",", "."))
    else:
        raise WorkbookError(f"{ref} holds the text {str(raw)!r}: expected a number in {unit}")
    if not math.isfinite(value):
        raise WorkbookError(f"{ref} holds {raw!r}: expected a finite number in {unit}")
    return value


def _check_range(
    ref: CellRef, what: str, value: float, unit: str, factor: float, minimum: float | None, strict: bool, maximum: float | None
) -> None:
    """Refuse a value outside [minimum, maximum] (given in the internal unit), naming the cell and the range."""
    shown = f"{value:g} {unit}"
    if minimum is not None and (value * factor < minimum or (strict and value * factor <= minimum)):
        lower = f"> {minimum / factor:g}" if strict else f">= {minimum / factor:g}"
        upper = f" and <= {maximum / factor:g}" if maximum is not None else ""
        raise WorkbookError(f"{ref}: {what} = {shown} is out of range: expected a value {lower}{upper} {unit}")
    if maximum is not None and value * factor > maximum:
        raise WorkbookError(f"{ref}: {what} = {shown} is out of range: expected a value <= {maximum / factor:g} {unit}")


def _text_cell(ref: CellRef, raw: Any, what: str) -> str:
    """A text cell (a name), refusing Excel's error values such as #N/A."""
    text = _text(raw)
    if text in _EXCEL_ERRORS:
        raise WorkbookError(f"{ref} holds the error value {text}: expected a text for '{what}'")
    return text


def _text(raw: Any) -> str:
    """A cell as text: an integral number without its '.0'."""
    if isinstance(raw, float) and raw.is_integer():
        return str(int(raw))
    if isinstance(raw, dt.datetime):
        return raw.date().isoformat() if raw.time() == dt.time() else raw.isoformat()
    if isinstance(raw, dt.date):
        return raw.isoformat()
    return " ".join(str(raw).split())


# --------------------------------------------------------------------------------------------
# Headers and rows of a data sheet
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Bound:
    """A column found in a sheet: its spec, its 1-based column index, its unit and the factor to SI."""

    col: Column
    index: int
    unit: str = ""
    factor: float = 1.0


def _header_row(sheet: _Sheet) -> int | None:
    """The first row with any value: the header row (None for an empty sheet)."""
    for row in range(1, (sheet.ws.max_row or 0) + 1):
        for column in range(1, (sheet.ws.max_column or 0) + 1):
            if sheet.value(row, column) is not None:
                return row
    return None


def _bind_headers(sheet: _Sheet, spec: str) -> tuple[int, dict[str, _Bound]]:
    """Match the header row of ``sheet`` against the columns of ``SHEETS[spec]``."""
    columns = SHEETS[spec]
    expected = ", ".join(f"'{c.header}'" + ("" if c.required else " (optional)") for c in columns)
    header = _header_row(sheet)
    if header is None:
        raise WorkbookError(f"sheet {sheet.title!r} is empty: expected a header row with the columns {expected}")
    for merged in sheet.ws.merged_cells.ranges:
        if merged.min_row <= header <= merged.max_row:
            raise WorkbookError(
                f"sheet {sheet.title!r}: the header cells {merged.coord} are merged: expected one header per column (unmerge them)"
            )
    lookup = _LOOKUPS[spec]
    bound: dict[str, _Bound] = {}
    found: list[str] = []
    unknown: list[tuple[int, str, str]] = []
    for index in range(1, (sheet.ws.max_column or 0) + 1):
        raw = sheet.value(header, index)
        if raw is None:
            continue
        text = _text(raw)
        found.append(f"'{text}'")
        label, unit = split_header(text)
        col = lookup.get(_norm(label)) or lookup.get(_norm(text))
        if col is None:
            if unit:  # a header with a unit is data: a misspelt 'storage time [h]' must not be dropped silently
                unknown.append((index, text, label))
            continue  # a column silocheck does not read (notes, operator, ...)
        ref = sheet.ref(header, index)
        if col.key in bound:
            first = sheet.ref(header, bound[col.key].index)
            raise WorkbookError(
                f"{ref}: header {text!r} names the column '{col.header}' a second time (first in cell {first.column}{first.row}): expected it once"
            )
        if col.kind == "text":
            bound[col.key] = _Bound(col, index)
            continue
        units = ", ".join(UNITS[col.kind])
        if unit is None or not unit:
            raise WorkbookError(
                f"{ref}: header {text!r} has no unit: expected the unit in brackets, e.g. '{label} [{col.template_unit}]' (accepted units: {units})"
            )
        canonical = _canonical_unit(unit, col.kind)
        if canonical is None:
            raise WorkbookError(
                f"{ref}: header {text!r} has the unit {unit!r}, which is not known for {_NOUN[col.kind]}: expected one of {units}"
            )
        bound[col.key] = _Bound(col, index, canonical, UNITS[col.kind][canonical])
    missing = [c.header for c in columns if c.required and c.key not in bound]
    if missing:
        raise WorkbookError(
            f"sheet {sheet.title!r}, row {header}: the column{'s' if len(missing) > 1 else ''} {', '.join(repr(m) for m in missing)} "
            f"{'are' if len(missing) > 1 else 'is'} missing: found {', '.join(found) or 'no headers'}, expected {expected}"
        )
    for index, text, label in unknown:
        close = difflib.get_close_matches(_norm(label), list(lookup), n=1, cutoff=0.5)
        hint = f"; did you mean '{lookup[close[0]].header}'?" if close else ""
        raise WorkbookError(
            f"{sheet.ref(header, index)}: header {text!r} is not a column of sheet {sheet.title!r}{hint} "
            f"(expected {expected}; a column of notes has no unit and is not read)"
        )
    return header, bound


def _rows(sheet: _Sheet, spec: str) -> list[tuple[int, dict[str, Any], dict[str, _Bound]]]:
    """The data rows of a sheet: (row number, key -> value in SI or text, bound columns).

    Rows whose read columns are all empty are skipped; a row with some required cell empty is
    an error naming the first empty cell. Optional cells left empty are absent from the dict.
    Columns marked per-test (the preshear values of ``Yield loci``) may be empty and are checked
    by the caller.
    """
    header, bound = _bind_headers(sheet, spec)
    if (sheet.ws.max_row or 0) - header > MAX_ROWS:
        raise WorkbookError(
            f"sheet {sheet.title!r} has {(sheet.ws.max_row or 0) - header} rows below its header: expected at most {MAX_ROWS:,} "
            "(a shear tester's results are a few hundred rows; delete unused rows or formatting below the data)"
        )
    per_test = {"preshear_sigma", "preshear_tau", "storage_time"} if spec == "Yield loci" else set()
    out = []
    for row in range(header + 1, (sheet.ws.max_row or header) + 1):
        raw = {key: sheet.value(row, b.index) for key, b in bound.items()}
        if all(v is None for v in raw.values()):
            continue
        values: dict[str, Any] = {}
        for b in sorted(bound.values(), key=lambda b: b.index):
            v = raw[b.col.key]
            if v is None:
                if b.col.required and b.col.key not in per_test:
                    what = f"a number in {b.unit}" if b.unit else "a text"
                    raise WorkbookError(
                        f"{sheet.ref(row, b.index)} is empty, but the row holds other values: expected {what} for '{b.col.header}' (or clear the whole row)"
                    )
                continue
            if b.col.kind == "text":
                values[b.col.key] = _text_cell(sheet.ref(row, b.index), v, b.col.header)
                continue
            number = _number(sheet, row, b.index, v, b.unit)
            _check_range(sheet.ref(row, b.index), b.col.header, number, b.unit, b.factor, b.col.minimum, b.col.strict, b.col.maximum)
            values[b.col.key] = number * b.factor
        out.append((row, values, bound))
    return out


# --------------------------------------------------------------------------------------------
# The sheets
# --------------------------------------------------------------------------------------------


def _read_material(sheet: _Sheet) -> dict[str, Any]:
    props: dict[str, Any] = {}
    seen: dict[str, int] = {}
    known = ", ".join(f"'{syns[0]}'" for _, syns, _ in MATERIAL_KEYS.values())
    for row in range(1, (sheet.ws.max_row or 0) + 1):
        key_raw, value, unit_raw = (sheet.value(row, c) for c in (1, 2, 3))
        if key_raw is None:
            if value is not None:
                raise WorkbookError(
                    f"{sheet.ref(row, 'A')} is empty, but cell B{row} holds a value: expected the name of the property in column A"
                )
            continue
        key_text = _text(key_raw)
        label, unit = split_header(key_text)
        if row == 1 and _norm(label) in ("property", "key", "field") and _norm(_text(value or "")) in ("value", ""):
            continue  # the header row of the template
        key = _MATERIAL_LOOKUP.get(_norm(label), label)
        if key in seen:
            raise WorkbookError(
                f"{sheet.ref(row, 'A')}: the property {key_text!r} is given a second time (first in row {seen[key]}): expected it once"
            )
        seen[key] = row
        kind = MATERIAL_KEYS[key][0] if key in MATERIAL_KEYS else "text"
        unit_c = _text(unit_raw) if unit_raw is not None else None
        if value is None:
            if key == "name":
                raise WorkbookError(f"{sheet.ref(row, 'B')} is empty: expected the material's name")
            continue
        if kind == "text":
            props[key] = _text_cell(sheet.ref(row, "B"), value, key_text) + (f" {unit or unit_c}" if key not in MATERIAL_KEYS and (unit or unit_c) else "")
        elif kind == "date":
            props[key] = _date(sheet, row, value)
        else:
            units = ", ".join(UNITS[kind])
            if unit and unit_c and _canonical_unit(unit, kind) != _canonical_unit(unit_c, kind):
                raise WorkbookError(
                    f"{sheet.ref(row, 'C')}: the unit {unit_c!r} differs from the unit {unit!r} in cell A{row}: expected one unit"
                )
            given = unit or unit_c
            if not given:
                raise WorkbookError(
                    f"{sheet.ref(row, 'A')}: the property {key_text!r} has no unit: expected it in brackets, e.g. '{label} [{MATERIAL_KEYS[key][2]}]', or in column C (accepted units: {units})"
                )
            canonical = _canonical_unit(given, kind)
            if canonical is None:
                where = sheet.ref(row, "A" if unit else "C")
                raise WorkbookError(f"{where}: the unit {given!r} of {key_text!r} is not known for {_NOUN[kind]}: expected one of {units}")
            number = _number(sheet, row, 2, value, canonical)
            if kind == "percent" and "%" in (sheet.ws.cell(row=row, column=2).number_format or "") and isinstance(value, int | float):
                number *= 100.0  # a cell formatted as a percentage stores 8.5 % as 0.085
            lo, strict, hi = _MATERIAL_RANGES[key]
            _check_range(sheet.ref(row, "B"), label, number, canonical, UNITS[kind][canonical], lo, strict, hi)
            props[key] = number * UNITS[kind][canonical]
    if "name" not in seen:
        raise WorkbookError(
            f"sheet {sheet.title!r} has no row 'name': expected a row with 'name' in column A and the material's name in column B (known properties: {known})"
        )
    return props


_DMY = re.compile(r"^(\d{1,2})\.(\d{1,2})\.(\d{4})$")


def _date(sheet: _Sheet, row: int, value: Any) -> str:
    """A date cell or ISO text (also DD.MM.YYYY) as ISO text."""
    if isinstance(value, dt.datetime):
        return value.date().isoformat()
    if isinstance(value, dt.date):
        return value.isoformat()
    text = str(value).strip()
    try:
        if m := _DMY.match(text):
            return dt.date(int(m.group(3)), int(m.group(2)), int(m.group(1))).isoformat()
        return dt.date.fromisoformat(text).isoformat()
    except ValueError:
        raise WorkbookError(f"{sheet.ref(row, 'B')} holds {text!r}: expected a date cell or a date as text YYYY-MM-DD") from None


def _read_loci(sheet: _Sheet) -> tuple[YieldLocusTest, ...]:
    groups: dict[str, dict[str, Any]] = {}
    for row, v, bound in _rows(sheet, "Yield loci"):
        name = v["test"]
        g = groups.get(name)
        if g is None:
            for key in ("preshear_sigma", "preshear_tau"):
                if key not in v:
                    b = bound[key]
                    raise WorkbookError(
                        f"{sheet.ref(row, b.index)} is empty, but it is the first row of test {name!r}: expected a number in {b.unit} for '{b.col.header}' (it may be left empty on the later rows of the test)"
                    )
            g = groups[name] = {
                "row": row,
                "E": (v["preshear_sigma"], v["preshear_tau"]),
                "t": v.get("storage_time", 0.0),
                "points": [],
                "t_given": "storage_time" in v,
            }
        else:
            for key, first in (
                ("preshear_sigma", g["E"][0]),
                ("preshear_tau", g["E"][1]),
                ("storage_time", g["t"] if g["t_given"] else None),
            ):
                if key in v and (first is None or not math.isclose(v[key], first, rel_tol=1e-9, abs_tol=1e-12)):
                    b = bound[key]
                    shown = "empty" if first is None else f"{first / b.factor:g} {b.unit}"
                    raise WorkbookError(
                        f"{sheet.ref(row, b.index)}: '{b.col.header}' = {v[key] / b.factor:g} {b.unit} differs from the value on the first row of test {name!r} (row {g['row']}: {shown}): expected the same value on every row of a test, or an empty cell"
                    )
        g["points"].append(ShearPoint(v["sigma"], v["tau"], sheet.ref(row)))
    return tuple(
        YieldLocusTest(
            test=name, preshear=ShearPoint(g["E"][0], g["E"][1], sheet.ref(g["row"])), points=tuple(g["points"]), storage_time_h=g["t"]
        )
        for name, g in groups.items()
    )


def _read_walls(sheet: _Sheet) -> tuple[WallTest, ...]:
    walls: dict[str, list[ShearPoint]] = {}
    for row, v, _ in _rows(sheet, "Wall friction"):
        walls.setdefault(v["wall"], []).append(ShearPoint(v["sigma"], v["tau"], sheet.ref(row)))
    return tuple(WallTest(wall, tuple(points)) for wall, points in walls.items())


def _read_density(sheet: _Sheet) -> tuple[DensityPoint, ...]:
    return tuple(DensityPoint(v["sigma_1"], v["bulk_density"], sheet.ref(row)) for row, v, _ in _rows(sheet, "Density"))


def _read_flow_function(sheet: _Sheet) -> tuple[FlowFunctionRow, ...]:
    return tuple(
        FlowFunctionRow(
            sigma_1=v["sigma_1"],
            f_c=v["f_c"],
            ref=sheet.ref(row),
            bulk_density=v.get("bulk_density"),
            delta=v.get("delta"),
            phi_lin=v.get("phi_lin"),
            storage_time_h=v.get("storage_time", 0.0),
        )
        for row, v, _ in _rows(sheet, "Flow function")
    )


_READERS = {"Yield loci": _read_loci, "Wall friction": _read_walls, "Density": _read_density, "Flow function": _read_flow_function}


# --------------------------------------------------------------------------------------------
# The workbook
# --------------------------------------------------------------------------------------------


_XLSX_SUFFIXES = (".xlsx", ".xlsm", ".xltx", ".xltm")


def _blank_formula_cells(path: Path, title: str) -> set[str]:
    """The formula cells of sheet ``title`` whose saved value is an empty text (read from the xlsx XML)."""
    import posixpath
    import zipfile
    from xml.etree import ElementTree

    main = "{http://schemas.openxmlformats.org/spreadsheetml/2006/main}"
    rel = "{http://schemas.openxmlformats.org/officeDocument/2006/relationships}"
    try:
        with zipfile.ZipFile(path) as z:
            book = ElementTree.fromstring(z.read("xl/workbook.xml"))
            rels = ElementTree.fromstring(z.read("xl/_rels/workbook.xml.rels"))
            target = {r.get("Id"): r.get("Target") for r in rels}
            sheet_id = next((sh.get(f"{rel}id") for sh in book.iter(f"{main}sheet") if sh.get("name") == title), None)
            if sheet_id is None or sheet_id not in target:
                return set()
            part = target[sheet_id].lstrip("/")
            part = part if part.startswith("xl/") else posixpath.normpath(posixpath.join("xl", part))
            cells = set()
            for c in ElementTree.fromstring(z.read(part)).iter(f"{main}c"):
                v = c.find(f"{main}v")
                # a saved text result (t="str"), empty: Excel's blank-if-empty formulas; a formula never
                # calculated (written by a script) has no t="str" and keeps its error
                if c.find(f"{main}f") is not None and c.get("t") == "str" and v is not None and not (v.text or "").strip():
                    cells.add(c.get("r"))
            return cells
    except (OSError, KeyError, zipfile.BadZipFile, ElementTree.ParseError):
        return set()


def _load(path: Path) -> tuple[Any, Any]:
    """The workbook with cached values, and again with its formulas."""
    import openpyxl

    try:
        values = openpyxl.load_workbook(path, data_only=True)
        formulas = openpyxl.load_workbook(path, data_only=False)
    except Exception as exc:  # openpyxl raises several kinds (InvalidFileException, BadZipFile, KeyError, ...)
        suffix = path.suffix.lower()
        if suffix == ".xls":
            message = f"file {path.name!r} is an Excel 97-2003 workbook (.xls), which cannot be read: save it as an Excel workbook (.xlsx) in Excel/LibreOffice"
        elif suffix not in _XLSX_SUFFIXES:
            message = f"file {path.name!r} is not an Excel workbook: expected an .xlsx file"
        else:
            message = f"file {path.name!r} is not an Excel workbook (.xlsx) that can be read ({type(exc).__name__}): expected an .xlsx file saved by Excel or LibreOffice"
        raise WorkbookError(message) from None
    return values, formulas


def read_workbook(path: str | Path) -> LabWorkbook:
    """Read a lab workbook (layout in ``docs/excel-format.md``) into SI values.

    Parameters
    ----------
    path : str or Path
        An ``.xlsx`` file with the sheets ``Material``, ``Yield loci`` and/or ``Flow function``,
        and optionally ``Wall friction`` and ``Density``.

    Returns
    -------
    LabWorkbook
        With ``file_name`` the file's name and ``sha256`` the hex SHA-256 of its bytes.

    Raises
    ------
    WorkbookError
        One sentence naming the sheet, the cell and what was expected.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise WorkbookError(f"file {str(path)!r} cannot be read: {exc.strerror or exc}") from None
    values, formulas = _load(path)
    by_norm: dict[str, str] = {}
    for ws in values.worksheets:
        other = by_norm.setdefault(_norm(ws.title), ws.title)
        if other != ws.title:
            raise WorkbookError(
                f"workbook {path.name!r} has two sheets {other!r} and {ws.title!r} that both read as the same sheet: "
                "expected one of them (merge the rows, or rename the other sheet)"
            )
    expected = "'Material' and 'Yield loci' or 'Flow function' (optional: 'Wall friction', 'Density')"
    found = ", ".join(repr(ws.title) for ws in values.worksheets)

    def sheet(name: str) -> _Sheet | None:
        title = by_norm.get(_norm(name))
        return None if title is None else _Sheet(values[title], formulas[title], path)

    material = sheet("Material")
    if material is None:
        raise WorkbookError(f"workbook {path.name!r} has no sheet 'Material': found the sheets {found}, expected {expected}")
    if all(sheet(name) is None for name in DATA_SHEETS):
        raise WorkbookError(
            f"workbook {path.name!r} has neither a sheet 'Yield loci' nor a sheet 'Flow function': found the sheets {found}, expected {expected}"
        )
    props = _read_material(material)
    parts: dict[str, tuple[Any, ...]] = {}
    for name, reader in _READERS.items():
        s = sheet(name)
        parts[name] = reader(s) if s is not None else ()
    if not parts["Yield loci"] and not parts["Flow function"]:
        present = " and ".join(f"sheet {by_norm[_norm(n)]!r}" for n in DATA_SHEETS if _norm(n) in by_norm)
        raise WorkbookError(
            f"workbook {path.name!r} has no test data: {present} hold{'s' if ' and ' not in present else ''} no rows below the header, expected at least one shear point or one flow function row"
        )
    return LabWorkbook(
        name=props["name"],
        properties=props,
        loci=parts["Yield loci"],
        walls=parts["Wall friction"],
        density=parts["Density"],
        flow_function=parts["Flow function"],
        file_name=path.name,
        sha256=hashlib.sha256(data).hexdigest(),
    )


# --------------------------------------------------------------------------------------------
# The template
# --------------------------------------------------------------------------------------------

_INSTRUCTIONS = (
    ("silocheck lab workbook", ""),
    ("", ""),
    ("Sheet", "What to enter"),
    (
        "Material",
        "One property per row: the key in column A, the value in column B, the unit in column C when the key has no [unit]. 'name' is required.",
    ),
    (
        "Yield loci",
        "One row per shear point. Rows with the same 'test' form one yield locus; the preshear values may repeat on every row or be given on the first row of the test only.",
    ),
    ("Wall friction", "Optional. One row per point of a wall yield locus; rows with the same 'wall' form one wall test."),
    ("Density", "Optional. Bulk density against the major principal stress."),
    ("Flow function", "Optional if 'Yield loci' has data. Already reduced rows as tester software exports them."),
    ("", ""),
    ("Rule", ""),
    (
        "Units",
        "Every numeric header carries its unit in brackets, e.g. 'normal stress [kPa]'. Stresses: Pa, kPa, MPa. Densities: kg/m3, t/m3, g/cm3, or a weight density kN/m3, N/m3 (divided by g = 9.81 m/s2). Lengths: m, mm, µm. Times: h, min, d, s. Angles: deg.",
    ),
    ("Numbers", "Numbers, or text with a decimal point or a decimal comma ('1,25' is read as 1.25). No thousands separators."),
    ("Formulas", "Formulas are fine once the workbook has been saved by Excel or LibreOffice (the saved values are read)."),
    ("Empty rows", "Fully empty rows are skipped; a row with some cells empty is an error."),
    ("Ranges", "Stresses and densities must not be negative; the preshear normal stress and sigma_1 must be > 0."),
    (
        "Headers",
        "One header per column in the first filled row of a sheet; do not merge header cells. Columns with other headers are ignored.",
    ),
    ("Shear points", "A yield locus needs at least 2 shear points to be reduced; the reader accepts fewer and the reduction reports it."),
    ("", ""),
    (
        "Example",
        "Yield loci: test 'A', preshear normal stress [kPa] 5.0, preshear shear stress [kPa] 3.2, normal stress [kPa] 1.0 / 2.0 / 3.0, shear stress [kPa] 1.3 / 1.9 / 2.5.",
    ),
    ("Format", "docs/excel-format.md in the silocheck sources describes every column, unit, synonym and error message."),
)

_TEMPLATE_EXAMPLES = {
    "Yield loci": ("A", 5.0, 3.2, 1.0, 1.3, 0),
    "Wall friction": ("steel", 5.0, 2.1),
    "Density": (5.0, 850),
    "Flow function": (9.5, 2.8, 850, 42, 33, 0),
}


def write_template(path: str | Path) -> Path:
    """Write an empty lab workbook: an ``Instructions`` sheet and the five sheets with their header rows.

    Each header cell carries a comment with an example value. Reading the template before it is
    filled raises :class:`WorkbookError` (the material has no name, and there is no data).

    Parameters
    ----------
    path : str or Path
        The ``.xlsx`` file to write (overwritten).

    Returns
    -------
    Path
        The file written.
    """
    import openpyxl
    from openpyxl.comments import Comment
    from openpyxl.styles import Font

    path = Path(path)
    wb = openpyxl.Workbook()
    ins = wb.active
    ins.title = "Instructions"
    for row in _INSTRUCTIONS:
        ins.append(row)
    for cell in (ins["A1"], ins["A3"], ins["B3"], ins["A10"]):
        cell.font = Font(bold=True)
    ins.column_dimensions["A"].width = 16
    ins.column_dimensions["B"].width = 120

    mat = wb.create_sheet("Material")
    mat.append(("property", "value", "unit"))
    for key, (_kind, syns, unit) in MATERIAL_KEYS.items():
        label = syns[0] if key != "name" else "name"
        mat.append((f"{label} [{unit}]" if unit else label, None, None))
    mat["A1"].comment = Comment("One property per row. 'name' is required; other keys are kept as text.", "silocheck")
    mat.column_dimensions["A"].width = 28
    mat.column_dimensions["B"].width = 30

    for name, columns in SHEETS.items():
        ws = wb.create_sheet(name)
        ws.append(tuple(f"{c.header} [{c.template_unit}]" if c.template_unit else c.header for c in columns))
        for cell, c, example in zip(ws[1], columns, _TEMPLATE_EXAMPLES[name], strict=True):
            cell.font = Font(bold=True)
            note = f"e.g. {example}" + ("" if c.required else " (optional column)")
            cell.comment = Comment(note, "silocheck")
            ws.column_dimensions[cell.column_letter].width = max(14, len(str(cell.value)) + 2)
    wb.save(path)
    return path
