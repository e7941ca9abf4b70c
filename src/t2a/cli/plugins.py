"""`t2a plugins`: every backend, its kind and where it came from, and the broken ones."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

from t2a.plugins import KINDS, list_backends, list_broken


def add_parser(sub: Any) -> None:
    """Register the `plugins` command."""
    p = sub.add_parser("plugins", help="list every backend: kind, name, origin; and broken plugins")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--kind", choices=list(KINDS))
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) of registered backends, then the broken plugins and why.

    A broken plugin is listed, not fatal: the exit code is 0. In JSON it is a row
    with an ``error`` key (``kind`` and ``name`` null where they are not known).
    """
    backends = list_backends(args.kind)
    broken = list_broken(args.kind)
    if args.json:
        rows = [b.as_dict() for b in backends] + [p.as_dict() for p in broken]
        print(json.dumps(rows, indent=2))
        return 0
    if backends:
        _table(
            ("KIND", "NAME", "ORIGIN", "DESCRIPTION"),
            [(b.kind, b.name, b.origin, b.description) for b in backends],
        )
    else:
        print("no backends registered")
    if broken:
        print(f"\nbroken: {len(broken)} (not usable until fixed; the other backends work)")
        _table(
            ("KIND", "NAME", "ORIGIN", "REASON"),
            [(p.kind or "?", p.name or "?", p.origin, p.reason) for p in broken],
        )
    return 0


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    """Columns padded to their widest cell; the last one is left ragged."""
    every = [header, *rows]
    widths = [max(len(row[i]) for row in every) for i in range(len(header) - 1)]
    for row in every:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[-1])
