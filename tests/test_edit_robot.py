"""check_edit and edit_program: the robot takes parts off a built object and puts them back."""

from __future__ import annotations

from itertools import groupby, pairwise

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from assembly_fixtures import assign, faces_of, grid_of, labels_facing
from t2a.executors import check_urscript, edit_program
from t2a.models.feasibility import FeasibilityReport
from t2a.robot.edit_check import grip_hold, pull_force
from t2a.robot.frames import pose_to_matrix, table_turn


def plan_of(occ, *directions, cell=None):
    """The plan of occupancy ``occ`` with panels on the faces facing ``directions``."""
    grid = grid_of(np.asarray(occ, bool))
    faces = faces_of(grid)
    chosen = labels_facing(faces, *directions)
    return t2a.plan_assembly(grid, faces, assign(faces, chosen), cell=cell), grid, faces


@pytest.fixture(scope="module")
def chair_edit():
    """The 6-cube chair with seat and backrest panels edited to seat only, and its check."""
    design = t2a.Design.from_prompt("make me a chair", check_robot=False, cubes=6, loads="none")
    seat = next(r.label for r in design.faces.regions if r.parts and r.parts[0] == "seat")
    seat_only = t2a.Assignment(prompt="a chair", labels=(seat,), method="rule")
    wanted = t2a.replan_panels(design.plan, design.grid, design.faces, seat_only)
    edit = t2a.edit_plan(design.plan, wanted)
    return edit, t2a.check_edit(edit)


def build_tcp(cell, step_check, which):
    """The TCP position (build frame, m) the check put at step ``which`` of a step's motion."""
    check = next(s for s in step_check.steps if s.step == which)
    return pose_to_matrix(cell.base_pose) @ pose_to_matrix(check.tcp)


def held_at(cell, lib, step_check, which):
    """The held part's pose (build frame, 4x4) at step ``which``: the TCP through the grasp
    (a removal's grasp at the structure is its ``place`` grasp, at the stack its ``pick``)."""
    end = "place" if which in ("above_pick", "pick") else "pick"
    return build_tcp(cell, step_check, which) @ np.linalg.inv(step_check.grasp(lib, end))


def test_the_seat_only_edit_passes_every_step_in_order(chair_edit):
    edit, report = chair_edit
    assert report.ok, report.summary()
    assert report.kind == "edit" and len(report.components) == len(edit.steps)
    assert [c.index for c in report.components] == list(range(len(edit.steps)))
    assert [c.action for c in report.components] == [s.action for s in edit.steps]
    assert report.summary().startswith(f"all {len(edit.steps)} steps pass; edit time")
    # the motion is one chain from home back to home, the segments naming their step
    segs = list(report.segments())
    np.testing.assert_allclose(segs[0].q_start, report.home)
    np.testing.assert_allclose(segs[-1].q_end, report.home)
    for a, b in pairwise(segs):
        np.testing.assert_allclose(a.q_end, b.q_start, atol=1e-9)
    assert all(s.component == c.index for c in report.components for s in c.segments)


def test_each_removal_picks_from_the_structure_along_its_approach(chair_edit):
    edit, report = chair_edit
    cell, lib = edit.built.cell, edit.built.library
    for step, check in zip(edit.steps, report.components):
        if step.action != "remove":
            continue
        turn = table_turn(check.table_angle)
        where = turn @ pose_to_matrix(step.component.pose)
        approach = turn[:3, :3] @ step.component.approach
        # the grasp closes on the part where it stands in the (turned) structure
        np.testing.assert_allclose(held_at(cell, lib, check, "pick"), where, atol=1e-6)
        at = build_tcp(cell, check, "pick")[:3, 3]
        before = build_tcp(cell, check, "above_pick")[:3, 3]
        # the pre-pick is h_safe back along the approach: it pulls off against it
        np.testing.assert_allclose(at - before, approach * cell.safe_height, atol=1e-6)
        np.testing.assert_allclose(build_tcp(cell, check, "lift")[:3, 3], before, atol=1e-6)
        # in order (a transit may take two or three joint moves), holding from the lift on
        kinds = [k for k, _ in groupby((s.step, s.holding) for s in check.segments)]
        assert [k for k in kinds if k[0] != "above_pick"] == [
            ("pick", False),
            ("lift", True),
            ("pre_place", True),
            ("place", True),
            ("retreat", False),
        ]
        # put down flat on the S1 stack, at its slot's height
        down = held_at(cell, lib, check, "place")
        np.testing.assert_allclose(down[:3, 3], step.stack_pose[:3], atol=1e-6)
        np.testing.assert_allclose(abs(down[2, 2]), 1.0, atol=1e-9)


def test_the_edit_program_validates_and_picks_each_removed_panel_once(chair_edit):
    edit, report = chair_edit
    text = edit_program(edit, report)
    check_urscript(text)
    assert text.startswith("def t2a_edit():")
    removals = [ln for ln in text.splitlines() if ln.strip().startswith("# removal")]
    assert len(removals) == len(edit.removals)
    assert text.count("rq_close_and_wait()") == len(edit.steps)
    assert "get_standard_digital_in" not in text  # no operator stop in this edit
    # the executor writes the same program, named for the edit
    result = t2a.get_executor("urscript").execute(edit, None, report)
    assert result.ok and result.program == text


