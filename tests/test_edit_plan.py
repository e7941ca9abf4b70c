"""edit_plan and disassembly_plan: what comes off, what goes on, in what order, onto which stack."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy import ndimage

import t2a
from assembly_fixtures import assign, chair, faces_of, grid_of, labels_facing, shelf
from t2a.errors import Blocker


def key(c, offset=(0, 0, 0)):
    """A component's identity: kind, voxel (moved by ``offset``), face."""
    return (c.kind, tuple(int(v) + o for v, o in zip(c.voxel, offset)), c.face)


def keys(plan):
    return {key(c) for c in plan.components}


def plan_of(occ, *directions, cell=None, pitch=0.1):
    grid = grid_of(occ, pitch)
    faces = faces_of(grid)
    return t2a.plan_assembly(
        grid, faces, assign(faces, labels_facing(faces, *directions)), cell=cell
    )


def sound(state):
    """The codes of what is wrong with a state's order, but for parts that would not move."""
    return {v.code for v in t2a.verify_sequence(state)} - {"blocked"}


@pytest.fixture(scope="module")
def chairs():
    """The parametric chair with seat and backrest panels, and with seat panels only."""
    design = t2a.Design.from_prompt("make me a chair", check_robot=False, cubes=6)
    by_part = {
        r.parts[0]: r.label for r in design.faces.regions if r.label in design.assignment.labels
    }
    assert set(by_part) == {"seat", "backrest"}
    seat_only = t2a.Assignment(prompt="a chair", labels=(by_part["seat"],), method="rule")
    both = design.plan
    seat = t2a.replan_panels(both, design.grid, design.faces, seat_only)
    return both, seat, by_part


def test_seat_only_removes_exactly_the_backrest_panels_top_down(chairs):
    both, seat, labels = chairs
    edit = t2a.edit_plan(both, seat)
    back = {i for i, c in enumerate(both.components) if c.label == labels["backrest"]}
    # the lowest backrest panels slide out over the seat: the seat panels in their
    # way come off first and go back on at their poses; nothing else moves
    moved = {i for i, _ in edit.moved}
    assert moved and all(both.components[i].label == labels["seat"] for i in moved)
    assert {s.index for s in edit.removals} == back | moved
    assert {s.index for s in edit.placements} == {j for _, j in edit.moved}
    assert len(edit.kept) + len(edit.moved) == len(seat.components)
    gone = [s.component for s in edit.removals if s.index in back]
    layers = [c.voxel[2] for c in gone]
    assert layers == sorted(layers, reverse=True)  # top-down
    assert all(s.component.kind == "panel" and s.stack == 1 for s in edit.steps)
    final = edit.state(len(edit.steps))
    assert keys(final) == keys(seat)
    for c in final.components:  # every part where the wanted plan has it
        twin = next(w for w in seat.components if key(w) == key(c))
        np.testing.assert_allclose(c.pose, twin.pose, atol=1e-9)
    # every state on the way is supported and the checked ones stand
    assert all(not sound(edit.state(k)) for k in range(len(edit.steps) + 1))
    assert edit.stable and edit.checks[-1].step == len(edit.steps) - 1
    # the panels go onto S1, one panel thickness higher each, and the moved ones
    # are picked back off the top
    lib, cell = both.library, both.cell
    start, n_off = edit.stacks_before.panels, len(edit.removals)
    assert [s.slot for s in edit.removals] == list(range(start + 1, start + n_off + 1))
    heights = np.array([s.stack_pose[2] for s in edit.removals])
    np.testing.assert_allclose(np.diff(heights), lib.panel_thickness)
    top = cell.s1_pose[2] - (cell.s1_count - edit.removals[-1].slot) * lib.panel_thickness
    assert heights[-1] == pytest.approx(top)
    assert [s.slot for s in edit.placements] == list(
        range(start + n_off, start + n_off - len(edit.placements), -1)
    )
    assert edit.stacks_after.panels == start + len(back)
    assert edit.stacks_after.cubes == edit.stacks_before.cubes


