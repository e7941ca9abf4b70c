"""`t2a plugins`: every backend, its kind, where it came from and its options;
the backends whose optional dependency is missing; and the broken plugins."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

from t2a.plugins import KINDS, BackendInfo, list_backends, list_broken


def add_parser(sub: Any) -> None:
    """Register the `plugins` command."""
    p = sub.add_parser("plugins", help="list every backend: kind, name, origin; and broken plugins")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--kind", choices=list(KINDS))
    p.add_argument(
        "--options",
        action="store_true",
        help="also list each backend's options: name, type, default, description",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) of registered backends, those that need an extra
    installed, then the broken plugins and why.

    A broken plugin is listed, not fatal: the exit code is 0. In JSON it is a row
    with an ``error`` key (``kind`` and ``name`` null where they are not known);
    an unavailable backend's row has ``missing`` and ``install``.
    """
    backends = list_backends(args.kind)
    broken = list_broken(args.kind)
    if args.json:
        rows = [b.as_dict(options=args.options) for b in backends]
        print(json.dumps(rows + [p.as_dict() for p in broken], indent=2))
        return 0
    usable = [b for b in backends if not b.missing]
    unavailable = [b for b in backends if b.missing]
    if usable:
        _table(
            ("KIND", "NAME", "ORIGIN", "DESCRIPTION"),
            [(b.kind, b.name, b.origin, b.description) for b in usable],
            [_options(b) for b in usable] if args.options else None,
        )
    elif not unavailable:
        print("no backends registered")
    if unavailable:
        print(f"\nunavailable: {len(unavailable)} (an optional dependency is missing)")
        _table(
            ("KIND", "NAME", "ORIGIN", "INSTALL"),
            [
                (b.kind, b.name, b.origin, f"{b.install} (missing: {', '.join(b.missing)})")
                for b in unavailable
            ],
            [_options(b) for b in unavailable] if args.options else None,
        )
    if broken:
        print(f"\nbroken: {len(broken)} (not usable until fixed; the other backends work)")
        _table(
            ("KIND", "NAME", "ORIGIN", "REASON"),
            [(p.kind or "?", p.name or "?", p.origin, p.reason) for p in broken],
        )
    return 0


def _options(backend: BackendInfo) -> list[str]:
    """One line per option: ``name (type, default VALUE): description``."""
    lines = []
    for o in backend.options():
        shown = repr(o.default)
        if len(shown) > 60:  # a nested model: its type; --json has it whole
            shown = f"{type(o.default).__name__}(...)"
        default = "required" if o.required else f"default {shown}"
        lines.append(
            f"{o.name} ({o.type}, {default})" + (f": {o.description}" if o.description else "")
        )
    return lines or ["(no options)"]


def _table(
    header: Sequence[str],
    rows: Sequence[Sequence[str]],
    notes: Sequence[Sequence[str]] | None = None,
) -> None:
    """Columns padded to their widest cell; the last one is left ragged. ``notes``:
    lines printed indented under each row."""
    every = [header, *rows]
    widths = [max(len(row[i]) for row in every) for i in range(len(header) - 1)]
    print("  ".join(cell.ljust(w) for cell, w in zip(header, widths)) + "  " + header[-1])
    for index, row in enumerate(rows):
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[-1])
        for line in notes[index] if notes is not None else ():
            print(f"    {line}")