def test_a_report_for_another_edit_is_refused(chair_edit):
    edit, report = chair_edit
    other = t2a.disassembly_plan(edit.wanted)
    with pytest.raises(t2a.ExecutionError, match=r"check it with t2a\.check_edit"):
        edit_program(other, report)


def test_the_report_keeps_actions_through_json_and_old_reports_still_load(chair_edit):
    _, report = chair_edit
    again = FeasibilityReport.model_validate_json(report.model_dump_json())
    assert [c.action for c in again.components] == [c.action for c in report.components]
    old = report.model_dump(mode="json")
    for key in ("kind", "notes"):
        old.pop(key)
    for c in old["components"]:
        c.pop("action")
        c.pop("empty")
    loaded = FeasibilityReport.model_validate(old)
    assert loaded.kind == "build" and all(c.action == "place" for c in loaded.components)


def test_a_block_comes_apart_into_stock_with_the_operator_emptying_a_full_stack():
    # a 2x2x2 block with its top panels; S1 holds 3, so one return finds it full
    block, _, _ = plan_of(np.ones((2, 2, 2)), "+z", cell=t2a.Cell(s1_count=3))
    apart = t2a.disassembly_plan(block)
    report = t2a.check_edit(apart)
    assert report.ok, report.summary()
    assert report.kind == "disassembly" and all(c.action == "remove" for c in report.components)
    assert [c.empty for c in report.components] == [s.operator == "empty" for s in apart.steps]
    assert any(c.empty for c in report.components)
    assert report.notes == apart.operator_notes and "empty the panel stack" in report.summary()
    # every cube goes back to the S0 feeder's pose
    cell, lib = block.cell, block.library
    for step, check in zip(apart.steps, report.components):
        if step.component.kind == "structural":
            down = held_at(cell, lib, check, "place")[:3, 3]
            np.testing.assert_allclose(down, cell.s0_pose[:3], atol=1e-6)
    text = edit_program(apart, report)
    check_urscript(text)
    assert text.startswith("def t2a_disassembly():")
    assert text.count("S1 is full: take the panels off the stack") == 1
    with pytest.raises(t2a.ExecutionError, match="s1_refill_input"):
        edit_program(apart, report, block.cell.model_copy(update={"s1_refill_input": None}))


def test_a_removal_whose_way_in_is_blocked_fails_at_the_structure():
    # a panel on the inner face of two cubes 0.2 m apart: built before the far cube
    # stands, but taking it off with the far cube there puts the arm into it
    built, grid, faces = plan_of([[[1]], [[0]], [[0]], [[1]]], "+x")
    facing = labels_facing(faces, "+x")
    far = tuple(r.label for r in faces.regions if r.label in facing and r.centroid[0] > 0)
    wanted = t2a.replan_panels(built, grid, faces, assign(faces, far))
    edit = t2a.edit_plan(built, wanted)
    assert t2a.check_plan(built).ok
    report = t2a.check_edit(edit)
    assert not report.ok
    ((k, bad),) = report.failures()
    assert edit.steps[k].action == "remove" and bad.step in ("above_pick", "pick")
    assert "collision" in bad.reason
    assert f"step (remove) {k}" in report.summary()
    with pytest.raises(t2a.ExecutionError, match="infeasible"):
        edit_program(edit, report)
    forced = edit_program(edit, report, force=True)
    check_urscript(forced)
    assert "# skipped: " + bad.step in forced


def test_a_pull_the_gripper_cannot_hold_fails_at_lift():
    block, _, _ = plan_of(np.ones((1, 1, 1)), "+z")
    apart = t2a.disassembly_plan(block)
    report = t2a.check_edit(apart, pull_limit=10.0)
    assert [c.failure().step for c in report.components] == ["lift", "lift"]
    assert "the gripper holds 10 N" in report.components[0].failure().reason


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 3), st.integers(1, 3), st.integers(1, 3))
def test_the_pull_on_a_panel_is_one_magnet_and_its_weight_and_on_a_cube_grows_with_neighbours(
    nx, ny, nz
):
    plan, _, _ = plan_of(np.ones((nx, ny, nz)), "+z")
    lib = plan.library
    for i, c in enumerate(plan.components):
        force, opened, slid = pull_force(plan, i)
        if c.kind == "panel":
            assert (opened, slid) == (1, 0)
            assert force == pytest.approx(lib.magnet_force + lib.panel_mass * 9.81)
        else:
            x, y, z = c.voxel
            sides = (x > 0) + (x < nx - 1) + (y > 0) + (y < ny - 1)
            # the cube below (or the plate), the one above, a top panel, the sides
            assert opened == 1 + (z < nz - 1) + (z == nz - 1)
            assert slid == sides
    assert grip_hold(t2a.Cell().gripper) > lib.magnet_force
