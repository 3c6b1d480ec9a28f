"""The PDF calculation report (reportlab, A4): a title block, then the sections in order.

Every page carries a header (the scene title and the silocheck version) and a footer (page
"n of N", the date of the run and short hashes of the scene and of the results). Tables wrap
their text, repeat their header on a new page and never run off the page; charts are vector
graphics from :mod:`silocheck.charts.draw`, scaled to the width of the page.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.enums import TA_LEFT
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm
from reportlab.pdfbase.pdfmetrics import stringWidth
from reportlab.pdfgen import canvas as rl_canvas
from reportlab.platypus import BaseDocTemplate, CondPageBreak, Frame, KeepTogether, PageTemplate, Paragraph, Spacer, TableStyle
from reportlab.platypus import PageBreak as RLPageBreak
from reportlab.platypus import Table as RLTable
from silocheck_reports.model import (
    Block,
    Figure,
    Heading,
    KeyValues,
    PageBreak,
    ReportContext,
    ReportSection,
    Table,
    Text,
    build_section,
    fmt,
)
from silocheck_reports.sections import VERDICT, verdict_line

from silocheck.models.result import RunReport

MARGIN = 16 * mm
PAGE_W, PAGE_H = A4
FRAME_W = PAGE_W - 2 * MARGIN
FRAME_H = PAGE_H - 2 * MARGIN
GREY = colors.HexColor("#5d6d7e")
LIGHT = colors.HexColor("#e5e8ec")
PROJECT_FIELDS = (
    ("project", "Project"),
    ("job_number", "Job number"),
    ("client", "Client"),
    ("structure", "Structure"),
    ("prepared_by", "Prepared by"),
    ("checked_by", "Checked by"),
    ("revision", "Revision"),
    ("date", "Date"),
)


def _styles() -> dict[str, ParagraphStyle]:
    from silocheck.charts.draw import register_fonts

    regular, bold = register_fonts()
    base = ParagraphStyle("body", fontName=regular, fontSize=9, leading=11.5, alignment=TA_LEFT)
    return {
        "body": base,
        "note": ParagraphStyle("note", parent=base, fontSize=7.8, leading=9.8, textColor=GREY),
        "verdict": ParagraphStyle("verdict", parent=base, fontName=bold, fontSize=10, leading=13),
        "cell": ParagraphStyle("cell", parent=base, fontSize=7.6, leading=9.2),
        "head": ParagraphStyle("head", parent=base, fontName=bold, fontSize=7.6, leading=9.2),
        "caption": ParagraphStyle("caption", parent=base, fontName=bold, fontSize=8.4, leading=10.5, spaceBefore=5, spaceAfter=2),
        "h1": ParagraphStyle("h1", parent=base, fontName=bold, fontSize=14, leading=17, spaceBefore=8, spaceAfter=6, keepWithNext=1),
        "h2": ParagraphStyle("h2", parent=base, fontName=bold, fontSize=11, leading=14, spaceBefore=8, spaceAfter=3, keepWithNext=1),
        "title": ParagraphStyle("title", parent=base, fontName=bold, fontSize=18, leading=22, spaceAfter=4),
        "subtitle": ParagraphStyle("subtitle", parent=base, fontSize=10.5, leading=13, textColor=GREY, spaceAfter=10),
    }


#: Unit spellings shown with superscripts in the PDF (the JSON and the workbook keep ASCII).
_SUPERSCRIPTS = (("m^3", "m³"), ("m^2", "m²"), ("s^2", "s²"), ("^-1", "⁻¹"))


def pretty(text: str) -> str:
    """kN/m^3 -> kN/m³ and the like, for reading."""
    for ascii_, shown in _SUPERSCRIPTS:
        text = text.replace(ascii_, shown)
    return text


def _p(text: Any, style: ParagraphStyle) -> Paragraph:
    return Paragraph(escape(pretty(fmt(text) if not isinstance(text, str) else text)).replace("\n", "<br/>"), style)


#: Most characters a table cell shows in the PDF (the workbook keeps everything).
CELL_CHARS = 1500


def _capped(value: Any) -> Any:
    """A cell's text, cut at :data:`CELL_CHARS` with a note, so that no single cell outgrows a page."""
    text = value if isinstance(value, str) else fmt(value)
    if len(text) <= CELL_CHARS:
        return value
    return text[:CELL_CHARS].rstrip() + f" ... ({len(text)} characters in all; the workbook has the full text)"


