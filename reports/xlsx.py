"""The Excel workbook (openpyxl): Summary, Inputs, Checks, one sheet per method, Comparison, Notes.

Numbers are stored as numbers with a number format, units are in the headers, header rows are
frozen, and the Comparison sheet has native Excel charts (XY charts with lines, depth growing
downwards) over the profiles of every method on a common depth axis, which an engineer can
restyle. The tables of a plugin's report section go on a sheet of their own.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from openpyxl import Workbook
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.worksheet import Worksheet
from silocheck_reports.model import BUILTIN_IDS, KeyValues, ReportContext, ReportSection, Table, build_section
from silocheck_reports.sections import VERDICT, depth_span, governing_rows, transition_depth, value_at, verdict_line
from silocheck_reports.units import scene_units

from silocheck.checks import in_envelope, replaced_methods
from silocheck.models.result import RunReport

BOLD = Font(bold=True)
HEADER_FILL = PatternFill("solid", fgColor="E5E8EC")
VERDICT_FILL = {"PASS": "D5F5E3", "FAIL": "FADBD8", "NOT EVALUATED": "FDEBD0"}
#: Points of the common depth axis of the Comparison sheet.
COMMON_POINTS = 81


def _number_format(value: float) -> str:
    if value == 0 or 0.01 <= abs(value) < 1e6:
        return "0.000" if abs(value) < 100 else "0.0"
    return "0.000E+00"


def _put(ws: Worksheet, row: int, col: int, value: Any, bold: bool = False):
    """Write a cell: numbers as numbers (finite only), text as text."""
    if isinstance(value, float) and not math.isfinite(value):
        value = None
    cell = ws.cell(row=row, column=col, value=value)
    if isinstance(value, float):
        cell.number_format = _number_format(value)
    if bold:
        cell.font = BOLD
    if isinstance(value, str) and value in VERDICT_FILL:
        cell.fill = PatternFill("solid", fgColor=VERDICT_FILL[value])
    return cell


def _header(ws: Worksheet, row: int, names: Sequence[str], col: int = 1) -> None:
    for i, name in enumerate(names):
        cell = _put(ws, row, col + i, name, bold=True)
        cell.fill = HEADER_FILL
        cell.alignment = Alignment(wrap_text=True, vertical="top")


def _widths(ws: Worksheet, limit: int = 60) -> None:
    widths: dict[int, int] = {}
    for cell in list(ws._cells.values()):  # the written cells only: iter_rows would create every empty cell of the rectangle
        if cell.value is not None:
            text = cell.value if isinstance(cell.value, str) else f"{cell.value:.4g}" if isinstance(cell.value, float) else str(cell.value)
            widths[cell.column] = max(widths.get(cell.column, 0), min(limit, len(text) + 2))
    for col, width in widths.items():
        ws.column_dimensions[get_column_letter(col)].width = max(8, width)


def _sheet_name(title: str, taken: set[str]) -> str:
    base = re.sub(r"[\[\]:*?/\\]", "_", title)[:31] or "sheet"
    name, n = base, 2
    while name.lower() in taken:
        suffix = f" ({n})"
        name, n = base[: 31 - len(suffix)] + suffix, n + 1
    taken.add(name.lower())
    return name


def _table(ws: Worksheet, row: int, table: Table | KeyValues) -> int:
    """Write a report table at ``row``; return the next free row."""
    if table.caption:
        _put(ws, row, 1, table.caption, bold=True)
        row += 1
    if isinstance(table, KeyValues):
        for label, value in table.rows:
            _put(ws, row, 1, label, bold=True)
            _put(ws, row, 2, value)
            row += 1
        return row + 1
    _header(ws, row, list(table.header))
    row += 1
    for values in table.rows:
        for col, value in enumerate(values, start=1):
            _put(ws, row, col, value)
        row += 1
    return row + 1


def _summary(wb: Workbook, ctx: ReportContext) -> None:
    ws = wb.active
    ws.title = "Summary"
    r = ctx.report
    _put(ws, 1, 1, r.title, bold=True).font = Font(bold=True, size=14)
    row = 3
    from silocheck_reports.pdf import PROJECT_FIELDS

    for key, label in PROJECT_FIELDS:
        _put(ws, row, 1, label, bold=True)
        _put(ws, row, 2, ctx.project(key))
        row += 1
    for label, value in (("Calculated", f"{r.created or 'not recorded'} UTC, silocheck {r.silocheck_version}"), ("Scene file", r.scene_file or "(in memory)"), ("Scene hash", r.hashes.get("scene", "")), ("Results hash", r.hashes.get("results", ""))):
        _put(ws, row, 1, label, bold=True)
        _put(ws, row, 2, value)
        row += 1
    row += 1
    _put(ws, row, 1, verdict_line(ctx), bold=True)
    row += 2
    if r.checks:  # numbers as numbers, the unit in its own column
        rows = [
            [c.name, c.description, c.value, c.limit, c.unit, None if c.utilisation is None else 100.0 * c.utilisation, VERDICT[c.verdict], c.governing_method or c.source, c.reason or c.basis or ""]
            for c in r.checks
        ]
        row = _table(ws, row, Table(["check", "what is checked", "value", "limit", "unit", "utilisation [%]", "verdict", "governed by", "reason / basis"], rows, caption="Design checks"))
    values = [list(v) for v in governing_rows(ctx)]
    if values:
        row = _table(ws, row, Table(["quantity", "value", "unit", "method", "where / source"], values, caption="Governing values"))
    _widths(ws)


def _inputs(wb: Workbook, ctx: ReportContext) -> None:
    ws = wb.create_sheet("Inputs")
    units = scene_units()
    _header(ws, 1, ["table", "field", "value", "unit", "source"])
    row = 2
    for table, fields in ctx.scene.items():
        if not isinstance(fields, dict) or table in ("options", "checks", "project"):
            continue
        sourced = table in ("material", "wall")
        provenance = fields.get("provenance", {}) if sourced else {}
        for name, value in fields.items():
            if name == "provenance" or value is None or value == {}:
                continue
            _put(ws, row, 1, table)
            _put(ws, row, 2, name)
            _put(ws, row, 3, value if isinstance(value, (int, float, str, bool)) else str(value))
            _put(ws, row, 4, units.get(f"{table}.{name}", ""))
            _put(ws, row, 5, provenance.get(name, "given in the scene" if sourced else ""))
            row += 1
    check_units = {c.name: c.unit for c in ctx.report.checks if c.unit}  # the unit each criterion reported
    for name, value in (ctx.scene.get("checks") or {}).items():
        numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
        for col, v in enumerate(("checks", name, value if isinstance(value, (int, float, str, bool)) else str(value), check_units.get(name, "") if numeric else "", ""), start=1):
            _put(ws, row, col, v)
        row += 1
    for method, options in (ctx.scene.get("options") or {}).items():
        for name, value in options.items():
            for col, v in enumerate((f"options.{method}", name, value if isinstance(value, (int, float, str, bool)) else str(value), "", ""), start=1):
                _put(ws, row, col, v)
            row += 1
    ws.freeze_panes = "A2"
    _widths(ws)


def _checks(wb: Workbook, ctx: ReportContext) -> None:
    ws = wb.create_sheet("Checks")
    _header(ws, 1, ["check", "what is checked", "verdict", "value", "limit", "unit", "margin", "utilisation [-]", "governed by", "basis", "reason"])
    for row, c in enumerate(ctx.report.checks, start=2):
        for col, v in enumerate((c.name, c.description, VERDICT[c.verdict], c.value, c.limit, c.unit, c.margin, c.utilisation, c.governing_method, c.basis, c.reason), start=1):
            _put(ws, row, col, v)
    ws.freeze_panes = "A2"
    _widths(ws)


def _method(wb: Workbook, ctx: ReportContext, result, taken: set[str]) -> None:
    ws = wb.create_sheet(_sheet_name(result.method, taken))
    _put(ws, 1, 1, f"{result.method}: {result.title}", bold=True)
    _put(ws, 2, 1, f"confidence: {result.confidence}" + (" (" + "; ".join(result.confidence_reasons) + ")" if result.confidence_reasons else ""))
    _header(ws, 4, ["name", "symbol", "value", "unit", "meaning", "equation"])
    row = 5
    for name, value in result.values.items():
        info = result.outputs.get(name)
        for col, v in enumerate((name, info.symbol if info else "", value, result.units.get(name, ""), info.description if info else "", info.reference if info else ""), start=1):
            _put(ws, row, col, v)
        row += 1
    top = row + 1
    col = 1
    for name, prof in result.profiles.items():
        _header(ws, top, [f"{prof.x_name} [{prof.x_unit}]", f"{name} [{prof.unit}]"], col=col)
        for i, (x, y) in enumerate(zip(prof.x, prof.y, strict=True), start=top + 1):
            _put(ws, i, col, x)
            _put(ws, i, col + 1, y)
        col += 3
    row = max(top + 1 + max((len(p.x) for p in result.profiles.values()), default=0), top) + 1
    for text in ("warnings:", *result.warnings, "equations:", *result.references):
        _put(ws, row, 1, text, bold=text.endswith(":"))
        row += 1
    ws.freeze_panes = "A5"
    _widths(ws, limit=40)


def _scatter(title: str, x_title: str, y_title: str, invert_y: bool) -> ScatterChart:
    chart = ScatterChart()
    chart.title = title
    chart.style = 2
    chart.scatterStyle = "line"
    chart.x_axis.title = x_title
    chart.y_axis.title = y_title
    chart.x_axis.delete = False
    chart.y_axis.delete = False
    if invert_y:
        chart.y_axis.scaling.orientation = "maxMin"
    chart.x_axis.number_format = "General"
    chart.y_axis.number_format = "General"
    chart.height, chart.width = 11, 18
    return chart


def _comparison(wb: Workbook, ctx: ReportContext) -> None:
    ws = wb.create_sheet("Comparison")
    found = [(r, p) for r, p in ctx.profiles("wall_normal_stress") if p.x_name == "depth"]
    if not found:
        _put(ws, 1, 1, "No method gave a wall stress profile against depth for this scene.")
        return
    bottom = max(p.x[-1] for _, p in found)
    depths = np.linspace(0.0, bottom, COMMON_POINTS)
    t = transition_depth(ctx)
    rows: list[tuple[float, str]] = [(float(z), "below") for z in depths]
    if t is not None:
        rows = sorted([*rows, (t, "above"), (t, "below")], key=lambda r: (r[0], r[1] == "below"))
    span = depth_span(ctx)
    replaced = replaced_methods(ctx.ok())
    in_env = [in_envelope(r, replaced) for r, _ in found]
    names = ["depth z [m]", *[f"{r.method}: sigma_w [kPa]" for r, _ in found]] + (["envelope: sigma_w [kPa]"] if any(in_env) else [])
    _header(ws, 1, names)
    for i, (z, side) in enumerate(rows, start=2):
        _put(ws, i, 1, z)
        row = [value_at(p, z, side, span) for _, p in found]
        for j, v in enumerate(row, start=2):
            _put(ws, i, j, v)
        if any(in_env):  # the largest of the envelope methods in this row, as in the PDF
            inside = [v for v, use in zip(row, in_env, strict=True) if use and v is not None]
            _put(ws, i, len(found) + 2, max(inside) if inside else None)
    last = len(rows) + 1
    chart_col = get_column_letter(len(names) + 2)
    chart = _scatter("Wall normal stress against depth", "wall normal stress [kPa]", "depth z [m]", invert_y=True)
    depth_ref = Reference(ws, min_col=1, min_row=2, max_row=last)
    for j in range(2, len(names) + 1):  # stress across (x), depth down (y)
        chart.series.append(Series(depth_ref, xvalues=Reference(ws, min_col=j, min_row=2, max_row=last), title=names[j - 1].split(":")[0]))
    ws.add_chart(chart, f"{chart_col}2")
    hopper = ctx.profiles("wall_normal_stress_vs_r")
    if hopper:  # below the depth table, with its chart under the first one
        top = last + 3
        _put(ws, top, 1, "hopper wall normal stress against r, the distance from the virtual apex", bold=True)
        chart2 = _scatter("Hopper wall normal stress against r", "r [m]", "wall normal stress [kPa]", invert_y=False)
        col = 1
        for r, p in hopper:
            _header(ws, top + 1, [f"{r.method}: r [m]", f"{r.method}: sigma_w [kPa]"], col=col)
            for i, (x, y) in enumerate(zip(p.x, p.y, strict=True), start=top + 2):
                _put(ws, i, col, x)
                _put(ws, i, col + 1, y)
            end = top + 1 + len(p.x)
            chart2.series.append(Series(Reference(ws, min_col=col + 1, min_row=top + 2, max_row=end), xvalues=Reference(ws, min_col=col, min_row=top + 2, max_row=end), title=r.method))
            col += 2
        ws.add_chart(chart2, f"{chart_col}26")
    ws.freeze_panes = "B2"
    _widths(ws, limit=28)


def _notes(wb: Workbook, ctx: ReportContext) -> None:
    ws = wb.create_sheet("Notes")
    _header(ws, 1, ["from", "kind", "text"])
    row = 2
    for r in ctx.report.results:
        if r.status != "ok":
            for col, v in enumerate((r.method, r.status.replace("_", " "), r.reason or ""), start=1):
                _put(ws, row, col, v)
            row += 1
    for who, text in [("scene", w) for w in ctx.report.warnings] + [(r.method, w) for r in ctx.report.results for w in r.warnings]:
        for col, v in enumerate((who, "warning", text), start=1):
            _put(ws, row, col, v)
        row += 1
    ws.freeze_panes = "A2"
    _widths(ws, limit=120)


def write_xlsx(report: RunReport, sections: Sequence[ReportSection], path: Path) -> None:
    """Write the workbook to ``path`` (the caller makes it atomic)."""
    ctx = ReportContext(report)
    wb = Workbook()
    taken = {"summary", "inputs", "checks", "comparison", "notes"}
    _summary(wb, ctx)
    _inputs(wb, ctx)
    _checks(wb, ctx)
    for result in report.results:
        if result.status == "ok":
            _method(wb, ctx, result, taken)
    _comparison(wb, ctx)
    for section in sorted(sections, key=lambda s: (s.order, s.id)):
        if section.id in BUILTIN_IDS:
            continue
        tables = [b for b in build_section(section, ctx) if isinstance(b, (Table, KeyValues))]
        if tables:
            ws = wb.create_sheet(_sheet_name(next((t.sheet for t in tables if isinstance(t, Table) and t.sheet), section.title), taken))
            row = 1
            _put(ws, row, 1, section.title, bold=True)
            row = 3
            for t in tables:
                row = _table(ws, row, t)
            _widths(ws)
    _notes(wb, ctx)
    for ws in wb.worksheets:
        _print_setup(ws, report)
    wb.save(str(path))


def _print_setup(ws, report: RunReport) -> None:
    """Printed (or converted to PDF): A4 landscape, one page wide, the title and page number in the footer."""
    ws.page_setup.paperSize = ws.PAPERSIZE_A4
    ws.page_setup.orientation = "landscape"
    ws.sheet_properties.pageSetUpPr.fitToPage = True
    ws.page_setup.fitToWidth = 1
    ws.page_setup.fitToHeight = 0
    ws.print_options.gridLines = False
    ws.oddFooter.left.text = f"{report.title[:80]}: {ws.title}".replace("&", "&&")
    ws.oddFooter.right.text = "page &P of &N"
