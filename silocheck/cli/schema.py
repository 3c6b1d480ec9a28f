"""``silocheck schema``: the JSON Schema of scene files, for editors that validate and complete TOML."""

from __future__ import annotations

import argparse
import json
from typing import Any

from silocheck.cli.common import EXIT_OK, common_options, write_or_print

EPILOG = """\
examples:
  silocheck schema -o silocheck-scene.schema.json
  then, in VS Code with the 'Even Better TOML' extension (taplo), put this first line in a scene:
    #:schema ./silocheck-scene.schema.json
  or associate every *.toml of a folder in settings.json (docs/scenes.md, "Editors").
"""

#: Fields silocheck writes itself (provenance, the scene's own path), left out of the schema users write against.
_INTERNAL = {"source_path", "provenance", "normal_stress_range"}


def scene_schema() -> dict[str, Any]:
    """The JSON Schema of a scene file (display units, as written in TOML), from the pydantic models."""
    from silocheck.models.scene import Scene

    schema = Scene.model_json_schema(mode="validation")
    for model in [schema, *schema.get("$defs", {}).values()]:
        props = model.get("properties", {})
        for name in _INTERNAL & set(props):
            del props[name]
        if "required" in model:
            model["required"] = [r for r in model["required"] if r not in _INTERNAL]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://silocheck.invalid/schema/scene.json",
        "title": "silocheck scene file",
        "description": "One design question: [material], [wall], [bunker] and/or [hopper] or [retaining_wall], [loads], [checks], "
        "[options.METHOD], [run], [project]. Bare numbers are in the unit each description names (x-unit); a string carries its own unit.",
        **{k: v for k, v in schema.items() if k not in ("title", "description")},
    }


def add_parser(sub) -> None:
    """Add the ``schema`` command."""
    p = sub.add_parser(
        "schema",
        parents=[common_options()],
        help="write the JSON Schema of scene files (for editor validation and completion)",
        description="Write the JSON Schema of scene files, generated from silocheck's models: field names, types, units (x-unit) and descriptions.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("-o", "--output", metavar="FILE.json", help="write to this file (default: standard output)")
    p.set_defaults(main=main)


def main(args) -> int:
    """Print or write the schema."""
    write_or_print(json.dumps(scene_schema(), indent=1, ensure_ascii=False) + "\n", args.output, ".json", "silocheck-scene.schema")
    return EXIT_OK
