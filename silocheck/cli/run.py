"""``silocheck run SCENE``: every applicable method on a scene, as a comparison table or JSON."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path

from silocheck.cli.common import (
    EXIT_CHECK_FAILED,
    EXIT_NO_RESULT,
    EXIT_OK,
    add_bench_option,
    bench_sections,
    common_options,
    output_path,
    progress_printer,
    write_text,
)
from silocheck.cli.text import render
from silocheck.errors import SceneError
from silocheck.models.scene import MAX_TIME_LIMIT
from silocheck.plugins import load_registry
from silocheck.runner import applicability, run_scene
from silocheck.scene_io import load_scene, read_scene_stream
from silocheck.units import in_units, parse_quantity, writes_imperial

EPILOG = """\
examples:
  silocheck run examples/wheat_bunker.toml
  silocheck run examples/coal_bin.toml --pdf coal_bin.pdf --xlsx coal_bin.xlsx
  silocheck run examples/wheat_bin.toml --methods walker_hopper,jenike
  silocheck run examples/coal_bin.toml --detail            every value, and why each other method does not apply
  silocheck run examples/coal_bin.toml --units imperial    psf, ft, lbf/ft, pcf
  silocheck run examples/coal_hopper.toml --json > run.json     (then: silocheck report run.json --pdf r.pdf)
  generate_scene | silocheck run -                             the scene from standard input

