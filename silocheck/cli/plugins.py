"""``silocheck plugins``: the loaded plugins, where each came from, its version and hooks."""

from __future__ import annotations

import json

from silocheck.cli.common import EXIT_OK, common_options
from silocheck.plugins import make_plugin_manager


def add_parser(sub) -> None:
    """Add the ``plugins`` command."""
    p = sub.add_parser("plugins", parents=[common_options()], help="list loaded plugins with their versions and hooks")
    p.add_argument("--json", action="store_true", help="print the plugins as JSON")
    p.set_defaults(main=main)


def main(args) -> int:
    """Print each plugin (blocked ones say so)."""
    host = make_plugin_manager(args.plugins_dir)
    if args.json:
        doc = [
            {"name": i.name, "version": i.version, "origin": i.origin, "location": i.location, "hooks": list(i.hooks), "blocked": bool(i.blocked)}
            for i in host.infos()
        ]
        print(json.dumps(doc, indent=1, ensure_ascii=False))
        return EXIT_OK
    for info in host.infos():
        state = "  BLOCKED (SILOCHECK_DISABLE)" if info.blocked else ""
        print(f"{info.name:40} {info.version:10} {info.origin}{state}")
        print(f"{'':40} from: {info.location}")
        print(f"{'':40} hooks: {', '.join(info.hooks) or '(none)'}")
    return EXIT_OK
