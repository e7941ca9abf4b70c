"""A long stability check says so before it starts and reports its build states as it goes."""

from __future__ import annotations

import numpy as np

import t2a
import t2a.assembly.stability_states as states
from assembly_fixtures import cantilever
from t2a.cli import main
from test_assembly_stability import plan_of


def test_check_stability_reports_each_build_state_checked():
    plan = plan_of(np.ones((2, 2, 5), bool), "+z")
    seen = []
    report = t2a.check_stability(plan, progress=lambda k, n: seen.append((k, n)))
    total = len(report.checks)
    assert seen[-1] == (total, total)
    assert [k for k, _ in seen] == sorted(k for k, _ in seen)
    assert {n for _, n in seen} == {total}


def test_the_layers_after_the_first_that_falls_are_not_checked():
    plan = plan_of(cantilever(7))
    layers = {c.voxel[2] for c in plan.components}
    report = t2a.check_stability(plan)
    first = report.first_unstable_step
    assert first is not None
    last = len(plan.components) - 1
    after = [c for c in report.checks if c.step > first and c.step != last]
    # only states of the failing layer (its end, and the search down to the step), none beyond
    assert all(not c.stable for c in after)
    assert all(c.layer == plan.components[first].voxel[2] for c in after)
    every = t2a.check_stability(plan, sequence="steps")
    assert len(every.checks) == len(plan.components) and len(layers) > 1


def test_design_passes_the_counts_and_a_long_check_is_announced(monkeypatch):
    monkeypatch.setattr(states, "LONG_CHECK", 10)
    events = []
    t2a.Design.from_prompt(
        "a stool", cubes=4, check_robot=False, progress=lambda s, e: events.append((s, e))
    )
    mine = [e for s, e in events if s == "stability"]
    assert mine[0] == "start" and mine[-1] == "done"
    assert mine[1].startswith("long: ") and "components" in mine[1]
    counts = [e for e in mine if "/" in e and not e.startswith("long")]
    done, total = counts[-1].split("/")
    assert counts and done == total


def test_t2a_run_says_before_a_long_check(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(states, "LONG_CHECK", 10)
    out = tmp_path / "run"
    assert main(["run", "a stool", "--cubes", "4", "--no-check", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "stability will be long" in err
    assert "build states checked" in err
