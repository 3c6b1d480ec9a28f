"""``silocheck chart jenike | flow-function``: design charts as SVG, JSON or CSV."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

from silocheck.cli.common import EXIT_BAD_INPUT, EXIT_NO_RESULT, EXIT_OK, common_options, output_path, progress_printer, write_text
from silocheck.errors import SceneError
from silocheck.plugins import load_registry
from silocheck.runner import method_options, run_scene, validate_scene_against
from silocheck.scene_io import load_scene

EPILOG = """\
exit codes: 0 written, 2 bad input, 4 the chart has no flow factor anywhere (written, and the reason printed)

examples:
  silocheck chart jenike --delta 45 --output jenike45.svg
  silocheck chart jenike --delta 50 --shape wedge --output wedge50.csv
  silocheck chart flow-function examples/coal_hopper.toml --output ff.svg
"""

#: Grid steps of a Jenike chart [deg]: 0.25 deg is 32 000 points and about 6 s for a cone; finer
#: grids cost time in proportion and add nothing a chart can show.
STEP_RANGE = (0.25, 10.0)
#: Largest number of (phi_w, alpha) points of one chart.
MAX_CHART_POINTS = 40_000


def add_parser(sub) -> None:
    """Add the ``chart`` command and its two charts."""
    p = sub.add_parser(
        "chart",
        parents=[common_options()],
        help="Jenike design charts and the flow-function plot (SVG, JSON or CSV)",
        description="Draw design charts computed from the radial stress field for the actual delta, instead of reading Jenike's charts by eye.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.set_defaults(main=lambda args: _help(p))
    csub = p.add_subparsers(dest="chart_command", metavar="CHART")
    jen = csub.add_parser("jenike", parents=[common_options(nested=True)], help="mass-flow boundary (phi_w against alpha) and ff contours for one delta")
    jen.add_argument("--delta", type=float, required=True, help="effective angle of internal friction delta [deg], 0 < delta < 90")
    jen.add_argument("--shape", choices=("conical", "wedge"), default="conical", help="hopper shape (default conical)")
    jen.add_argument("--phi-w-max", type=float, default=40.0, help="largest wall friction angle phi_w [deg] (default 40, capped below delta)")
    jen.add_argument("--alpha-max", type=float, default=50.0, help="largest hopper half-angle alpha [deg] (default 50)")
    jen.add_argument("--step", type=float, default=1.0, help=f"grid step of phi_w and alpha [deg], {STEP_RANGE[0]:g} to {STEP_RANGE[1]:g} (default 1; 0.25 takes about 6 s)")
    jen.add_argument("--levels", default=None, help="comma-separated ff contour levels, each > 1 (default 1.1,1.2,...,2.5)")
    jen.add_argument("--progress", choices=("auto", "always", "never"), default="auto", help="say on stderr what is being computed (auto: on a terminal)")
    jen.add_argument("--output", "-o", required=True, help="file to write: .svg (drawing), .json or .csv (data)")
    jen.set_defaults(main=_jenike)
    ffc = csub.add_parser("flow-function", parents=[common_options(nested=True)], help="the scene's flow function with sigma_1/ff and the critical point")
    ffc.add_argument("scene", metavar="SCENE", help="scene file with material.flow_function and a [hopper]")
    ffc.add_argument("--flow-factor", type=float, default=None, help="flow factor ff to draw [-], > 1 and <= 10 (default: the scene's, from the flow methods)")
    ffc.add_argument("--output", "-o", required=True, help="file to write: .svg or .json")
    ffc.set_defaults(main=_flow_function)


def _help(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    print("\nsilocheck: error: name a chart: jenike or flow-function", file=sys.stderr)
    return EXIT_BAD_INPUT


def _angle(option: str, value: float, low: float, high: float, low_open: bool = True) -> float:
    ok = math.isfinite(value) and (value > low if low_open else value >= low) and value < high
    if not ok:
        raise SceneError(f"{option} {value:g} is out of range: it must lie {'strictly ' if low_open else ''}between {low:g} and {high:g} deg")
    return value


def _jenike(args) -> int:
    from silocheck.charts.data import DEFAULT_FF_LEVELS, jenike_chart  # scipy: only when a chart is drawn
    from silocheck.charts.svg import jenike_chart_svg

    out = output_path(args.output, (".svg", ".json", ".csv"))
    delta = _angle("--delta", args.delta, 0.0, 90.0)
    phi_w_max = _angle("--phi-w-max", args.phi_w_max, 0.0, 90.0, low_open=False)
    alpha_max = _angle("--alpha-max", args.alpha_max, 0.0, 90.0)
    if not (math.isfinite(args.step) and STEP_RANGE[0] <= args.step <= STEP_RANGE[1]):
        raise SceneError(f"--step {args.step:g} is out of range: the grid step must lie between {STEP_RANGE[0]:g} and {STEP_RANGE[1]:g} deg")
    if args.step > alpha_max:
        raise SceneError(f"--step {args.step:g} deg is larger than --alpha-max {alpha_max:g} deg: the chart would have no half-angle")
    points = (math.floor(min(phi_w_max, delta) / args.step) + 1) * math.floor(alpha_max / args.step)
    if points > MAX_CHART_POINTS:
        raise SceneError(f"the chart would have {points} points (more than {MAX_CHART_POINTS}): use a larger --step")
    try:
        levels = tuple(float(v) for v in args.levels.split(",")) if args.levels else DEFAULT_FF_LEVELS
    except ValueError:
        raise SceneError(f"--levels {args.levels!r} must be comma-separated numbers, e.g. 1.2,1.4,1.6") from None
    if not levels or not all(math.isfinite(v) and v > 1.0 for v in levels):
        raise SceneError(f"--levels {args.levels!r}: every ff level must be a number above 1")
    show = progress_printer(args.progress)
    start = time.perf_counter()
    if show:
        show(1, 1, f"radial stress fields for {points} (phi_w, alpha) points and the mass-flow limit, delta = {delta:g} deg ...")
    chart = jenike_chart(delta, args.shape, phi_w_max, alpha_max, args.step, levels)
    if show:
        print(f"      done in {time.perf_counter() - start:.1f} s", file=sys.stderr)
    if out.suffix.lower() == ".svg":
        empty = chart.empty_reason()
        if empty is not None:  # no file: a drawing with axes only would look like a chart
            print(f"silocheck: no mass-flow boundary and no ff contour, nothing to draw: {empty}", file=sys.stderr)
            return EXIT_NO_RESULT
    text = {".svg": jenike_chart_svg, ".json": lambda c: json.dumps(c.to_dict(), indent=1, allow_nan=False), ".csv": lambda c: c.to_csv()}[out.suffix.lower()](chart)
    write_text(out, text)
    print(f"wrote {out}")
    failed = [why for why in chart.unavailable.values() if why.startswith("failed")]
    if failed:
        print(f"silocheck: warning: {len(failed)} chart points have no flow factor because the solver failed there (e.g. {failed[0]})", file=sys.stderr)
    if not any(v is not None for row in chart.ff for v in row):
        why = "; ".join(sorted(set(chart.unavailable.values())))[:300] or "no radial field"
        print(f"silocheck: no flow factor anywhere on this chart: {why}", file=sys.stderr)
        return EXIT_NO_RESULT
    return EXIT_OK


def _flow_function(args) -> int:
    from silocheck.charts.data import FlowFunctionChart, flow_function_chart
    from silocheck.charts.svg import flow_function_svg

    out = output_path(args.output, (".svg", ".json"))
    registry = load_registry(args.plugins_dir)
    scene = load_scene(args.scene, registry.materials)
    if not scene.material.flow_function:
        raise SceneError(f"{args.scene} has no material.flow_function to plot")
    if args.flow_factor is not None:
        if not (math.isfinite(args.flow_factor) and 1.0 < args.flow_factor <= 10.0):
            raise SceneError(f"--flow-factor {args.flow_factor:g} is out of range: a flow factor must be > 1 and <= 10 (typically 1.1-2.5)")
        model = _flow_function_model(scene, registry)
        functions = {"instantaneous": scene.material.flow_function, **(scene.material.time_flow_functions or {})}
        data = flow_function_chart(functions, args.flow_factor, model).to_dict()
        annotations = _critical_point_lines(data)
    else:
        makers = [m.id for m in registry.methods.values() if "flow_function" in m.charts]
        report = run_scene(scene, registry, methods=makers, charts=True) if makers else None
        data = next((r.charts["flow_function"] for r in (report.results if report else []) if "flow_function" in r.charts), None)
        if data is None:
            raise SceneError("no method gives a flow factor for this scene (see 'silocheck run'); give --flow-factor")
        annotations = _critical_point_lines(data, next(r for r in report.results if "flow_function" in r.charts))
    text = flow_function_svg(FlowFunctionChart(**data), annotations) if out.suffix.lower() == ".svg" else json.dumps(data, indent=1, allow_nan=False)
    write_text(out, text)
    print(f"wrote {out}")
    return EXIT_OK


def _flow_function_model(scene, registry) -> str:
    """The scene's ``options.jenike.flow_function_model``, checked as ``silocheck run`` checks it (SceneError naming the option).

    A jenike method that is not loaded, or replaced by one without the option, gives the default.
    """
    validate_scene_against(scene, registry)
    jenike = registry.methods.get("jenike")
    return getattr(method_options(jenike, scene), "flow_function_model", "interpolated") if jenike is not None else "interpolated"


def _critical_point_lines(data: dict, result=None) -> list[str]:
    """What the flow-function chart prints in its box: ff, f_crit of the governing flow function and, from a method result, B_min."""
    lines = [f"ff = {data['ff']:.3g}"]
    gov = data.get("governing")
    cp = data["series"].get(gov, {}).get("critical_point") if gov else None
    if cp is not None:
        lines.append(f"f_crit = {cp[1]:.3g} kPa at σ1 = {cp[0]:.3g} kPa ({gov})")
    b_min = result.values.get("critical_outlet") if result is not None else None
    if isinstance(b_min, int | float) and math.isfinite(b_min):
        lines.append(f"B_min = {b_min:.3g} {result.units.get('critical_outlet', 'm')} ({result.method})")
    return lines
