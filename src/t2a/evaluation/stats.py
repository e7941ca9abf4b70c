"""The paper's user-study statistics: selection rates and pairwise McNemar tests.

Raw judgments are rows ``(participant, object, method, selected)``: one per
participant, object and method, ``selected`` 1 when the participant judged
that method's panel placement appropriate (non-exclusive: several methods, or
none, may be selected for one object).

For methods A and B, McNemar's test uses only the discordant pairs: ``b``
participant-object pairs where A was selected and B not, ``c`` the reverse.

- uncorrected ``chi2 = (b - c)^2 / (b + c)``
- continuity-corrected ``chi2 = (|b - c| - 1)^2 / (b + c)``
- exact: two-sided binomial test of ``b`` successes in ``b + c`` trials at 1/2.

p-values of the chi-square forms use one degree of freedom. With k pairwise
comparisons, Bonferroni's threshold is ``alpha / k``.
"""

from __future__ import annotations

import csv
import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from scipy import stats as sps

from t2a.errors import T2AError

__all__ = [
    "Judgment",
    "McNemarResult",
    "load_judgments",
    "mcnemar",
    "pairwise_mcnemar",
    "rates_from_counts",
    "selection_rates",
]

_TRUE = {"1", "true", "yes", "y", "x", "selected"}
_FALSE = {"0", "false", "no", "n", "", "not selected"}


@dataclass(frozen=True)
class Judgment:
    """One participant's verdict on one method's assignment for one object."""

    participant: str
    object: str
    method: str
    selected: bool


@dataclass(frozen=True)
class McNemarResult:
    """McNemar's test for one pair of methods (A first)."""

    a: str
    b_name: str
    b: int
    c: int
    chi2: float
    p: float
    chi2_corrected: float
    p_corrected: float
    p_exact: float
    alpha: float = 0.05
    comparisons: int = 1

    @property
    def threshold(self) -> float:
        """Bonferroni-adjusted significance threshold, ``alpha / comparisons``."""
        return self.alpha / self.comparisons

    @property
    def significant(self) -> bool:
        """True when the uncorrected p-value is below the Bonferroni threshold."""
        return self.p < self.threshold

    def as_dict(self) -> dict[str, float | int | str | bool]:
        """Plain values, for JSON output."""
        return {
            "a": self.a,
            "b_method": self.b_name,
            "b": self.b,
            "c": self.c,
            "chi2": self.chi2,
            "p": self.p,
            "chi2_corrected": self.chi2_corrected,
            "p_corrected": self.p_corrected,
            "p_exact": self.p_exact,
            "bonferroni_threshold": self.threshold,
            "significant": self.significant,
        }


def mcnemar(
    b: int, c: int, *, a: str = "A", b_name: str = "B", alpha: float = 0.05, comparisons: int = 1
) -> McNemarResult:
    """McNemar's test from the discordant counts ``b`` (A not B) and ``c`` (B not A)."""
    if b < 0 or c < 0 or int(b) != b or int(c) != c:
        raise T2AError(f"discordant counts must be whole numbers >= 0, got b={b}, c={c}")
    if b + c == 0:
        raise T2AError("no discordant pairs (b + c = 0): McNemar's test is undefined")
    n = b + c
    chi2 = (b - c) ** 2 / n
    chi2_corr = max(abs(b - c) - 1, 0) ** 2 / n
    return McNemarResult(
        a=a,
        b_name=b_name,
        b=int(b),
        c=int(c),
        chi2=chi2,
        p=float(sps.chi2.sf(chi2, 1)),
        chi2_corrected=chi2_corr,
        p_corrected=float(sps.chi2.sf(chi2_corr, 1)),
        p_exact=float(sps.binomtest(int(b), int(n), 0.5).pvalue),
        alpha=alpha,
        comparisons=comparisons,
    )


def load_judgments(path: str | Path) -> list[Judgment]:
    """Read a CSV with columns participant, object, method, selected (any order)."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            fields = {f.strip().lower(): f for f in reader.fieldnames or ()}
            missing = [
                c for c in ("participant", "object", "method", "selected") if c not in fields
            ]
            if missing:
                raise T2AError(
                    f"{path.name}: missing column(s) {', '.join(missing)}; "
                    "the CSV needs participant, object, method, selected"
                )
            rows = []
            for line, row in enumerate(reader, start=2):
                flag = row[fields["selected"]].strip().lower()
                if flag not in _TRUE | _FALSE:
                    raise T2AError(f"{path.name}, line {line}: selected is {flag!r}; use 1 or 0")
                rows.append(
                    Judgment(
                        participant=row[fields["participant"]].strip(),
                        object=row[fields["object"]].strip(),
                        method=row[fields["method"]].strip(),
                        selected=flag in _TRUE,
                    )
                )
    except OSError as exc:
        raise T2AError(f"cannot read judgments {path}: {exc.strerror}") from exc
    if not rows:
        raise T2AError(f"{path.name} holds no judgments")
    return rows


def selection_rates(judgments: Iterable[Judgment]) -> dict[str, dict[str, float]]:
    """Rate (0-1) at which each method was selected, per object and as ``"mean"``.

    The mean over objects weighs each object by its number of participants, which
    equals the paper's mean of per-object rates when every participant judged
    every object.
    """
    picked: dict[tuple[str, str], list[bool]] = {}
    for j in judgments:
        picked.setdefault((j.method, j.object), []).append(j.selected)
    rates: dict[str, dict[str, float]] = {}
    totals: dict[str, list[int]] = {}
    for (method, obj), flags in sorted(picked.items()):
        rates.setdefault(method, {})[obj] = sum(flags) / len(flags)
        tot = totals.setdefault(method, [0, 0])
        tot[0] += sum(flags)
        tot[1] += len(flags)
    for method, (hits, count) in totals.items():
        rates[method]["mean"] = hits / count
    return rates


def rates_from_counts(
    counts: dict[str, dict[str, int]], participants: int
) -> dict[str, dict[str, float]]:
    """Selection rates (0-1) from counts of selecting participants, with the ``"mean"``."""
    if participants <= 0:
        raise T2AError("participants must be a positive number")
    rates: dict[str, dict[str, float]] = {}
    for method, per_object in counts.items():
        if any(not 0 <= n <= participants for n in per_object.values()):
            raise T2AError(f"{method}: counts must lie between 0 and {participants}")
        row = {obj: n / participants for obj, n in per_object.items()}
        row["mean"] = sum(per_object.values()) / (participants * len(per_object))
        rates[method] = row
    return rates


def pairwise_mcnemar(
    judgments: Sequence[Judgment], methods: Sequence[str] | None = None, *, alpha: float = 0.05
) -> list[McNemarResult]:
    """McNemar's test for every pair of methods, Bonferroni over the pairs.

    Pairs are formed per (participant, object); a participant-object pair that
    lacks a verdict for one of the two methods is left out of that comparison.
    """
    verdict = {(j.participant, j.object, j.method): j.selected for j in judgments}
    order = list(methods) if methods else list(dict.fromkeys(j.method for j in judgments))
    keys = {(p, o) for p, o, _ in verdict}
    pairs = list(itertools.combinations(order, 2))
    results = []
    for a, b_method in pairs:
        b = c = 0
        for p, o in keys:
            va, vb = verdict.get((p, o, a)), verdict.get((p, o, b_method))
            if va is None or vb is None:
                continue
            b += va and not vb
            c += vb and not va
        results.append(mcnemar(b, c, a=a, b_name=b_method, alpha=alpha, comparisons=len(pairs)))
    return results