def _cell(value: Any, style: ParagraphStyle, width: float) -> Any:
    """A table cell: plain text where it fits on one line of the column (no wrapping needed), else a wrapping paragraph.

    Wrapping a paragraph is most of the time of a report; a plain string draws the same text
    in the same font, size and leading (the table style's FONT).
    """
    text = _capped(value)
    shown = pretty(fmt(text) if not isinstance(text, str) else text)
    if "\n" not in shown and stringWidth(shown, style.fontName, style.fontSize) <= width:
        return shown
    return _p(text, style)


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]], widths: Sequence[float] | None, styles, key_values: bool = False) -> RLTable:
    n = len(header) if header else (len(rows[0]) if rows else 1)
    rel = list(widths) if widths and len(widths) == n else [1.0] * n
    col = [FRAME_W * w / sum(rel) for w in rel]
    data = []
    if header and not key_values:
        data.append([_p(h, styles["head"]) for h in header])
    pad = 6.0  # LEFTPADDING + RIGHTPADDING below
    for row in rows:
        data.append(
            [
                _p(_capped(v), styles["head"]) if key_values and i == 0 else _cell(v, styles["cell"], col[i] - pad if i < len(col) else 0.0)
                for i, v in enumerate(row)
            ]
        )
    repeat = 0 if key_values or not header else 1
    table = RLTable(data, colWidths=col, repeatRows=repeat, hAlign="LEFT")
    table.wrap(FRAME_W, FRAME_H)
    if max(table._rowHeights, default=0.0) > 0.9 * FRAME_H:
        # only a row taller than a page is split inside (it cannot move to the next page whole);
        # other rows move whole, so no row is cut in two across a page break
        table = RLTable(data, colWidths=col, repeatRows=repeat, hAlign="LEFT", splitInRow=1)
    cell = styles["cell"]
    style = [
        ("FONT", (0, 0), (-1, -1), cell.fontName, cell.fontSize, cell.leading),  # the plain-text cells (_cell)
        ("TEXTCOLOR", (0, 0), (-1, -1), cell.textColor),
        ("GRID", (0, 0), (-1, -1), 0.3, colors.HexColor("#b3b6b7")),
        ("VALIGN", (0, 0), (-1, -1), "TOP"),
        ("LEFTPADDING", (0, 0), (-1, -1), 3),
        ("RIGHTPADDING", (0, 0), (-1, -1), 3),
        ("TOPPADDING", (0, 0), (-1, -1), 1.5),
        ("BOTTOMPADDING", (0, 0), (-1, -1), 1.5),
    ]
    if header and not key_values:
        style.append(("BACKGROUND", (0, 0), (-1, 0), LIGHT))
    if key_values:
        style.append(("BACKGROUND", (0, 0), (0, -1), LIGHT))
    for r, row in enumerate(rows, start=0 if key_values or not header else 1):
        for c, value in enumerate(row):
            if value in VERDICT.values():
                shade = {"PASS": "#d5f5e3", "FAIL": "#fadbd8", "NOT EVALUATED": "#fdebd0"}[value]
                style.append(("BACKGROUND", (c, r), (c, r), colors.HexColor(shade)))
    table.setStyle(TableStyle(style))
    return table


def _figure(block: Figure, styles, width: float = FRAME_W) -> list:
    drawing = block.plot.drawing(width=width, plot_height=block.plot_height)
    limit = FRAME_H - 40 * mm
    if drawing.height > limit:  # never taller than a page
        scale = limit / drawing.height
        drawing.scale(scale, scale)
        drawing.width, drawing.height = drawing.width * scale, drawing.height * scale
    parts = [drawing]
    if block.caption:
        parts.append(_p(block.caption, styles["note"]))
    figure = KeepTogether(parts)
    figure.silocheck_figure = True
    return [figure, Spacer(1, 4)]


def _small_figures(blocks: list[Figure], styles) -> list:
    """Small charts two side by side."""
    half = (FRAME_W - 20) / 2
    cells = []
    for block in blocks:
        drawing = block.plot.drawing(width=half, plot_height=block.plot_height)
        cells.append([drawing, _p(block.caption, styles["note"])] if block.caption else [drawing])
    rows = [cells[i : i + 2] + ([""] if len(cells[i : i + 2]) == 1 else []) for i in range(0, len(cells), 2)]
    table = RLTable(rows, colWidths=[half + 10, half + 10], hAlign="LEFT")
    table.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"), ("LEFTPADDING", (0, 0), (-1, -1), 0), ("RIGHTPADDING", (0, 0), (-1, -1), 10)]))
    table.silocheck_figure = True
    return [table, Spacer(1, 4)]


