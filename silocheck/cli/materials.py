"""``silocheck materials``: the material library, and the user store of imported test data.

- ``list`` and ``show NAME`` read every material source (the curated library and the store);
- ``template OUT.xlsx`` writes an empty lab workbook (docs/excel-format.md);
- ``import FILE`` reads a workbook, reduces it and keeps it as a new version in the store;
- ``export NAME`` writes one stored version as a reviewable JSON document.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import textwrap
from pathlib import Path

from silocheck.cli.common import EXIT_OK, common_options, output_path, write_or_print
from silocheck.materials import LibraryEntry
from silocheck.plugins import load_registry

#: Entry fields shown in the header rather than as values.
_HEADER_FIELDS = {"id", "library", "title", "source", "status", "notes", "path", "basis", "wall_surfaces", "reference"}

HELP = """\
actions:
  list                      every solid in every material source, with its priority
  show NAME [--version N]   one solid: its values, units, source and the scene values it gives;
                            for an imported material also its tests, fits and flags
  template OUT.xlsx         an empty lab workbook with instructions (docs/excel-format.md)
  import FILE.xlsx          read a lab workbook, reduce its yield loci, wall tests and density,
                            and keep everything as a new version in the user store
  export NAME [-o F.json]   one stored version as a reviewable JSON file (raw rows, fits, design values)