def test_without_moving_panels_the_seat_panels_in_the_way_are_named(chairs):
    both, seat, labels = chairs
    with pytest.raises(t2a.EditError, match=r"panel on -y .* cannot come off: its way out") as info:
        t2a.edit_plan(both, seat, move_panels=False)
    assert info.value.blockers
    for b in info.value.blockers:
        c = both.components[b.step]
        assert (b.plan, b.kind, b.voxel) == ("built", "panel", c.voxel)
        assert c.label == labels["seat"]


def test_the_reverse_edit_puts_the_backrest_panels_back_in_build_order(chairs):
    both, seat, labels = chairs
    edit = t2a.edit_plan(seat, both)
    back = [i for i, c in enumerate(both.components) if c.label == labels["backrest"]]
    placed = [s.index for s in edit.placements]
    assert placed == sorted(placed)  # the wanted plan's build order
    assert set(placed) == set(back) | {j for _, j in edit.moved}
    assert {s.index for s in edit.removals} == {i for i, _ in edit.moved}
    assert keys(edit.state(len(edit.steps))) == keys(both)
    assert all(not sound(edit.state(k)) for k in range(len(edit.steps) + 1))
    assert edit.stable
    # picked from the top of S1, the stack going down one panel at a time
    fill = edit.stacks_before.panels + len(edit.removals)
    assert [s.slot for s in edit.placements] == list(range(fill, fill - len(placed), -1))
    # components that stay are the built plan's own, at their poses
    final = edit.state(len(edit.steps)).components
    assert all(c is seat.components[i] for c, (i, _) in zip(final, edit.kept))


def test_disassembly_empties_the_plate_and_fills_the_stacks_back(chairs):
    both, _, _ = chairs
    cell = both.cell
    undo = t2a.disassembly_plan(both)
    assert undo.kind == "disassembly" and not undo.kept and not undo.placements
    assert sorted(s.index for s in undo.steps) == list(range(len(both.components)))
    assert [s.index for s in undo.steps] == list(range(len(both.components)))[::-1]
    assert undo.state(len(undo.steps)).components == ()
    assert undo.stacks_after == t2a.StackFill(cubes=cell.s0_count, panels=cell.s1_count)
    assert all(not sound(undo.state(k)) for k in range(0, len(undo.steps) + 1, 7))
    for s in undo.steps:  # each back on its own stack
        assert s.stack == (1 if s.component.kind == "panel" else 0)
    assert not undo.operator_notes


def test_a_disassembly_stands_exactly_where_its_build_stands(chairs):
    both, _, _ = chairs
    n = len(both.components)
    undo = t2a.disassembly_plan(both, check_stability="steps")
    build = t2a.check_stability(both, sequence="steps")
    falls = {c.step for c in build.checks if not c.stable}
    # after removal step s, the plate holds the build's first n - s - 1 components
    for check in undo.checks:
        assert check.stable == (n - check.step - 2 not in falls)
    if falls:  # the state the build first falls in is where taking it apart stops
        assert undo.first_unstable_step == n - max(falls) - 2


def test_a_small_panel_stack_is_emptied_by_the_operator_when_full(chairs):
    both, _, _ = chairs
    small = both.model_copy(update={"cell": both.cell.model_copy(update={"s1_count": 10})})
    n_panels = int((small.types == 1).sum())
    undo = t2a.disassembly_plan(
        small, check_stability=False, stacks=t2a.StackFill(cubes=0, panels=3)
    )
    empties = [k for k, s in enumerate(undo.steps) if s.operator == "empty"]
    assert len(empties) == len(undo.operator_notes) == (3 + n_panels - 1) // 10
    assert all(s.slot <= 10 for s in undo.steps if s.stack == 1)
    assert f"empty the panel stack S1 before step {empties[0]}" in undo.operator_notes[0]
    assert undo.steps[empties[0]].slot == 1
    assert undo.stacks_after.panels == (3 + n_panels - 1) % 10 + 1
    with pytest.raises(t2a.PlanError, match=r"cannot hold 11 panels: it holds 10 when full"):
        t2a.disassembly_plan(small, stacks=t2a.StackFill(cubes=0, panels=11))


