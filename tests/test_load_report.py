"""Load cases as a user sees them: the utilization picture, report.html, and the advice."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from PIL import Image

import t2a
from assembly_fixtures import cantilever
from t2a.assembly.load_advice import advice
from t2a.assembly.utilization_picture import render_utilization
from t2a.models.stability import StabilityReport
from t2a.pipeline.html_report import render_report
from t2a.pipeline.runstate import run_state
from test_assembly_stability import plan_of

SIZE = 256
G = 9.81


def _structure(png: bytes) -> np.ndarray:
    """The picture without its legend strip: (SIZE, SIZE, 3) int."""
    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)
    assert image.shape[1] == SIZE and image.shape[0] > SIZE  # the legend below
    return image[:SIZE]


def _red(img: np.ndarray) -> np.ndarray:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 120) & (g < 0.4 * r) & (b < 0.4 * r)


def _orange(img: np.ndarray) -> np.ndarray:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 140) & (g > 0.5 * r) & (g < 0.7 * r) & (b < 0.2 * r)


@pytest.fixture(scope="module")
def arm():
    """cantilever(3): a 3 x 3 x 2 block with an arm of 3 cubes along +x at layer 1."""
    plan = plan_of(cantilever(3))
    tip = next(i for i, c in enumerate(plan.components) if c.voxel == (5, 1, 1))
    x, y, z = plan.coordinates[tip, :3]
    return plan, (float(x), float(y), float(z) + 0.05)  # the top of the tip cube


def _tip(arm, newtons: float, name: str = "tip") -> t2a.LoadCase:
    return t2a.LoadCase(name=name, loads=(t2a.Load(force=(0, 0, -newtons), at=arm[1]),))


def test_the_picture_shows_a_failing_root_red_and_a_light_load_without_red(arm):
    plan, _ = arm
    report = t2a.check_stability(
        plan, sequence="none", loads=[_tip(arm, 10), _tip(arm, 1, "light")]
    )
    heavy, light = report.load_cases
    assert not heavy.stable and light.stable and light.margin > 1.5
    assert set(heavy.weakest.voxels) == {(2, 1, 1), (3, 1, 1)}  # the arm's root
    # seen from the top, x runs along the columns; the root face is at x = 0, the centre
    only = _structure(render_utilization(plan, [heavy.weakest], size=SIZE, view="top"))
    cols = np.flatnonzero(_red(only).any(axis=0))
    assert len(cols) > 0 and abs(cols.mean() - SIZE / 2) < 3 and np.ptp(cols) < 12
    assert _red(_structure(render_utilization(plan, heavy.utilization, size=SIZE))).sum() > 20
    calm = _structure(render_utilization(plan, light.utilization, size=SIZE))
    assert 0.5 < light.weakest.utilization < 1  # orange, as the legend says
    assert not _red(calm).any() and _orange(calm).sum() > 20


def test_a_picture_of_connections_from_another_plan_is_refused(arm):
    plan, _ = arm
    report = t2a.check_stability(plan, sequence="none", loads=[_tip(arm, 10)])
    small = plan.model_copy(update={"components": plan.components[:3]})
    with pytest.raises(t2a.PlanError, match="not in this plan"):
        render_utilization(small, report.load_cases[0].utilization)


@pytest.fixture(scope="module")
def chair_design():
    return t2a.Design.from_prompt("make me a chair", check_robot=False)


def test_report_html_lists_each_load_case_with_its_margin_and_picture(chair_design, tmp_path):
    design = chair_design
    seat = next(r.label for r in design.faces.regions if "seat" in r.parts)
    cases = [
        t2a.LoadCase(name="sitter", loads=(t2a.Load(force=(0, 0, -1000), labels=(seat,)),)),
        t2a.LoadCase(name="cat", loads=(t2a.Load(force=(0, 0, -40), labels=(seat,)),)),
    ]
    before = design.stability
    report = t2a.check_stability(design.plan, loads=cases)
    try:
        design.stability = report.model_copy(update={"load_cases": ()})
        plain = render_report(run_state(design))
        design.stability = report.model_copy(update={"load_notes": ("the backrest: no load",)})
        page = (design.save(tmp_path / "chair") / "report.html").read_text()
    finally:
        design.stability = before
    sitter, cat = report.load_cases
    assert not sitter.stable and cat.stable
    assert "Load cases" in page and "the backrest: no load" in page
    for case in (sitter, cat):
        assert f"<h4>{case.name}</h4>" in page and f"{case.margin:.2f}" in page
    assert "does not hold" in page
    assert page.count("data:image/png;base64,") == plain.count("data:image/png;base64,") + 2


def test_report_html_of_an_older_run_without_load_cases_still_renders(chair_design):
    design = chair_design
    old = design.stability.model_dump(mode="json")
    old.pop("load_cases")
    old.pop("load_notes")
    before = design.stability
    design.stability = StabilityReport.model_validate(old)
    try:
        page = render_report(run_state(design))
    finally:
        design.stability = before
    assert "<h2>Stability</h2>" in page and "Load cases" not in page


def test_advice_for_a_failing_tip_load_names_the_root_and_a_load_that_holds(arm):
    plan, _ = arm
    report = t2a.check_stability(plan, sequence="none", loads=[_tip(arm, 10)])
    case = report.load_cases[0]
    text = advice(plan, case, gravity_margin=report.margin)
    assert "the face between voxels (2, 1, 1) and (3, 1, 1) is the weakest (tension" in text
    assert "add a column of 1 cube(s) under voxel (3, 1, 1) down to the plate" in text
    assert "under voxel (5, 1, 1)" in text  # where the load acts
    # the tip load the advice says holds: the root's tension is linear in it, so it is
    # the largest one, margin 1
    factor = (1 - 1 / report.margin) / (1 / case.margin - 1 / report.margin)
    holds = math.floor(1000 * factor) / 100  # 10 N × factor, rounded down: never overstated
    assert f"at {math.floor(100 * factor)}% of its loads (load {holds:g} N)" in text
    again = t2a.check_stability(plan, sequence="none", loads=[_tip(arm, 10 * factor)])
    assert again.load_cases[0].margin == pytest.approx(1.0, rel=1e-4)
    assert advice(plan, again.load_cases[0], gravity_margin=report.margin) == ""


def test_advice_for_a_too_heavy_hanging_panel_load_names_the_panel_and_the_load_that_holds():
    plan = plan_of(np.ones((1, 1, 3), bool), "+x")  # three cubes, a panel on each +x face
    labels = tuple({c.label for c in plan.components if c.t == 1})
    lib = plan.library
    hook = t2a.Load(force=(0, 0, -60), labels=labels, name="hook")
    report = t2a.check_stability(plan, loads=[hook])
    text = advice(plan, report.load_cases[0], gravity_margin=report.margin)
    assert "the panel on face +x of voxel (0, 0, " in text
    # a vertical panel hangs on its magnets' shear alone: each holds magnet_shear minus
    # its own weight, so the three hold 3 × (20 - 0.04 × 9.81) = 58.82 N
    per_panel = lib.magnet_shear - lib.panel_mass * G
    assert "carries 20 N of hook (its share of 60 N)" in text
    assert f"of that ({per_panel:.3g} N), so lower hook to {3 * per_panel:.3g} N" in text
    for force, holds in ((3 * per_panel - 0.01, True), (3 * per_panel + 0.01, False)):
        load = hook.model_copy(update={"force": (0, 0, -force)})
        assert t2a.check_stability(plan, loads=[load]).load_cases[0].stable is holds


def test_advice_when_nothing_balances_says_where_it_tips_or_that_it_slides(arm):
    plan, (x, _, _) = arm
    report = t2a.check_stability(plan, sequence="none", loads=[_tip(arm, 100)])
    text = advice(plan, report.load_cases[0], gravity_margin=report.margin)
    # 21 cubes of 0.2 kg, the block's 18 at x = -0.25, -0.15, -0.05, the arm's at 0.05..0.25
    weight = 21 * 0.2 * G
    moment = 0.2 * G * (6 * (-0.25 - 0.15 - 0.05) + 0.05 + 0.15 + 0.25) + 100 * x
    at = moment / (weight + 100)
    assert f"it tips: its weight and the loads press on the plate at ({at:.2f}, 0.00) m" in text
    assert "(x -0.30 to 0.00 m, y -0.15 to 0.15 m)" in text

    tower = plan_of(np.ones((1, 1, 3), bool))
    push = t2a.Load(force=(10, 0, 0), at=(0.0, 0.0, 0.3), name="push")
    pushed = t2a.check_stability(tower, loads=[push])
    text = advice(tower, pushed.load_cases[0], gravity_margin=pushed.margin)
    w = 3 * 0.2 * G
    assert "slides on the plate: the horizontal push of 10 N" in text
    assert f"(0.5 × {w:.3g} N = {0.5 * w:.3g} N)" in text
