"""The PyBullet executor carries out an edit or a disassembly: parts come off onto their stacks."""

from __future__ import annotations

import numpy as np
import pytest

import t2a
from assembly_fixtures import assign, faces_of, grid_of, labels_facing
from robot_plans import block_plan
from t2a.executors.pybullet_edit import simulate_edit

#: the build simulation's bound (tests/test_executor_pybullet.py): m and rad
BOUND, ANGLE = 0.005, 0.01


@pytest.fixture(scope="module")
def chair():
    """The 6-cube chair with seat and backrest panels edited to seat only, simulated."""
    design = t2a.Design.from_prompt("make me a chair", check_robot=False, cubes=6, loads="none")
    regions = {r.label: r for r in design.faces.regions}
    seat = next(label for label, r in regions.items() if r.parts and r.parts[0] == "seat")
    seat_only = t2a.Assignment(prompt="a chair", labels=(seat,), method="rule")
    wanted = t2a.replan_panels(design.plan, design.grid, design.faces, seat_only)
    edit = t2a.edit_plan(design.plan, wanted)
    report = t2a.check_edit(edit)
    sim = t2a.get_executor("pybullet").execute(edit, None, report)
    backrest = {
        i
        for i, c in enumerate(design.plan.components)
        if c.kind == "panel" and "backrest" in regions[c.label].parts
    }
    return edit, report, sim, backrest


def test_the_chair_edit_runs_without_fault_within_the_build_bound(chair):
    edit, report, sim, _ = chair
    assert report.ok, report.summary()
    assert sim.ok, sim.message
    assert sim.message.startswith("all steps placed")
    assert [c.index for c in sim.components] == list(range(len(edit.steps)))
    assert [c.action for c in sim.components] == [s.action for s in edit.steps]
    for c in sim.components:
        assert c.placed and c.position_error < BOUND and c.angle_error < ANGLE, c
        assert c.contacts == ()
    assert sim.stats["max_position_error"] < BOUND
    assert sim.stats["sim_time"] >= report.total_time


def test_every_backrest_panel_is_pulled_off_onto_the_s1_stack(chair):
    edit, _, sim, backrest = chair
    cell = edit.built.cell
    # the backrest panels come off, and the seat panels in their way come off and back
    moved = dict(edit.moved)
    assert backrest and {s.index for s in edit.removals} == backrest | set(moved)
    for i, j in moved.items():
        back = np.asarray(sim.details["final_positions"][j])
        assert np.linalg.norm(back - edit.built.components[i].pose[:3]) < BOUND
    landed = sim.details["stack_positions"]
    assert sorted(landed) == [k for k, s in enumerate(edit.steps) if s.action == "remove"]
    heights = []
    for k, xyz in landed.items():
        step = edit.steps[k]
        assert step.stack == 1
        # on the stack, at its slot's height, one panel above the one before it
        np.testing.assert_allclose(xyz[:2], cell.s1_pose[:2], atol=BOUND)
        assert np.linalg.norm(np.asarray(xyz) - step.stack_pose[:3]) < BOUND
        heights.append(xyz[2])
    steps = np.diff(heights)
    np.testing.assert_allclose(steps, edit.built.library.panel_thickness, atol=1e-3)


def test_the_parts_that_stay_do_not_move_and_the_placed_ones_hold(chair):
    edit, _, sim, _ = chair
    assert sim.stats["max_kept_error"] < BOUND
    assert sim.stats["max_kept_settled"] < BOUND
    assert sim.stats["max_final_error"] < BOUND
    final = sim.details["final_positions"]
    # what stands at the end is the wanted chair, every part at its pose
    assert sorted(final) == list(range(len(edit.wanted.components)))
    for j, xyz in final.items():
        target = edit.wanted.components[j].pose[:3]
        assert np.linalg.norm(np.asarray(xyz) - target) < BOUND
    for c in sim.components:
        if c.action == "place":
            assert c.settled_displacement < BOUND


