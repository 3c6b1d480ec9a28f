"""``silocheck methods``: the loaded methods, which apply to a scene and why not, and what each gives."""

from __future__ import annotations

import json

from silocheck.cli.common import EXIT_OK, common_options
from silocheck.plugins import load_registry
from silocheck.runner import applicability
from silocheck.scene_io import load_scene


def add_parser(sub) -> None:
    """Add the ``methods`` command."""
    p = sub.add_parser(
        "methods",
        parents=[common_options()],
        help="list the methods; with --scene which apply and why not; with --outputs what each gives",
        description="List the loaded methods with their confidence tag and plugin.",
    )
    p.add_argument("--scene", metavar="SCENE", help="show applicability to this scene, with reasons")
    p.add_argument("--outputs", action="store_true", help="list every value and profile each method declares, with symbol, unit and meaning")
    p.add_argument("--markdown", action="store_true", help="with --outputs: print the tables of docs/results.md instead")
    p.add_argument("--json", action="store_true", help="print the methods (with --scene: whether each applies; with --outputs: what each gives) as JSON")
    p.set_defaults(main=main)


#: The marker lines between which docs/results.md holds the generated tables.
BEGIN, END = "<!-- begin generated: silocheck methods --outputs --markdown -->", "<!-- end generated -->"


def outputs_markdown(methods) -> str:
    """The declared outputs of every method as Markdown tables (the generated part of docs/results.md)."""
    lines = [BEGIN, ""]
    for method in methods:
        lines += [f"### {method.id}", "", f"{method.title}.", "", "| name | unit | symbol | meaning | reference |", "|---|---|---|---|---|"]
        for o in method.outputs:
            name = f"`{o.name}`" + (" (profile)" if o.profile else "")
            unit = f"{o.unit} against {o.x} [{o.x_unit}]" if o.profile else o.unit
            cells = [name, unit, o.symbol, o.description, o.reference]
            lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
        lines.append("")
    lines.append(END)
    return "\n".join(lines) + "\n"


def main(args) -> int:
    """Print one line per method (and its outputs or its applicability)."""
    registry = load_registry(args.plugins_dir)
    if args.markdown:
        print(outputs_markdown(registry.methods.values()), end="")
        return EXIT_OK
    scene = load_scene(args.scene, registry.materials) if args.scene else None
    if args.json:
        doc = []
        for method in registry.methods.values():
            item = {
                "id": method.id,
                "title": method.title,
                "confidence": method.confidence,
                "plugin": registry.method_plugins.get(method.id, "?"),
                "applies_to": method.applicability.describe(),
                "references": list(method.references),
            }
            if scene is not None:
                reason = applicability(method, scene)
                item["applies"], item["why_not"] = reason is None, reason
            if args.outputs:
                item["outputs"] = [
                    {"name": o.name, "profile": o.profile, "unit": o.unit, "symbol": o.symbol, "meaning": o.description, "reference": o.reference}
                    for o in method.outputs
                ]
            doc.append(item)
        print(json.dumps(doc, indent=1, ensure_ascii=False))
        return EXIT_OK
    for method in registry.methods.values():
        owner = registry.method_plugins.get(method.id, "?")
        print(f"{method.id:18} {method.title}  [{method.confidence}; plugin {owner}]")
        if scene is None:
            print(f"{'':18} applies to: {method.applicability.describe()}")
        else:
            reason = applicability(method, scene)
            print(f"{'':18} {'applies' if reason is None else 'does not apply: ' + reason}")
        if args.outputs:
            for o in method.outputs:
                unit = o.unit if not o.profile else f"{o.unit} against {o.x} [{o.x_unit}]"
                print(f"{'':20} {o.name:34} {o.symbol:14} {unit:24} {o.description}")
    return EXIT_OK