def flowables(blocks: Sequence[Block], styles) -> list:
    """The platypus flowables of a section's blocks."""
    out: list = []
    pending_small: list[Figure] = []

    def flush() -> None:
        if pending_small:
            out.extend(_small_figures(pending_small, styles))
            pending_small.clear()

    for block in blocks:
        if isinstance(block, Figure) and block.plot_height <= 140:
            pending_small.append(block)
            continue
        flush()
        if isinstance(block, Heading):
            out.append(CondPageBreak(60 * mm))
            out.append(_p(block.text, styles["h1" if block.level == 1 else "h2"]))
        elif isinstance(block, Text):
            out.append(_p(block.text, styles.get(block.style, styles["body"])))
            out.append(Spacer(1, 3))
        elif isinstance(block, Table):
            if block.caption:
                out.append(CondPageBreak(32 * mm))  # a caption with at least a few rows under it; the table itself may split
                out.append(_p(block.caption, styles["caption"]))
            out.append(_table(block.header, block.rows, block.widths, styles))
            out.append(Spacer(1, 5))
        elif isinstance(block, KeyValues):
            if block.caption:
                out.append(CondPageBreak(32 * mm))
                out.append(_p(block.caption, styles["caption"]))
            out.append(_table(("", ""), [list(r) for r in block.rows], (1.3, 3.0), styles, key_values=True))
            out.append(Spacer(1, 5))
        elif isinstance(block, Figure):
            out.extend(_figure(block, styles))
        elif isinstance(block, PageBreak):
            out.append(RLPageBreak())
    flush()
    return out


def title_block(ctx: ReportContext, styles) -> list:
    """The first page's title, project metadata, run data and verdict."""
    r = ctx.report
    rows = [(label, ctx.project(key)) for key, label in PROJECT_FIELDS]
    rows += [
        ("Verdict", verdict_line(ctx)),
        ("Calculated", f"{(r.created or 'not recorded').replace('T', ' ')} UTC with silocheck {r.silocheck_version}"),
        ("Scene file", r.scene_file or "(given in memory)"),
        ("Scene hash", r.hashes.get("scene", "-")),
        ("Results hash", r.hashes.get("results", "-") + (" (recomputed: the hashes the file recorded do not match it; see the notes)" if "recorded_results" in r.hashes else "")),
    ]
    return [
        _p(r.title, styles["title"]),
        _p(
            f"Design check of a {r.scene_kind.replace('_', ' ')}: wall loads and flow by "
            + ("every method that applies" if not r.methods_not_run else "a selection of the methods (--methods)"),
            styles["subtitle"],
        ),
        _table(("", ""), [list(x) for x in rows], (1.3, 3.0), styles, key_values=True),
        Spacer(1, 8),
    ]


class _NumberedCanvas(rl_canvas.Canvas):
    """Draws the header and footer once the page count is known ("page n of N")."""

    report: RunReport
    font: str

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._pages: list[dict] = []

    def showPage(self):  # noqa: N802 - reportlab's API
        self._pages.append(dict(self.__dict__))
        self._startPage()

    def save(self):
        total = len(self._pages)
        for state in self._pages:
            self.__dict__.update(state)
            self._decorate(total)
            super().showPage()
        super().save()

    def _decorate(self, total: int) -> None:
        r = self.report
        self.saveState()
        self.setFont(self.font, 7.5)
        self.setFillColor(GREY)
        version = f"silocheck {r.silocheck_version}"
        room = PAGE_W - 2 * MARGIN - self.stringWidth(version, self.font, 7.5) - 12  # the title never runs into the version
        title, keep = r.title, len(r.title)
        while keep > 1 and self.stringWidth(title, self.font, 7.5) > room:
            keep = min(keep - 1, int(keep * room / self.stringWidth(title, self.font, 7.5)))
            title = r.title[:keep].rstrip() + "…"
        self.drawString(MARGIN, PAGE_H - 10 * mm, title)
        self.drawRightString(PAGE_W - MARGIN, PAGE_H - 10 * mm, version)
        self.setStrokeColor(LIGHT)
        self.line(MARGIN, PAGE_H - 11.5 * mm, PAGE_W - MARGIN, PAGE_H - 11.5 * mm)
        self.line(MARGIN, 11.5 * mm, PAGE_W - MARGIN, 11.5 * mm)
        date = (r.created or "")[:10] or "date not recorded"
        self.drawString(MARGIN, 8 * mm, f"run {date}   scene {r.hashes.get('scene', '-')[:10]}   results {r.hashes.get('results', '-')[:10]}")
        self.drawRightString(PAGE_W - MARGIN, 8 * mm, f"page {self._pageNumber} of {total}")
        self.restoreState()


