"""`t2a plugins`: every backend, its kind and where it came from."""

from __future__ import annotations

import argparse
import json
from typing import Any

from t2a.plugins import KINDS, list_backends


def add_parser(sub: Any) -> None:
    """Register the `plugins` command."""
    p = sub.add_parser("plugins", help="list every backend: kind, name, origin")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--kind", choices=list(KINDS))
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) of registered backends."""
    backends = list_backends(args.kind)
    if args.json:
        print(json.dumps([b.as_dict() for b in backends], indent=2))
        return 0
    if not backends:
        print("no backends registered")
        return 0
    rows = [("KIND", "NAME", "ORIGIN", "DESCRIPTION")] + [
        (b.kind, b.name, b.origin, b.description) for b in backends
    ]
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    for row in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[3])
    return 0
