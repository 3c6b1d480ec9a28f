"""``silocheck report RUN.json``: the PDF and Excel reports from a saved run, without running anything."""

from __future__ import annotations

import argparse
import sys

from silocheck.cli.common import EXIT_CHECK_FAILED, EXIT_NO_RESULT, EXIT_OK, add_bench_option, bench_sections, common_options, output_path
from silocheck.plugins import load_registry

EPILOG = """\
examples:
  silocheck run examples/coal_bin.toml --json > run.json
  silocheck report run.json --pdf coal_bin.pdf --xlsx coal_bin.xlsx

The report reads the results only: it never calls a method, so it is the report that
'silocheck run SCENE --pdf' writes for the same results. Installed plugins add their
report sections. Exit codes as for 'silocheck run': 0 every check passes, 1 a check failed
or could not be evaluated, 2 bad input, 4 the run had no result.
"""


def add_parser(sub) -> None:
    """Add the ``report`` command."""
    p = sub.add_parser(
        "report",
        parents=[common_options()],
        help="write the PDF and/or Excel report from a saved run (the JSON of 'silocheck run --json')",
        description="Write the PDF calculation report and/or the Excel workbook from the JSON that 'silocheck run --json' saved.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("run", metavar="RUN.json", help="the output of 'silocheck run SCENE --json'")
    p.add_argument("--pdf", metavar="FILE", help="write the PDF calculation report (A4) to FILE")
    p.add_argument("--xlsx", metavar="FILE", help="write the Excel workbook to FILE")
    add_bench_option(p)
    p.set_defaults(main=main)


def main(args) -> int:
    """Read the run result and write the reports asked for."""
    from silocheck_reports import load_run_report, write_reports

    from silocheck.errors import SceneError

    if not (args.pdf or args.xlsx):
        raise SceneError("say what to write: --pdf FILE and/or --xlsx FILE")
    for option, target, suffix in (("--pdf", args.pdf, ".pdf"), ("--xlsx", args.xlsx, ".xlsx")):
        if target is not None:
            output_path(target, (suffix,), option, example="report")
    bench = bench_sections(args)
    report = load_run_report(args.run)
    if "recorded_results" in report.hashes:
        print(f"silocheck: warning: {report.warnings[0]}", file=sys.stderr)
    registry = load_registry(args.plugins_dir)
    for path in write_reports(report, list(registry.report_sections.values()) + bench, pdf=args.pdf, xlsx=args.xlsx):
        print(f"wrote {path}")
    if not report.has_results:
        return EXIT_NO_RESULT
    return EXIT_CHECK_FAILED if report.failed_checks else EXIT_OK
