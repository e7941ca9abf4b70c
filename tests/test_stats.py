"""The paper's statistics: McNemar from discordant counts, rates, raw judgments."""

from __future__ import annotations

import csv
import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

import t2a
from t2a.cli import main
from t2a.evaluation import paper
from t2a.evaluation.stats import (
    load_judgments,
    mcnemar,
    pairwise_mcnemar,
    rates_from_counts,
    selection_rates,
)


@pytest.mark.parametrize(
    ("b", "c", "chi2", "chi2_corr"),
    [(56, 7, 38.11, 36.57), (143, 2, 137.11, 135.17), (94, 2, 88.17, 86.26)],
)
def test_reproduces_the_appendix_table(b, c, chi2, chi2_corr):
    result = mcnemar(b, c, comparisons=3)
    assert round(result.chi2, 2) == chi2
    assert round(result.chi2_corrected, 2) == chi2_corr
    assert result.p < 0.001 and result.p_corrected < 0.001 and result.p_exact < 0.001
    assert result.threshold == pytest.approx(0.05 / 3)
    assert result.significant


def test_reproduces_table1_mean_rates():
    rates = rates_from_counts(paper.TABLE1_COUNTS, paper.PARTICIPANTS)
    assert round(100 * rates["VLM"]["mean"], 1) == 90.6
    assert round(100 * rates["Rule"]["mean"], 1) == 59.4
    assert round(100 * rates["Random"]["mean"], 1) == 2.5
    assert round(100 * rates["VLM"]["lamp"], 1) == 81.2  # the paper rounds 81.25 up to 81.3


def test_paper_tables_differ_by_one_count_per_pair():
    totals = {m: sum(v.values()) for m, v in paper.TABLE1_COUNTS.items()}
    gaps = {
        pair: (b - c) - (totals[pair[0]] - totals[pair[1]])
        for pair, (b, c) in paper.DISCORDANT.items()
    }
    assert sorted(abs(g) for g in gaps.values()) == [0, 1, 1]


def write_csv(path, rows):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["participant", "object", "method", "selected"])
        w.writerows(rows)


def test_raw_judgments_give_rates_and_pairwise_tests(tmp_path):
    rows = []
    for p in range(10):
        for obj in ("chair", "table"):
            rows.append((p, obj, "vlm", 1))
            rows.append((p, obj, "rule", int(obj == "table" or p < 2)))
            rows.append((p, obj, "random", int(p == 0 and obj == "chair")))
    path = tmp_path / "j.csv"
    write_csv(path, rows)
    judgments = load_judgments(path)
    rates = selection_rates(judgments)
    assert rates["vlm"]["mean"] == 1.0
    assert rates["rule"]["chair"] == pytest.approx(0.2)
    assert rates["random"]["mean"] == pytest.approx(0.05)
    results = {(r.a, r.b_name): r for r in pairwise_mcnemar(judgments)}
    assert (results[("vlm", "rule")].b, results[("vlm", "rule")].c) == (8, 0)
    assert (results[("rule", "random")].b, results[("rule", "random")].c) == (11, 0)
    assert results[("vlm", "rule")].comparisons == 3


def test_bad_judgments_csv_names_the_problem(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("participant,object,selected\n1,chair,1\n")
    with pytest.raises(t2a.T2AError, match=r"missing column.*method"):
        load_judgments(path)
    path.write_text("participant,object,method,selected\n1,chair,vlm,maybe\n")
    with pytest.raises(t2a.T2AError, match=r"line 2.*maybe"):
        load_judgments(path)
    with pytest.raises(t2a.T2AError, match="cannot read"):
        load_judgments(tmp_path / "missing.csv")


def test_no_discordant_pairs_is_an_error():
    with pytest.raises(t2a.T2AError, match="undefined"):
        mcnemar(0, 0)


@given(st.integers(0, 500), st.integers(0, 500))
def test_mcnemar_is_symmetric_and_bounded(b, c):
    if b + c == 0:
        return
    r, s = mcnemar(b, c), mcnemar(c, b)
    assert r.chi2 == pytest.approx(s.chi2) and r.p_exact == pytest.approx(s.p_exact)
    assert 0 <= r.chi2_corrected <= r.chi2
    assert 0 <= r.p <= r.p_corrected <= 1 and 0 <= r.p_exact <= 1


def test_cli_stats_discordant(capsys):
    assert main(["stats", "--paper"]) == 0
    table = capsys.readouterr().out
    assert "| VLM | 96.9 % | 100.0 % | 81.3 % | 100.0 % | 75.0 % | 90.6 % |" in table
    assert "| Random | 0.0 % | 0.0 % | 0.0 % | 6.3 % | 6.3 % | 2.5 % |" in table
    assert main(["stats", "--discordant", "56", "7"]) == 0
    out = capsys.readouterr().out
    assert "38.11" in out and "36.57" in out


def test_cli_stats_paper_json(capsys):
    assert main(["stats", "--paper", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    means = {m: round(100 * r["mean"], 1) for m, r in data["rates"].items()}
    assert means == {"VLM": 90.6, "Rule": 59.4, "Random": 2.5}
    chi2 = [round(t["chi2"], 2) for t in data["mcnemar"]]
    assert chi2 == [38.11, 137.11, 88.17]


def test_cli_stats_csv(tmp_path, capsys):
    path = tmp_path / "j.csv"
    write_csv(
        path,
        [
            (1, "chair", "vlm", 1),
            (1, "chair", "rule", 0),
            (2, "chair", "vlm", 1),
            (2, "chair", "rule", 0),
        ],
    )
    assert main(["stats", str(path)]) == 0
    out = capsys.readouterr().out
    assert "vlm" in out and "rule" in out
    assert main(["stats"]) == 2
