"""``silocheck bench``: speed against accuracy of every method, and the stability maps (docs/performance.md).

- :mod:`~silocheck.bench.suite`: the fixed reference scenes and what each is compared with;
- :mod:`~silocheck.bench.measure`: runtimes (median of warm runs) and errors;
- :mod:`~silocheck.bench.stability`: the stability maps, on the sweep engine.

:func:`run_bench` writes ``bench.json``, ``bench.csv`` and ``bench.svg`` (error against
runtime, log axes: one marker per method, and for each numerical method a curve through its
accuracy settings).
"""

from __future__ import annotations

import csv
import io
import json
import os
import platform
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from silocheck import __version__
from silocheck.bench.measure import ERROR_FLOOR, aggregate, log10_floor, measure_scene
from silocheck.bench.suite import REFERENCES, suite
from silocheck.charts.draw import MARKERS, STYLES, Plot, Series
from silocheck.plugins import Registry, load_registry

CSV_COLUMNS = ("scene", "group", "method", "accuracy", "runtime_ms", "error", "reference_exact")


def machine() -> dict[str, Any]:
    """What the figures were measured on: cores, CPU model, Python and the numeric libraries."""
    import numpy
    import scipy

    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    return {"cores": os.cpu_count(), "cpu": cpu, "python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__}


def run_bench(*, quick: bool = False, registry: Registry | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Measure every method on the suite (``quick``: the subset marked quick, fewer repeats); the bench document."""
    registry = registry if registry is not None else load_registry([])
    t0 = time.perf_counter()
    scenes, runs = [], []
    chosen = [s for s in suite() if s.quick or not quick]
    for i, bench in enumerate(chosen, start=1):
        if progress is not None:
            progress(f"[{i}/{len(chosen)}] {bench.name}")
        summary, scene_runs = measure_scene(bench, registry, quick=quick)
        scenes.append(summary)
        runs.extend(scene_runs)
    markers, curves = aggregate(runs)
    groups = list(dict.fromkeys(s["group"] for s in scenes))
    return {
        "silocheck_version": __version__,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "quick": quick,
        "seconds": time.perf_counter() - t0,
        "references": {g: REFERENCES[g] for g in groups},
        "approximate_references": [s["name"] for s in scenes if not s["reference_exact"]],
        "scenes": scenes,
        "runs": runs,
        "markers": markers,
        "curves": curves,
    }


def bench_csv(doc: dict[str, Any]) -> str:
    """One row per run: scene, group, method, accuracy (empty: the default), runtime [ms], error [-], whether the reference is exact."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r in doc["runs"]:
        writer.writerow(["" if r[c] is None else (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in CSV_COLUMNS])
    return buffer.getvalue()


def bench_plot(doc: dict[str, Any]) -> Plot:
    """Error against runtime, both log10: a marker per method (median over its scenes), a curve per numerical method through its accuracy settings."""
    series = []
    style = {m["method"]: i for i, m in enumerate(doc["markers"])}  # one colour and marker per method, shared by its curve
    for m in doc["markers"]:
        if m["error"] is None:
            continue
        colour, dash, marker = _style(style[m["method"]])
        series.append(Series([(log10_floor(m["runtime_ms"]), log10_floor(m["error"]))], m["method"], mode="markers", colour=colour, marker=marker, marker_size=4.5))
    for c in doc["curves"]:
        colour, dash, marker = _style(style.get(c["method"], 0))
        pts = [(log10_floor(p["runtime_ms"]), log10_floor(p["error"])) for p in c["points"]]
        accs = ", ".join(f"{p['accuracy']:.0e}" for p in c["points"])
        series.append(Series(pts, f"{c['method']} at [run] accuracy {accs}", mode="both", colour=colour, dash=dash or (4.0, 2.0), marker=marker, width=0.9, marker_size=2.5))
    notes = [
        "median over the suite's scenes; runtime: median of warm runs of the method alone (its own solves), this machine: "
        f"{doc['machine']['cores']} cores, {doc['machine']['cpu']}",
        f"errors below {ERROR_FLOOR:g} are drawn at {ERROR_FLOOR:g}; an error is the largest |value/reference - 1| of the compared quantities",
        *doc["references"].values(),
    ]
    if doc["approximate_references"]:
        notes.append("reference itself approximate (left out of the markers and curves): " + "; ".join(doc["approximate_references"]))
    no_ref = [m["method"] for m in doc["markers"] if m["error"] is None]
    if no_ref:
        notes.append("timed but without a reference on these scenes: " + ", ".join(no_ref))
    return Plot(
        title=f"silocheck {doc['silocheck_version']}: error against runtime{' (--quick)' if doc['quick'] else ''}",
        x_label="log10 of the runtime [ms]",
        y_label="log10 of the relative error [-]",
        series=series,
        notes=notes,
    )


def _style(i: int) -> tuple[str, tuple[float, ...], str]:
    """(colour, dash, marker) of the i-th method: the colour cycle, then the next marker shape for the next round."""
    colour, dash, _ = STYLES[i % len(STYLES)]
    return colour, dash, MARKERS[(i + i // len(STYLES)) % len(MARKERS)]


def write_bench(doc: dict[str, Any], out: Path) -> list[Path]:
    """Write bench.json, bench.csv, bench.svg and bench.pdf (the chart and the table of markers, through the report layer) into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "bench.json", out / "bench.csv", out / "bench.svg", out / "bench.pdf"]
    paths[0].write_text(json.dumps(doc, indent=1, allow_nan=False), encoding="utf-8")
    paths[1].write_text(bench_csv(doc), encoding="utf-8")
    paths[2].write_text(bench_plot(doc).to_svg(width=720.0, plot_height=380.0), encoding="utf-8")
    write_bench_pdf(doc, paths[3])
    return paths


def bench_blocks(doc: dict[str, Any]) -> list:
    """The benchmark as report blocks: the chart of error against runtime and a row per method (for a PDF, or a report section)."""
    from silocheck_reports.model import Figure, Table, Text

    rows = [
        [m["method"], m["runtime_ms"], m["error"] if m["error"] is not None else "no exact reference", m["n_scenes"], m["n_scenes_with_reference"]]
        for m in doc["markers"]
    ]
    return [
        Figure(bench_plot(doc), "Error against runtime of every method, medians over the suite; curves through the accuracy settings of the numerical methods."),
        Text(f"{len(doc['runs'])} runs on {len(doc['scenes'])} scenes in {doc['seconds']:.1f} s; machine: {doc['machine']['cores']} cores, {doc['machine']['cpu']}.", "note"),
        Table(["method", "runtime [ms]", "error [-]", "scenes", "scenes with an exact reference"], rows, caption="Median runtime and error of each method"),
    ]


def write_bench_pdf(doc: dict[str, Any], path: Path) -> None:
    """bench.pdf: the chart and the table in the calculation report's layout."""
    from silocheck_reports.pdf import write_document_pdf

    write_document_pdf(path, "silocheck benchmark: speed against accuracy", f"silocheck {doc.get('silocheck_version', '')}", bench_blocks(doc))


#: The keys a bench.json must have to go into a report (what :func:`run_bench` writes).
BENCH_KEYS = ("silocheck_version", "created", "machine", "quick", "seconds", "scenes", "runs", "markers", "curves")


def read_bench(path: str | Path, option: str = "--bench") -> dict[str, Any]:
    """A bench.json written by ``silocheck bench``, checked before a report uses it.

    Raises
    ------
    SceneError
        The file is missing, is not JSON, or is not a benchmark document (naming the option and what is wrong).
    """
    from silocheck.errors import SceneError

    p = Path(path)
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SceneError(f"{option} {p}: no such file (write one with 'silocheck bench --out DIR': DIR/bench.json)") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{option} {p}: cannot read the file ({exc})") from None
    except json.JSONDecodeError as exc:
        raise SceneError(f"{option} {p}: not JSON (line {exc.lineno}: {exc.msg}); give the bench.json of 'silocheck bench'") from None
    missing = [k for k in BENCH_KEYS if not isinstance(doc, dict) or k not in doc]
    if missing:
        raise SceneError(f"{option} {p}: not a benchmark of 'silocheck bench' (no {', '.join(missing)})")
    return doc


def bench_section(doc: dict[str, Any], order: int = 85):
    """The benchmark as a section of the design reports (``silocheck run --bench``), before the references.

    The chart shows every method of the benchmark; the table keeps the methods of the run. A
    note says when, on what and by which version the figures were measured, which references
    are themselves approximate, and that the runtimes are those of the benchmark machine.
    """
    from silocheck_reports.model import ReportSection, Table, Text

    def build(ctx) -> list:
        ran = {r.method for r in ctx.report.results if r.status != "not_applicable"}
        blocks = bench_blocks(doc)
        table = blocks[-1]
        kept = [row for row in table.rows if row[0] in ran] or list(table.rows)
        scope = "the methods of this run" if len(kept) < len(table.rows) else "every method of the benchmark"
        version = doc.get("silocheck_version", "")
        notes = [
            f"Measured by 'silocheck bench{' --quick' if doc.get('quick') else ''}' on {doc.get('created', '?')} with silocheck {version}; "
            "runtimes are those of that machine, errors are against the benchmark's references (docs/performance.md).",
        ]
        if version and version != __version__:
            notes.append(f"The benchmark is of silocheck {version}; this report is of silocheck {__version__}: run 'silocheck bench' again.")
        if doc.get("approximate_references"):
            notes.append("References that are themselves approximate: " + "; ".join(doc["approximate_references"]) + ".")
        return [
            *blocks[:-1],
            *(Text(n, "note") for n in notes),
            Table(table.header, kept, caption=f"Median runtime and error, {scope}", sheet="benchmark"),
        ]

    return ReportSection("benchmark", "Speed against accuracy of the methods", order, build)
