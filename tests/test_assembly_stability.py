"""check_stability: a tower stands, a long cantilever is named and fails, a post tips."""

from __future__ import annotations

import math

import numpy as np
import pytest

import t2a
from assembly_fixtures import assign, cantilever, chair, faces_of, grid_of, labels_facing
from t2a.assembly import StabilityReport, check_stability


def plan_of(occ, *directions, library=None):
    grid = grid_of(occ)
    faces = faces_of(grid)
    return t2a.plan_assembly(
        grid, faces, assign(faces, labels_facing(faces, *directions)), library=library
    )


def test_a_tower_of_cubes_stands_on_compression_alone():
    report = check_stability(plan_of(np.ones((1, 1, 6), bool)))
    assert report.stable and math.isinf(report.margin) and report.exact
    assert report.weakest is None and report.overhangs == ()
    assert report.first_unstable_step is None
    assert all(c.stable for c in report.checks) and len(report.checks) == 6
    assert "compression and friction alone" in report.message


def test_a_hanging_panel_is_the_weakest_connection():
    report = check_stability(plan_of(np.ones((1, 1, 3), bool), "+x"))
    lib = t2a.ComponentLibrary()
    assert report.stable
    assert report.weakest is not None and report.weakest.kind == "cube-panel"
    # a vertical panel hangs on magnet shear: margin = shear capacity / its weight
    assert report.margin == pytest.approx(lib.magnet_shear / (lib.panel_mass * 9.81), rel=1e-6)


def test_a_short_cantilever_stands_and_its_arm_is_named_as_an_overhang():
    report = check_stability(plan_of(cantilever(3)))
    assert report.stable and 1 < report.margin < 3
    assert [o.voxels for o in report.overhangs] == [((3, 1, 1), (4, 1, 1), (5, 1, 1))]
    assert report.weakest is not None
    assert set(report.weakest.voxels) == {(2, 1, 1), (3, 1, 1)}  # the arm's root
    assert report.weakest.mode == "tension"
    assert report.weakest.utilization == pytest.approx(1 / report.margin, rel=1e-6)


def test_a_long_cantilever_fails_at_its_root_and_the_step_that_breaks_it_is_found():
    plan = plan_of(cantilever(7))
    report = check_stability(plan)
    assert not report.stable and report.margin < 1
    assert "does not stand" in report.message and "overhang" in report.message
    assert set(report.weakest.voxels) == {(2, 1, 1), (3, 1, 1)}
    step = report.first_unstable_step
    assert step is not None and plan.components[step].voxel[2] == 1
    assert check_stability(plan.model_copy(update={"components": plan.components[:step]})).stable
    assert not check_stability(
        plan.model_copy(update={"components": plan.components[: step + 1]})
    ).stable


def test_stronger_magnets_hold_the_same_cantilever():
    strong = t2a.ComponentLibrary(magnet_force=400.0, magnet_shear=200.0)
    assert check_stability(plan_of(cantilever(7), library=strong)).stable


def test_a_post_with_a_long_arm_tips_over_whatever_the_magnets():
    occ = np.zeros((5, 1, 3), bool)
    occ[0, 0, :] = True
    occ[:, 0, 2] = True
    report = check_stability(plan_of(occ))
    assert not report.stable and report.margin == 0.0
    assert "tips over" in report.message
    # tips once the arm's centre of mass passes the post's edge: at its second cube
    assert report.first_unstable_step is not None
    assert report.first_unstable_step == 4


def test_every_step_can_be_checked_and_the_report_round_trips():
    plan = plan_of(chair(), "+z")
    report = check_stability(plan, sequence="steps")
    assert len(report.checks) == len(plan.components)
    assert [c.step for c in report.checks] == list(range(len(plan.components)))
    assert StabilityReport.model_validate_json(report.model_dump_json()) == report
    tower = check_stability(plan_of(np.ones((1, 1, 2), bool)))
    assert StabilityReport.model_validate_json(tower.model_dump_json()) == tower


def test_a_big_structure_gets_a_certified_lower_bound():
    plan = plan_of(np.ones((4, 4, 4), bool), "+x")
    exact = check_stability(plan, sequence="none")
    bound = check_stability(plan, sequence="none", exact_limit=0)
    assert exact.exact and not bound.exact
    assert bound.stable and bound.margin <= exact.margin * (1 + 1e-6)
    assert "at least" in bound.message


def test_bad_requests_are_plan_errors():
    plan = plan_of(np.ones((1, 1, 2), bool))
    with pytest.raises(t2a.PlanError, match="sequence must be"):
        check_stability(plan, sequence="sometimes")
    panels_only = plan.model_copy(update={"components": ()})
    with pytest.raises(t2a.PlanError, match="no cube"):
        check_stability(panels_only)
