"""`t2a stats`: the paper's statistics from raw judgments or discordant counts."""

from __future__ import annotations

import argparse
import json
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

from t2a.errors import T2AError
from t2a.evaluation import paper
from t2a.evaluation.stats import (
    McNemarResult,
    load_judgments,
    mcnemar,
    pairwise_mcnemar,
    rates_from_counts,
    selection_rates,
)


def add_parser(sub: Any) -> None:
    """Register the `stats` command."""
    p = sub.add_parser(
        "stats",
        help="selection rates and pairwise McNemar tests",
        description="From a CSV of judgments (participant, object, method, selected), "
        "from discordant counts (--discordant B C), or the paper's own tables (--paper).",
    )
    p.add_argument("csv", nargs="?", help="judgments CSV")
    p.add_argument("--discordant", nargs=2, type=int, metavar=("B", "C"))
    p.add_argument("--paper", action="store_true", help="recompute the paper's tables")
    p.add_argument("--alpha", type=float, default=0.05)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def _tests_table(results: list[McNemarResult]) -> str:
    lines = [
        "| A | B | b | c | chi2 | p | chi2 (corrected) | p | p exact | significant |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r.a} | {r.b_name} | {r.b} | {r.c} | {r.chi2:.2f} | {r.p:.3g} | "
            f"{r.chi2_corrected:.2f} | {r.p_corrected:.3g} | {r.p_exact:.3g} | "
            f"{'yes' if r.significant else 'no'} (< {r.threshold:.4f}) |"
        )
    return "\n".join(lines)


def _percent(rate: float) -> str:
    """A rate as a percentage with one decimal, rounding halves up as the paper does."""
    value = Decimal(repr(100 * rate)).quantize(Decimal("0.1"), rounding=ROUND_HALF_UP)
    return f"{value} %"


def _rates_table(rates: dict[str, dict[str, float]]) -> str:
    objects = [o for o in next(iter(rates.values())) if o != "mean"]
    lines = ["| method | " + " | ".join(objects) + " | mean |", "|---" * (len(objects) + 2) + "|"]
    for method, row in rates.items():
        cells = [_percent(row[o]) if o in row else "-" for o in [*objects, "mean"]]
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Compute and print the statistics."""
    rates: dict[str, dict[str, float]] | None = None
    if args.discordant:
        b, c = args.discordant
        results = [mcnemar(b, c, alpha=args.alpha)]
    elif args.paper:
        rates = rates_from_counts(paper.TABLE1_COUNTS, paper.PARTICIPANTS)
        pairs = list(paper.DISCORDANT.items())
        results = [
            mcnemar(b, c, a=a, b_name=bn, alpha=args.alpha, comparisons=len(pairs))
            for (a, bn), (b, c) in pairs
        ]
    elif args.csv:
        judgments = load_judgments(args.csv)
        rates = selection_rates(judgments)
        results = pairwise_mcnemar(judgments, alpha=args.alpha)
    else:
        raise T2AError("give a judgments CSV, --discordant B C, or --paper (see t2a stats -h)")
    if args.json:
        print(json.dumps({"rates": rates, "mcnemar": [r.as_dict() for r in results]}, indent=2))
        return 0
    if rates:
        print("Selection rates\n\n" + _rates_table(rates) + "\n")
    print("Pairwise McNemar tests (Bonferroni over the pairs)\n\n" + _tests_table(results))
    return 0