def test_an_edit_round_trips_through_json(chairs):
    both, seat, _ = chairs
    edit = t2a.edit_plan(both, seat)
    again = t2a.EditPlan.model_validate_json(edit.model_dump_json())
    assert again == edit
    assert again.state(3) == edit.state(3)
    data = edit.model_dump(mode="json")
    data["kept"] = data["kept"][1:]
    with pytest.raises(ValueError, match="must name every component of the built plan once"):
        t2a.EditPlan.model_validate(data)


def test_a_shelf_gets_a_third_board_after_the_panels_in_its_way_come_off():
    two, three = plan_of(shelf(tiers=2), "+z"), plan_of(shelf(tiers=3), "+z")
    edit = t2a.edit_plan(two, three)
    removed = [s.component for s in edit.removals]
    # the corner panels of the old top board are where the legs go on up
    assert {(c.kind, c.voxel[2], c.face) for c in removed} == {("panel", 7, "+z")}
    assert len(removed) == 4
    legs = {c.voxel[:2] for c in removed}
    assert legs == {(0, 0), (0, 2), (3, 0), (3, 2)}
    placed = [s.component for s in edit.placements]
    assert {c.voxel[2] for c in placed if c.kind == "structural"} == set(range(8, 12))
    cube_layers = [c.voxel[2] for c in placed if c.kind == "structural"]
    assert cube_layers == sorted(cube_layers)  # bottom-up
    assert keys(edit.state(len(edit.steps))) == keys(three)
    assert all(not sound(edit.state(k)) for k in range(len(edit.steps) + 1))
    assert edit.stable
    assert all(c.step >= len(removed) - 1 for c in edit.checks)


def test_the_same_object_on_a_grid_a_whole_cube_off_keeps_everything():
    occ = shelf(tiers=1)
    built = plan_of(occ, "+z")
    grid = grid_of(occ)
    moved = t2a.VoxelGrid(
        occupancy=np.pad(occ, ((2, 0), (0, 0), (0, 0))), origin=grid.origin - [0.2, 0, 0], pitch=0.1
    )
    faces = faces_of(moved)
    wanted = t2a.plan_assembly(moved, faces, assign(faces, labels_facing(faces, "+z")))
    edit = t2a.edit_plan(built, wanted)
    assert edit.offset == (-2, 0, 0) and not edit.steps
    assert len(edit.kept) == len(built.components)


def test_plans_for_other_cells_libraries_or_grids_are_refused_with_what_differs():
    built = plan_of(shelf(tiers=1), "+z")
    other_cell = plan_of(shelf(tiers=1), "+z", cell=t2a.Cell(s1_count=80))
    with pytest.raises(
        t2a.PlanError, match=r"different cells: s1_count is 100 in the built plan and 80"
    ):
        t2a.edit_plan(built, other_cell)
    finer = plan_of(shelf(tiers=1), "+z", pitch=0.05)
    with pytest.raises(
        t2a.PlanError, match=r"different component libraries: cube_edge is 0.1 .* 0.05"
    ):
        t2a.edit_plan(built, finer)
    grid = grid_of(shelf(tiers=1))
    half = t2a.VoxelGrid(
        occupancy=grid.occupancy, origin=np.add(grid.origin, [0.05, 0, 0]), pitch=0.1
    )
    faces = faces_of(half)
    shifted = t2a.plan_assembly(half, faces, assign(faces, ()))
    with pytest.raises(
        t2a.PlanError, match=r"\(0.05, 0.0, 0.0\) m from the built plan's, not a whole"
    ):
        t2a.edit_plan(built, shifted)


def test_a_cube_that_stays_but_would_hang_names_the_cube_it_rests_on():
    occ = np.zeros((2, 1, 2), bool)
    occ[0, 0, :] = True  # a column at x = 0
    built = plan_of(occ)
    new = np.zeros_like(occ)
    new[1, 0, :] = True
    new[0, 0, 1] = True  # the top cube now hangs from a column at x = 1
    wanted = plan_of(new)
    with pytest.raises(t2a.EditError, match=r"would hang .* cube at voxel \(0, 0, 1\)") as info:
        t2a.edit_plan(built, wanted)
    bottom = next(i for i, c in enumerate(built.components) if c.voxel == (0, 0, 0))
    assert info.value.blockers == (Blocker("built", bottom, "structural", (0, 0, 0)),)
    assert "cube at voxel (0, 0, 0)" in str(info.value)


