"""What every command shares: exit codes, the common options, progress and writing output files."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from silocheck.errors import SceneError

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_NO_RESULT = 0, 1, 2, 3, 4
EXIT_INTERRUPTED = 130  #: Ctrl-C, the shell convention (128 + SIGINT)


class SilocheckArgumentParser(argparse.ArgumentParser):
    """argparse with silocheck's error line (exit code 2, the usage, then one sentence)."""

    def error(self, message: str):  # noqa: D401 - argparse's API
        self.print_usage(sys.stderr)
        self.exit(2, f"silocheck: error: {message}\n")


def common_options(nested: bool = False) -> argparse.ArgumentParser:
    """The options every command takes (--plugins-dir, --debug, --db).

    ``nested``: for the actions of a command (``materials list``), which take the same options
    again: their defaults are left out, so that an option given before the action
    (``materials --db X list``) is not reset by the action's default.
    """
    p = argparse.ArgumentParser(add_help=False)
    unset = {"default": argparse.SUPPRESS} if nested else {}
    p.add_argument(
        "--plugins-dir", action="append", metavar="DIR", help="load every *.py file in DIR as a plugin (repeatable)", **(unset or {"default": []})
    )
    p.add_argument("--debug", action="store_true", help="show a traceback on internal errors", **unset)
    p.add_argument(
        "--db",
        metavar="DB",
        help="the user store of imported materials (SQLite; the same as SILOCHECK_DB=DB; default ~/.local/share/silocheck/materials.db)",
        **unset,
    )
    return p


def progress_printer(mode: str):
    """A progress callback printing '[i/n] what' to stderr, or None (auto: only on a terminal)."""
    if mode == "never" or (mode == "auto" and not sys.stderr.isatty()):
        return None

    def show(i: int, n: int, what: str) -> None:
        print(f"[{i}/{n}] {what}", file=sys.stderr, flush=True)

    return show


def output_path(raw: str, suffixes: tuple[str, ...], option: str = "--output", example: str = "chart") -> Path:
    """Check an output file name before any work is done: its suffix, its folder, not a folder itself."""
    path = Path(raw)
    if path.is_dir():
        raise SceneError(f"{option} {raw} is a folder: give a file name inside it, e.g. {path / (example + suffixes[0])}")
    if path.suffix.lower() not in suffixes:
        raise SceneError(f"{option} {raw} must end in {', '.join(suffixes[:-1])}{' or ' if len(suffixes) > 1 else ''}{suffixes[-1]}")
    if not path.parent.is_dir():
        raise SceneError(f"{option} {raw}: the folder {path.parent} does not exist (create it first)")
    return path


def write_text(path: Path, text: str, option: str = "--output") -> None:
    """Write an output file; an OS error is one sentence naming the file."""
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise SceneError(f"{option} {path}: cannot write the file ({exc.strerror or exc})") from None


def write_or_print(text: str, output: str | None, suffix: str, example: str, wrote: str = "") -> None:
    """Write ``text`` to ``output`` (checked like any output file) and say so, or print it to standard output."""
    if output:
        path = output_path(output, (suffix,), "--output", example=example)
        write_text(path, text)
        print(f"wrote {path}{': ' + wrote if wrote else ''}")
    else:
        sys.stdout.write(text)


def add_bench_option(p: argparse.ArgumentParser) -> None:
    """``--bench BENCH.json`` of the commands that write reports (run, report)."""
    p.add_argument(
        "--bench",
        metavar="BENCH.json",
        help="also put the speed-against-accuracy chart of a benchmark in the reports (the bench.json of 'silocheck bench --out DIR'; "
        "a section before the references, and a sheet 'benchmark' in the workbook)",
    )


def bench_sections(args) -> list:
    """The report section ``--bench`` asks for (empty without it); the file is read and checked before any work."""
    if args.bench is None:
        return []
    if not (args.pdf or args.xlsx):
        raise SceneError(f"--bench {args.bench} goes into the reports: give --pdf FILE and/or --xlsx FILE with it")
    from silocheck.bench import bench_section, read_bench

    return [bench_section(read_bench(args.bench))]