def test_the_report_survives_json(chair):
    _, _, sim, _ = chair
    back = t2a.ExecutionReport.model_validate_json(sim.model_dump_json())
    assert [c.action for c in back.components] == [c.action for c in sim.components]
    assert back.stats == sim.stats


def test_a_disassembly_of_a_block_empties_the_plate_into_both_stacks():
    """A 2x2x2 block with its top panels; S1 holds 3, so the operator empties it once."""
    grid = grid_of(np.ones((2, 2, 2), bool))
    faces = faces_of(grid)
    cell = t2a.Cell(s1_count=3)
    block = t2a.plan_assembly(grid, faces, assign(faces, labels_facing(faces, "+z")), cell=cell)
    apart = t2a.disassembly_plan(block)
    assert any(s.operator == "empty" for s in apart.steps)
    report = t2a.check_edit(apart)
    assert report.ok, report.summary()
    sim = simulate_edit(apart, report, settle=0.2)
    assert sim.ok, sim.message
    assert sim.details["final_positions"] == {}
    assert len(sim.components) == len(block.components)
    landed = sim.details["stack_positions"]
    for k, step in enumerate(apart.steps):
        c = sim.components[k]
        assert c.action == "remove" and c.placed and c.position_error < BOUND and not c.contacts
        where = cell.s0_pose if step.component.kind == "structural" else cell.s1_pose
        np.testing.assert_allclose(landed[k][:2], where[:2], atol=BOUND)
        assert np.linalg.norm(np.asarray(landed[k]) - step.stack_pose[:3]) < BOUND


def test_a_panel_taken_off_after_a_table_turn_lands_on_the_stack():
    """A cube far out on +y with a panel on its far side: the table turns to reach the
    panel; the cube, turned with the table, is then taken off from where it stands."""
    plan = block_plan(1, 1, 1, top_panels=False, side_panel=True, at=(0.0, 0.45))
    apart = t2a.disassembly_plan(plan)
    report = t2a.check_edit(apart)
    assert report.ok, report.summary()
    angle = report.components[0].table_angle
    assert abs(angle) > 1.0
    sim = simulate_edit(apart, report, settle=0.0)
    assert sim.ok, sim.message
    assert sim.stats["table_angle"] == pytest.approx(angle)
    for k, step in enumerate(apart.steps):
        c = sim.components[k]
        assert c.placed and c.position_error < BOUND and c.angle_error < ANGLE
        assert (
            np.linalg.norm(np.asarray(sim.details["stack_positions"][k]) - step.stack_pose[:3])
            < BOUND
        )


def test_a_removal_the_check_failed_leaves_its_part_on_the_plate():
    """A panel between two cubes 0.2 m apart cannot come off with the far cube standing:
    the simulation skips the failed step and the part is still there at the end."""
    grid = grid_of(np.asarray([[[1]], [[0]], [[0]], [[1]]], bool))
    faces = faces_of(grid)
    facing = labels_facing(faces, "+x")
    built = t2a.plan_assembly(grid, faces, assign(faces, facing))
    far = tuple(r.label for r in faces.regions if r.label in facing and r.centroid[0] > 0)
    edit = t2a.edit_plan(built, t2a.replan_panels(built, grid, faces, assign(faces, far)))
    report = t2a.check_edit(edit)
    ((k, _),) = report.failures()
    sim = simulate_edit(edit, report, settle=0.0)
    assert not sim.ok and f"steps not placed: [{k}]" in sim.message
    assert not sim.components[k].placed and k not in sim.details["stack_positions"]


def test_a_report_of_another_edit_is_refused(chair):
    edit, report, _, _ = chair
    with pytest.raises(t2a.ExecutionError, match=r"check it with t2a\.check_edit"):
        simulate_edit(t2a.disassembly_plan(edit.wanted), report)


def test_the_rtde_executor_still_runs_builds_only(chair):
    edit, report, _, _ = chair
    with pytest.raises(t2a.ExecutionError, match="runs builds only, not an edit"):
        t2a.get_executor("rtde").execute(edit, None, report)