def test_a_cube_under_a_cube_that_stays_slides_out_sideways():
    occ = np.ones((2, 1, 2), bool)
    built = plan_of(occ)
    new = occ.copy()
    new[0, 0, 0] = False  # the top cube at x = 0 now hangs from its neighbour
    edit = t2a.edit_plan(built, plan_of(new))
    (step,) = edit.steps
    assert step.action == "remove" and step.component.voxel == (0, 0, 0)
    np.testing.assert_allclose(step.component.approach, [1.0, 0.0, 0.0])  # out along -x
    assert t2a.verify_sequence(edit.state(0)) == []
    assert edit.stable


def test_a_panel_that_stays_in_the_way_of_a_removal_is_named():
    # the chair's front backrest panels slide out over the seat: its panels trap them
    grid = grid_of(chair())
    faces = faces_of(grid)
    seat = [r.label for r in faces.regions if r.direction == "+z" and r.faces[:, 2].max() == 3]
    front = [r.label for r in faces.regions if r.direction == "+y" and r.faces[:, 2].min() >= 4]
    both = t2a.plan_assembly(grid, faces, assign(faces, seat + front))
    seat_only = t2a.plan_assembly(grid, faces, assign(faces, seat))
    with pytest.raises(t2a.EditError, match=r"panel on \+y of voxel .* cannot come off") as info:
        t2a.edit_plan(both, seat_only, move_panels=False)
    assert info.value.blockers
    for b in info.value.blockers:
        c = both.components[b.step]
        assert b.plan == "built" and c.kind == b.kind == "panel" and c.voxel == b.voxel
        assert c.label in seat  # a seat panel, which stays


def test_check_stability_takes_only_the_documented_values(chairs):
    both, seat, _ = chairs
    every = t2a.edit_plan(both, seat, check_stability="steps")
    assert [c.step for c in every.checks] == list(range(len(every.steps)))
    assert t2a.edit_plan(both, seat, check_stability=False).checks == ()
    with pytest.raises(t2a.PlanError, match=r"check_stability must be True, False, 'cubes' or"):
        t2a.edit_plan(both, seat, check_stability="layers")
    with pytest.raises(t2a.PlanError, match="nothing to take apart"):
        t2a.disassembly_plan(both.model_copy(update={"components": ()}))


def _grounded(occ):
    labels, _ = ndimage.label(occ)
    keep = np.unique(labels[:, :, 0])
    return np.isin(labels, keep[keep > 0]) & occ


_SHAPE = (3, 3, 3)
_grids = hnp.arrays(bool, _SHAPE)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=_grids, keep=_grids, extra=_grids, top=st.booleans())
def test_applying_an_edit_gives_the_wanted_structure_through_supported_states(a, keep, extra, top):
    # the wanted structure keeps some of the built one's cubes and adds others
    a = _grounded(a)
    b = _grounded((a & keep) | (extra & ~a))
    if not a.any() or not b.any():
        return
    dirs = ("+z",) if top else ()
    built, wanted = plan_of(a, *dirs), plan_of(b, *dirs)
    try:
        edit = t2a.edit_plan(built, wanted, check_stability=False)
    except t2a.EditError as exc:
        assert exc.blockers
        for blocker in exc.blockers:
            plan = built if blocker.plan == "built" else wanted
            assert key(plan.components[blocker.step])[:2] == (blocker.kind, blocker.voxel)
        return
    have = keys(built)
    for step in edit.steps:
        if step.action == "remove":
            have.remove(key(step.component))
        else:
            assert key(step.component, edit.offset) not in have
            have.add(key(step.component, edit.offset))
    assert have == keys(wanted)
    for k in range(len(edit.steps) + 1):
        assert keys(edit.state(k)) <= keys(built) | keys(wanted)
        assert not {"unsupported", "no-cube"} & sound(edit.state(k))
    # nothing is in the way of a part that moves (parts that stay may sit tight)
    for state in (edit.state(0), edit.state(len(edit.steps))):
        assert all(v.step < len(edit.kept) for v in t2a.verify_sequence(state))
