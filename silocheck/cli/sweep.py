"""``silocheck sweep SPEC.toml``: a parametric study, one scene per combination of the axes (docs/sweeps.md)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from silocheck.cli.common import EXIT_INTERRUPTED, EXIT_OK, common_options
from silocheck.errors import SceneError
from silocheck.plugins import load_registry

#: The executors (silocheck.sweep.engine.EXECUTORS; the engine is imported only when the command runs, to keep --help fast).
EXECUTORS = ("local", "serial", "dask")

EPILOG = """\
examples:
  silocheck sweep examples/sweeps/hopper_alpha_phiw.toml                 a local pool, one worker per core
  silocheck sweep study.toml --out results --chart jenike.status         the tables and a map of jenike's status
  silocheck sweep study.toml --executor dask --scheduler tcp://head:8786 on a running Dask cluster
  silocheck sweep study.toml --json > table.json                         the table as JSON on standard output

The spec (TOML) names the base scene, the axes (values = [...] or start/stop/step, over any
dotted scene field in scene-file units), mode = "product" or "zip", the methods and the values
to collect; see docs/sweeps.md. Every scene is validated before anything runs.

exit codes: 0 the sweep ran (scenes whose methods failed are rows with the reason), 2 bad spec
or bad scene, 130 interrupted (the finished rows are written).
"""


def add_parser(sub) -> None:
    """Add the ``sweep`` command."""
    p = sub.add_parser(
        "sweep",
        parents=[common_options()],
        help="run a parametric study: one scene per combination of the axes of a sweep spec",
        description="Run every scene of a sweep spec and write the table (CSV, xlsx) and its chart (SVG).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", metavar="SPEC", help="sweep spec (TOML): base scene, [[axes]], collect, [chart]; see docs/sweeps.md")
    p.add_argument(
        "--executor",
        choices=EXECUTORS,
        default="local",
        help="where the scenes run: local (a pool of --workers processes, default), serial (this process, one scene after another) "
        "or dask (Dask distributed, pip install 'silocheck[dask]'; --scheduler, or a LocalCluster on this machine)",
    )
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes of the local pool, or of the Dask LocalCluster when no --scheduler is given (default: the core count, os.cpu_count())",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (with --executor dask; its workers need silocheck installed, "
        "and the same --plugins-dir paths; an unreachable address is an error after Dask's connect timeout, "
        "30 s unless DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT says otherwise, e.g. =5s)",
    )
    p.add_argument("--out", metavar="DIR", help="folder for sweep.csv, sweep.xlsx and sweep.svg (created if missing; default: SPEC's name + '-sweep' here)")
    p.add_argument("--json", action="store_true", help="also print the table as JSON on standard output (columns, units, rows)")
    p.add_argument(
        "--chart",
        metavar="VALUE",
        help="chart this collected value instead of the spec's [chart] value, e.g. jenike.values.flow_factor or jenike.status (a map of "
        "ok / not applicable / failed); over the first axis, as a map when there are two",
    )
    p.add_argument("--progress", choices=("auto", "always", "never"), default="auto", help="show scenes done, rate and time left on stderr (auto: when stderr is a terminal)")
    p.add_argument(
        "--no-share",
        action="store_true",
        help="run every scene on its own, without the families of mass-flow limits and radial fields shared between scenes (slower; to check or measure the sharing)",
    )
    p.set_defaults(main=main)


def main(args) -> int:
    """Validate the spec and every scene, run them, write the tables and the chart."""
    from silocheck.sweep import prepare, read_spec, run_sweep, sweep_plot
    from silocheck.sweep.engine import progress_line
    from silocheck.sweep.spec import parse_collect

    if args.workers is not None and args.workers < 1:
        raise SceneError(f"--workers {args.workers}: give at least 1 worker process")
    if args.scheduler and args.executor != "dask":
        raise SceneError("--scheduler is the address of a Dask scheduler: give it with --executor dask")
    spec = read_spec(args.spec)
    registry = load_registry(args.plugins_dir)
    chart_value = args.chart or (spec.chart.value if spec.chart else None)
    if args.chart:
        parse_collect(args.chart, registry, "--chart")
        spec = spec.model_copy(update={"collect": [*spec.collect, args.chart] if args.chart not in spec.collect else spec.collect})
    out = Path(args.out) if args.out else Path.cwd() / f"{Path(args.spec).stem}-sweep"
    if out.exists() and not out.is_dir():
        raise SceneError(f"--out {out} is a file: give a folder")
    entries = prepare(spec, registry)  # every scene is validated before anything runs
    show = args.progress == "always" or (args.progress == "auto" and sys.stderr.isatty())
    started = time.perf_counter()

    def progress(done: int, total: int) -> None:
        end = "\n" if done == total or not sys.stderr.isatty() else "\r"
        print(progress_line(done, total, started), file=sys.stderr, end=end, flush=True)

    table = run_sweep(
        spec,
        registry=registry,
        executor=args.executor,
        workers=args.workers,
        scheduler=args.scheduler,
        plugins_dir=args.plugins_dir,
        db=args.db,
        share=not args.no_share,
        progress=progress if show else None,
        entries=entries,
    )
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SceneError(f"--out {out}: cannot create the folder ({exc.strerror or exc})") from None
    paths = table.write(out)
    if chart_value:
        c = spec.chart
        plot = sweep_plot(table, chart_value, c.x if c else None, c.y if c else None, c.series if c else None)
        svg = out / "sweep.svg"
        svg.write_text(plot.to_svg(), encoding="utf-8")
        paths.append(svg)
    tell = sys.stderr if args.json else sys.stdout
    if args.json:
        print(table.json_text())
    for path in paths:
        print(f"wrote {path}", file=tell)
    if table.interrupted:
        print(f"silocheck: interrupted: {len(table.rows)} of {table.n_scenes} scenes finished; their rows are written", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"{len(table.rows)} scenes in {table.seconds:.1f} s ({args.executor})", file=tell)
    return EXIT_OK