def build_story(report: RunReport, sections: Sequence[ReportSection]) -> list:
    """Every flowable of the report, sections in their order, numbered."""
    styles = _styles()
    ctx = ReportContext(report)
    story = title_block(ctx, styles)
    number = 0
    for section in sorted(sections, key=lambda s: (s.order, s.id)):
        blocks = build_section(section, ctx)
        if not blocks:
            continue
        number += 1
        story.append(CondPageBreak(60 * mm))
        story.append(_p(f"{number}  {section.title}", styles["h1"]))
        story.extend(flowables(blocks, styles))
    return _headings_with_figures(story)


def _headings_with_figures(story: list) -> list:
    """A heading, the short paragraphs under it and a figure that follows stay on one page.

    (A table is not pulled along: it may split, and the heading's CondPageBreak leaves room
    for its caption and first rows.)
    """
    out: list = []
    i = 0
    while i < len(story):
        item = story[i]
        if isinstance(item, Paragraph) and item.style.name in ("h1", "h2"):
            j = i + 1
            while j < len(story) and (isinstance(story[j], Spacer) or (isinstance(story[j], Paragraph) and story[j].style.name in ("note", "body"))):
                j += 1
            if j < len(story) and getattr(story[j], "silocheck_figure", False):
                # flattened: a KeepTogether nested in another measures its content as too tall and
                # pushes the group to the next page even when it fits
                figure = story[j]
                inner = list(figure._content) if isinstance(figure, KeepTogether) else [figure]
                out.append(KeepTogether(story[i:j] + inner))
                i = j + 1
                continue
        out.append(item)
        i += 1
    return out


@contextlib.contextmanager
def _binary_streams() -> Iterator[None]:
    """Compressed page streams written as binary, not also ASCII85-encoded (reportlab's default).

    ASCII85 only keeps a PDF 7-bit clean, which no reader needs; without it the coal_bin report
    is 14 % smaller and 5 % faster to write. reportlab keeps the switch in its global
    configuration, so it is set for the build and put back after.
    """
    from reportlab import rl_config

    before = rl_config.useA85
    rl_config.useA85 = 0
    try:
        yield
    finally:
        rl_config.useA85 = before


def write_pdf(report: RunReport, sections: Sequence[ReportSection], path: Path) -> None:
    """Write the PDF report to ``path`` (the caller makes it atomic)."""
    from silocheck.charts.draw import register_fonts

    regular, _ = register_fonts()
    doc = BaseDocTemplate(
        str(path),
        pagesize=A4,
        leftMargin=MARGIN,
        rightMargin=MARGIN,
        topMargin=MARGIN,
        bottomMargin=MARGIN,
        title=report.title,
        author="silocheck " + report.silocheck_version,
        subject="Design check calculation",
        creator="silocheck",
    )
    doc.addPageTemplates([PageTemplate(id="page", frames=[Frame(MARGIN, MARGIN, FRAME_W, FRAME_H, id="body")])])

    class Canvas(_NumberedCanvas):
        pass

    Canvas.report, Canvas.font = report, regular
    with _binary_streams():
        doc.build(build_story(report, sections), canvasmaker=Canvas)


def write_document_pdf(path: Path, title: str, subtitle: str, blocks: Sequence[Block]) -> None:
    """A short PDF of report blocks outside a run (the benchmark's chart and table), in the report's own layout and fonts."""
    from silocheck.charts.draw import register_fonts

    register_fonts()
    styles = _styles()
    doc = BaseDocTemplate(str(path), pagesize=A4, leftMargin=MARGIN, rightMargin=MARGIN, topMargin=MARGIN, bottomMargin=MARGIN, title=title, creator="silocheck")
    doc.addPageTemplates([PageTemplate(id="page", frames=[Frame(MARGIN, MARGIN, FRAME_W, FRAME_H, id="body")])])
    story = [_p(title, styles["title"]), _p(subtitle, styles["note"]), *flowables(blocks, styles)]
    with _binary_streams():
        doc.build(_headings_with_figures(story))