exit codes: 0 every check passes (or none is given), 1 a check failed or could not be
evaluated, 2 bad input, 4 no method produced a result (none applies, or every one failed).
"""


def add_parser(sub) -> None:
    """Add the ``run`` command."""
    p = sub.add_parser(
        "run",
        parents=[common_options()],
        help="run every applicable method on a scene",
        description="Run every method that applies to SCENE and compare them side by side; evaluate the scene's [checks].",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("scene", metavar="SCENE", help="scene file (TOML, UTF-8), or - to read it from standard input; see docs/scenes.md")
    p.add_argument("--json", action="store_true", help="print the results as JSON instead of a table (docs/results.md)")
    p.add_argument("--methods", metavar="IDS", help="comma-separated method ids to run (default: all that apply)")
    p.add_argument("--progress", choices=("auto", "always", "never"), default="auto", help="show progress on stderr (auto: when stderr is a terminal)")
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="SECONDS",
        help=f"time limit of each method [s] (default: the scene's [run] time_limit, 60 s); at most {MAX_TIME_LIMIT:g}",
    )
    p.add_argument(
        "--table",
        choices=("depth",),
        help="depth: print every method's wall normal, wall shear and vertical stress at round depths (see --step) after the summary",
    )
    p.add_argument(
        "--step", metavar="LENGTH", help="depth step of --table depth and --csv, e.g. 1, 0.5, '500 mm' or '5 ft' (default 1 m; 5 ft with imperial units)"
    )
    p.add_argument("--csv", metavar="FILE", help="also write the stresses at round depths (--step) to FILE.csv: depth, depth_unit, side, method, quantity, value, unit")
    p.add_argument("--detail", action="store_true", help="also print every internal value of every method, its basis and why each other method does not apply")
    p.add_argument(
        "--units",
        choices=("auto", "kpa", "si", "imperial"),
        default="auto",
        help=(
            "display units of the terminal output, the depth table and --csv: kpa (kPa, m, kN/m, kN/m^3), si (Pa, m, N/m, N/m^3) or "
            "imperial (psf, ft, lbf/ft, pcf, kip); auto (default): imperial when the scene file writes a quantity in US units "
            "('40 ft', '250 psf'), else kpa. JSON and the reports stay in kPa and m"
        ),
    )
    p.add_argument("--pdf", metavar="FILE", help="also write the PDF calculation report (A4) to FILE")
    p.add_argument("--xlsx", metavar="FILE", help="also write the Excel workbook to FILE")
    add_bench_option(p)
    p.add_argument(
        "--charts",
        choices=("auto", "yes", "no"),
        default="auto",
        help="keep chart data (Jenike chart at the scene's delta, flow function) in the results for reports (auto: with --json, --pdf or --xlsx)",
    )
    p.set_defaults(main=main)


def main(args) -> int:
    """Run the scene and print the table or the JSON."""
    if args.time_limit is not None and not (math.isfinite(args.time_limit) and 0.0 < args.time_limit <= MAX_TIME_LIMIT):
        raise SceneError(f"--time-limit {args.time_limit:g} is out of range: it must be > 0 and <= {MAX_TIME_LIMIT:g} s")
    methods = args.methods.split(",") if args.methods is not None else None
    registry = load_registry(args.plugins_dir)
    scene = read_scene_stream(sys.stdin.buffer, registry.materials) if args.scene == "-" else load_scene(args.scene, registry.materials)
    for method_id in methods or ():  # a method asked for by name that cannot run here is a mistake in the command, not a result
        method = registry.methods.get(method_id.strip())
        reason = applicability(method, scene) if method is not None else None
        if reason is not None:
            raise SceneError(f"--methods {method_id.strip()}: {method_id.strip()} does not apply to this scene: {reason}")
    charts = args.charts == "yes" or (args.charts == "auto" and (args.json or args.pdf or args.xlsx))
    for option, target, suffix in (("--pdf", args.pdf, ".pdf"), ("--xlsx", args.xlsx, ".xlsx"), ("--csv", args.csv, ".csv")):  # before the work
        if target is not None:
            output_path(target, (suffix,), option, example="report")
    bench = bench_sections(args)  # before the work, like the output paths
    units = args.units if args.units != "auto" else ("imperial" if _scene_writes_imperial(args.scene) else "kpa")
    step = parse_quantity(args.step or ("5 ft" if units == "imperial" else "1 m"), "length", "--step") if (args.table or args.csv) else None
    report = run_scene(scene, registry, methods=methods, progress=progress_printer(args.progress), charts=charts, time_limit=args.time_limit)
    if args.json:
        print(json.dumps(report.model_dump(mode="json"), indent=1, allow_nan=False))
    else:
        print(render(report, detail=args.detail, units=units))
        if args.table == "depth":
            print()
            print(depth_table_text(rows_in_units(report.depth_rows(step), units)))
    if args.csv:
        write_depth_csv(Path(args.csv), rows_in_units(report.depth_rows(step), units))
        print(f"wrote {args.csv}", file=sys.stderr if args.json else sys.stdout)
    if args.pdf or args.xlsx:
        from silocheck_reports import write_reports

        for path in write_reports(report, list(registry.report_sections.values()) + bench, pdf=args.pdf, xlsx=args.xlsx):
            print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    if not report.has_results:
        return EXIT_NO_RESULT
    return EXIT_CHECK_FAILED if report.failed_checks else EXIT_OK


def _scene_writes_imperial(scene: str) -> bool:
    """Whether the scene file gives a quantity in US units (``--units auto``); a scene from standard input counts as not."""
    if scene == "-":
        return False
    try:
        return writes_imperial(Path(scene).read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return False


def rows_in_units(rows: list[dict], units: str) -> list[dict]:
    """Depth rows with the depth and the value in a display-unit system (:data:`silocheck.units.UNIT_SYSTEMS`)."""
    out = []
    for r in rows:
        value, unit = in_units(r["value"], r["unit"], units)
        depth, depth_unit = in_units(r["depth"], "m", units)
        out.append({**r, "depth": depth, "depth_unit": depth_unit, "value": value, "unit": unit})
    return out


def depth_table_text(rows: list[dict]) -> str:
    """One block per quantity: a row per depth (and side, at a transition), a column per method."""
    if not rows:
        return "no depth profiles to tabulate"
    blocks = []
    for quantity in dict.fromkeys(r["quantity"] for r in rows):
        mine = [r for r in rows if r["quantity"] == quantity]
        methods = list(dict.fromkeys(r["method"] for r in mine))
        unit = mine[0]["unit"]
        keys = list(dict.fromkeys((r["depth"], r["side"]) for r in mine))
        at = {(r["depth"], r["side"], r["method"]): r["value"] for r in mine}
        widths = [max(len(m), 8) for m in methods]
        lines = [f"{quantity} [{unit}] at round depths", f"{'depth [' + mine[0].get('depth_unit', 'm') + ']':>9} {'':5} " + " ".join(f"{m:>{w}}" for m, w in zip(methods, widths, strict=True))]
        for depth, side in keys:
            cells = [f"{at[(depth, side, m)]:>{w}.4g}" if (depth, side, m) in at else f"{'-':>{w}}" for m, w in zip(methods, widths, strict=True)]
            lines.append(f"{depth:>9.4g} {side:5} " + " ".join(cells))
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks)


def write_depth_csv(path: Path, rows: list[dict]) -> None:
    """The depth rows as CSV (comma-separated, a header row; depths in depth_unit, values in unit)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=["depth", "depth_unit", "side", "method", "quantity", "value", "unit"], lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({**r, "depth": f"{r['depth']:.6g}", "value": f"{r['value']:.6g}"})
    write_text(path, buffer.getvalue(), "--csv")