the user store: SILOCHECK_DB, or --db DB, else ~/.local/share/silocheck/materials.db; import
creates it; list and show work without one. A re-import of the same file is detected; a
changed file for the same material is a new version, never an overwrite. A scene names an
imported material as material.name = "coal" (the latest version) or "coal@2" (version 2).
"""


def add_parser(sub) -> None:
    """Add the ``materials`` command."""
    p = sub.add_parser(
        "materials",
        parents=[common_options()],
        help="the material library and imported test data: list | show | template | import | export",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    msub = p.add_subparsers(dest="materials_command", metavar="ACTION")
    lst = msub.add_parser("list", parents=[common_options(nested=True)], help="list every solid in every material source")
    lst.add_argument("--json", action="store_true", help="print the sources and their entries as JSON")
    show = msub.add_parser("show", parents=[common_options(nested=True)], help="show one solid with its source (NAME or library/NAME)")
    show.add_argument("name", metavar="NAME", help="a library entry ('wheat', 'en1991-4/wheat') or an imported material ('coal', 'coal@2')")
    show.add_argument("--version", type=_positive_int, metavar="N", help="a stored version of an imported material (default: the latest)")
    show.add_argument("--json", action="store_true", help="print the entry, the scene values it gives with their provenance, and (imported) its reduction as JSON")
    template = msub.add_parser("template", parents=[common_options(nested=True)], help="write an empty lab workbook with instructions")
    template.add_argument("output", metavar="OUT.xlsx", help="the workbook to write (.xlsx)")
    imp = msub.add_parser(
        "import",
        parents=[common_options(nested=True)],
        help="import a lab workbook into the user store",
        description="Read a lab workbook (docs/excel-format.md), reduce it to design properties and keep both, with the file's name and "
        "hash, as a new version of the material. Nothing is written when the workbook is rejected or with --dry-run.",
    )
    imp.add_argument("file", metavar="FILE.xlsx", help="the lab workbook (.xlsx; layout in docs/excel-format.md)")
    imp.add_argument("--json", action="store_true", help="print the reduced properties as JSON (per locus and overall)")
    imp.add_argument("--dry-run", action="store_true", help="read and reduce, print what would be stored, write nothing")
    imp.add_argument(
        "--locus-model",
        choices=("linear", "warren_spring"),
        default="linear",
        help="yield locus model: linear (default) or warren_spring (curved loci, Nedderman (1992) Eq. (6.5.8))",
    )
    imp.add_argument("--note", default="", help="a note kept with this version (e.g. the lab report number)")
    exp = msub.add_parser("export", parents=[common_options(nested=True)], help="write one stored version as a reviewable JSON file")
    exp.add_argument("name", metavar="NAME", help="an imported material ('coal', or 'coal@2' for version 2)")
    exp.add_argument("--version", type=_positive_int, metavar="N", help="the version (default: the latest)")
    exp.add_argument("-o", "--output", metavar="FILE.json", help="write to this file (default: standard output)")
    p.set_defaults(main=main)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"--version {text!r} must be a version number 1, 2, ...")
    return value


def main(args) -> int:
    """Dispatch the action (``list`` when none is given)."""
    action = args.materials_command or "list"
    return {"list": _list, "show": _show, "template": _template, "import": _import, "export": _export}[action](args)


def _store(create: bool = False):
    from silocheck.labdata.store import MaterialStore, default_store_path

    return MaterialStore(default_store_path(), create=create)


def _list(args) -> int:
    db = load_registry(args.plugins_dir).materials
    if getattr(args, "json", False):
        doc = [
            {
                "name": src.name,
                "priority": src.priority,
                "description": src.description,
                "entries": [{"id": e.qualified_id, "title": e.title, "status": e.status, "source": e.source} for e in src.entries()],
                "left_out": list(getattr(src, "problems", [])),
            }
            for src in db.sources
        ]
        print(json.dumps(doc, indent=1, ensure_ascii=False))
        return EXIT_OK
    for src in db.sources:
        entries = src.entries()
        print(f"{src.name}: {src.description} (priority {src.priority})")
        if not entries:
            print("  (none)")
        for e in entries:
            print(f"  {e.qualified_id:34} {e.title:24} {e.status}")
        for problem in getattr(src, "problems", []):
            print(f"  left out: {problem}")
    return EXIT_OK


def _show(args) -> int:
    db = load_registry(args.plugins_dir).materials
    name = f"{args.name}@{args.version}" if args.version is not None else args.name
    entry = db.get(name, field="NAME")
    if getattr(args, "json", False):
        fields, prov = entry.design_values()
        doc = {
            "entry": entry.model_dump(mode="json"),
            "scene_values": {k: {"value": v, "provenance": prov.get(k, "")} for k, v in fields.items()},
            "also_matches": [e.qualified_id for e in db.matches(args.name)[1:]],
        }
        if entry.library == "lab":
            from silocheck.labdata.reduce import reduced_to_dict

            base, _, pinned = entry.id.partition("@")
            with _store() as store:
                stored = store.get(base, int(pinned) if pinned else None, with_workbook=False)
            doc["version"] = {"version": stored.version, "file": stored.file_name, "sha256": stored.sha256, "imported_at": stored.imported_at}
            doc["reduced"] = reduced_to_dict(stored.reduced)
        print(json.dumps(doc, indent=1, ensure_ascii=False, allow_nan=False))
        return EXIT_OK
    print(f"{entry.title}  ({entry.qualified_id}, status {entry.status})")
    print(f"source: {entry.source}")
    if entry.notes:
        print(textwrap.fill(f"notes: {entry.notes}", 100, subsequent_indent="  "))
    for field, value in entry.model_dump().items():
        if field not in _HEADER_FIELDS and value is not None:
            print(f"  {field:26} {_short(value)} {LibraryEntry.unit_of(field)}")
    for surface in (entry.wall_surfaces or {}).values():
        low, high = surface.normal_stress_range
        print(
            f"  wall surface {surface.name!r}: tau_w = {surface.adhesion:.4g} kPa + sigma_w tan({surface.slope_angle:.4g} deg), "
            f"measured sigma_w {low:.3g}-{high:.3g} kPa; secant phi_w {surface.secant_angle(low):.3g} deg at {low:.3g} kPa, "
            f"{surface.secant_angle(high):.3g} deg at {high:.3g} kPa (use [wall] surface = {surface.name!r})"
        )
    fields, prov = entry.design_values()
    print("scene design values from this entry:" if fields else "this entry gives no design values (ranges only): set them in the scene")
    for field in fields:
        print(textwrap.fill(f"  {field}: {prov[field]}", 120, subsequent_indent="      "))
    if entry.library == "lab":
        base, _, pinned = entry.id.partition("@")
        _show_tests(base, int(pinned) if pinned else None)
    others = [e.qualified_id for e in db.matches(args.name)[1:]]
    if others:
        print(f"the name also matches (lower priority): {', '.join(others)}")
    if entry.path:
        print(f"file: {entry.path}")
    return EXIT_OK


def _short(value) -> str:
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_short(v)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _show_tests(name: str, version: int | None) -> None:
    """The tests of an imported version: per locus, the flow functions, the walls, the flags and the versions."""
    from silocheck.labdata.reduce import reduced_to_dict

    with _store() as store:
        stored = store.get(name, version)
        versions = store.versions(name)
    print(f"version {stored.version} of {len(versions)}: {stored.file_name} (sha256 {stored.sha256}), imported {stored.imported_at}")
    print(_tests_text(reduced_to_dict(stored.reduced), design=False))
    if len(versions) > 1:
        print("versions: " + "; ".join(f"{v.version}: {v.file_name} ({v.imported_at})" for v in versions))


def _tests_text(reduced: dict, design: bool = True) -> str:
    """The per-locus table, the fits, the design values and the flags of a reduced material (from its JSON view)."""
    lines = []
    loci = reduced.get("loci", [])
    if loci:
        lines.append("yield loci (kPa, deg):")
        lines.append(
            f"  {'test':10} {'t [h]':>5} {'sigma_1':>8} {'f_c':>7} {'ff_c':>6} {'c':>7} {'phi_lin':>7} {'delta':>6} {'phi_sf':>6}  status"
        )
        for r in loci:
            lines.append(
                f"  {str(r.get('test', '')):10} {_num(r.get('storage_time_h')):>5} {_num(r.get('sigma_1')):>8} {_num(r.get('f_c')):>7} "
                f"{_num(r.get('ff_c')):>6} {_num(r.get('cohesion')):>7} {_num(r.get('internal_friction_angle')):>7} "
                f"{_num(r.get('effective_friction_angle')):>6} {_num(r.get('steady_state_friction_angle')):>6}  {r.get('status', '')}"
                + (f": {r['reason']}" if r.get("reason") else "")
                + (f"  ({r['flowability']})" if r.get("flowability") else "")
            )
            for flag in r.get("flags", []):
                lines.append(f"      flag: {flag}")
    for ff in reduced.get("flow_functions", []):
        text = f"flow function {ff['label']}: {len(ff['points'])} points"
        if ff.get("linear"):
            lin, fit = ff["linear"], ff.get("linear_fit") or {}
            text += f"; linear f_c = {lin['slope']:.4g} sigma_1 + {lin['linear_intercept']:.4g} kPa (rms {_num(fit.get('rms'))} kPa, R^2 {_num(fit.get('r2'))})"
        if ff.get("power"):
            pw, fit = ff["power"], ff.get("power_fit") or {}
            text += f"; power f_c = {pw['power_k']:.4g} (sigma_1/1 kPa)^{pw['exponent']:.4g} kPa (rms {_num(fit.get('rms'))} kPa)"
        lines.append(text)
        lines.extend(f"      flag: {flag}" for flag in ff.get("flags", []))
    for w in reduced.get("walls", []):
        low, high = w["sigma_w_range"]
        fit = w.get("fit") or {}
        lines.append(
            f"wall {w['wall']!r}: tau_w = {w['adhesion']:.4g} kPa + sigma_w tan({w['wall_slope_angle']:.4g} deg), sigma_w {low:.3g}-{high:.3g} kPa, "
            f"{fit.get('n_points', '?')} points (rms {_num(fit.get('rms'))} kPa); secant phi_w {_num(w.get('wall_friction_angle'))} deg at {low:.3g} kPa"
        )
        lines.extend(f"      flag: {flag}" for flag in w.get("flags", []))
    comp = reduced.get("compressibility")
    if comp:
        low, high = comp["sigma_1_range"]
        lines.append(
            f"compressibility: rho_b = {comp['rho_1']:.4g} (sigma_1/1 kPa)^{comp['beta']:.4g} kg/m^3, sigma_1 {low:.3g}-{high:.3g} kPa"
        )
    values, basis = (reduced.get("design", {}) if design else {}), reduced.get("design_basis", {})
    if values:
        lines.append("design values (scene units: kPa, deg, kg/m^3):")
        for key, value in values.items():
            lines.append(textwrap.fill(f"  {key} = {_short(value)}: {basis.get(key, '')}", 120, subsequent_indent="      "))
    lines.extend(f"flag: {flag}" for flag in reduced.get("flags", []))
    return "\n".join(lines)


def _num(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, int | float):
        return f"{value:.4g}"
    return str(value)


def _template(args) -> int:
    from silocheck.labdata.workbook import write_template

    path = output_path(args.output, (".xlsx",), "OUT.xlsx", example="lab")
    write_template(path)
    print(
        f"wrote {path}: fill in the sheets (see its Instructions sheet and docs/excel-format.md), then run 'silocheck materials import {path}'"
    )
    return EXIT_OK


def _import(args) -> int:
    from silocheck.labdata.reduce import NothingToImport, reduce_workbook, reduced_to_dict, require_usable
    from silocheck.labdata.store import default_store_path
    from silocheck.labdata.workbook import read_workbook

    workbook = read_workbook(Path(args.file))
    reduced = reduce_workbook(workbook, locus_model=args.locus_model)
    require_usable(reduced, workbook.file_name)
    with _store(create=not args.dry_run) as store:
        outcome = store.import_material(workbook, reduced, dry_run=args.dry_run, **({"note": args.note} if args.note else {}))
        if outcome.status == "already imported":  # show what is stored, and refuse what would silently not be
            stored = store.get(outcome.slug, outcome.version, with_workbook=False)
            models = {lr.model for lr in stored.reduced.loci}
            if models and args.locus_model not in models:
                raise NothingToImport(
                    f"{workbook.file_name} is already imported as version {outcome.version} with the {'/'.join(sorted(models))} locus model; "
                    f"its reduction with {args.locus_model} was not stored (the store keeps one reduction per file: "
                    "change the file, e.g. add a note row on the Material sheet, to import it as a new version)"
                )
            reduced = stored.reduced
            if args.note and args.note != stored.note:
                outcome = dataclasses.replace(outcome, message=f"{outcome.message}; the note {args.note!r} was not stored")
    if args.json:
        doc = {
            "name": workbook.name,
            "file": workbook.file_name,
            "sha256": workbook.sha256,
            "store": str(default_store_path()),
            "status": outcome.status,
            "version": outcome.version,
            "dry_run": bool(args.dry_run),
            "message": outcome.message,
            **reduced_to_dict(reduced),
        }
        json.dump(doc, sys.stdout, indent=2, allow_nan=False)
        print()
        return EXIT_OK
    print(("dry run, nothing written: " if args.dry_run else "") + outcome.message)
    print(_tests_text(reduced_to_dict(reduced)))
    return EXIT_OK


def _export(args) -> int:
    from silocheck.labdata.store import export_version

    name, version = args.name, args.version
    base, at, pinned = name.rpartition("@")
    if at and pinned.strip().isdigit() and version is None:  # 'coal@2', as a scene names it
        name, version = base, int(pinned)
    name = name.split("/", 1)[1] if name.lower().startswith("lab/") else name
    with _store() as store:
        stored = store.get(name, version)
    text = json.dumps(export_version(stored), indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    write_or_print(text, args.output, ".json", "material", f"{stored.name} version {stored.version} ({stored.file_name})")
    return EXIT_OK
