"""``crane-sim presets``: list the shipped configurations, or write one out to edit."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..core.errors import InputError


def command(args: argparse.Namespace) -> int:
    from ..vehicles import load_config, preset_summary, write_config

    if args.write:
        name, path = args.write
        if Path(path).exists() and not args.force:
            raise InputError("presets --write", path, "a path that does not exist yet (or add --force)")
        write_config(load_config(name), path)
        print(f"wrote {name} to {path}")
        return 0
    rows = preset_summary()
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    w = max(len(r["name"]) for r in rows)
    print(f"{'name':<{w}}  {'carrier':<9} {'dolly':<11} {'boom':<12} description")
    for r in rows:
        print(f"{r['name']:<{w}}  {r['carrier']:<9} {r['dolly']!s:<11} {r['boom']!s:<12} {r.get('description', '')}")
    return 0
