"""`t2a bench`: the assigner benchmark over a manifest of objects."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any


def add_parser(sub: Any) -> None:
    """Register the `bench` command."""
    p = sub.add_parser("bench", help="objects x assigners: functional agreement and checks")
    p.add_argument("--manifest", type=Path, help="objects JSON (default: the built-in objects)")
    p.add_argument(
        "--assigners",
        default="heuristic,rule,random,vlm",
        help="comma-separated; vlm is skipped when no provider is configured",
    )
    p.add_argument("--vlm", help="provider for the vlm assigner (needs its API key)")
    p.add_argument("--model", help="model for the provider")
    p.add_argument("--robot", action="store_true", help="also run the robot check (slower)")
    p.add_argument("--workers", type=int, help="processes (default: CPU count)")
    p.add_argument("--ray", metavar="ADDRESS", help="run on a Ray cluster (or 'local')")
    p.add_argument("--out", type=Path, default=Path("bench"), help="results folder")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def _vlm_configured(provider: str | None) -> bool:
    import os

    keys = {
        "gemini": ("GEMINI_API_KEY", "GOOGLE_API_KEY"),
        "openai": ("OPENAI_API_KEY",),
        "anthropic": ("ANTHROPIC_API_KEY",),
    }
    return any(os.environ.get(k) for k in keys.get(provider or "gemini", ()))


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print its table."""
    from t2a.evaluation.bench import markdown_table, run_bench, write_results

    assigners = [a.strip() for a in args.assigners.split(",") if a.strip()]
    skipped = []
    if "vlm" in assigners and not _vlm_configured(args.vlm):
        assigners.remove("vlm")
        skipped.append("vlm (no provider key configured; set GEMINI_API_KEY or use --vlm)")
    options: dict[str, Any] = {"check_robot": args.robot}
    if args.vlm:
        options["vlm"] = args.vlm
    if args.model:
        options["model"] = args.model

    def progress(done: int, total: int, r: Any) -> None:
        verdict = "error: " + r.error if r.error else ("agrees" if r.agrees else "disagrees")
        seconds = sum(r.timings.values())
        print(
            f"t2a: bench [{done}/{total}] {r.object} x {r.assigner}: {verdict} ({seconds:.1f} s)",
            file=sys.stderr,
            flush=True,
        )

    results = run_bench(
        args.manifest,
        assigners,
        workers=args.workers,
        ray_address=args.ray,
        progress=progress,
        **options,
    )
    write_results(results, args.out)
    if args.json:
        print(json.dumps([asdict(r) for r in results], indent=2))
    else:
        print(markdown_table(results))
        for s in skipped:
            print(f"\nskipped: {s}")
        print(f"\nresults: {args.out}/results.json, {args.out}/results.md")
    return 0
