"""Repairs of plans the robot cannot build: re-place, move or drop panels, scale down.

The infeasible plans are made on purpose: a one-cube column, 5 cubes tall, in a
cell without a turntable whose base stands 1.5 m from the plate centre, so
panels on the column's far side (+y) are out of the arm's reach while its near
side (-y) is in reach; and a cell whose cube feeder is out of reach.
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.cli.app import main
from t2a.pipeline.repair_moves import (
    compose_placements,
    inverse_placement,
    label_parts,
    other_side,
    place_plan,
    replan_placed,
)

WALL = "make me a wall"

#: The heuristic knows neither a wall nor a beam; it says so.
pytestmark = pytest.mark.filterwarnings("ignore:the heuristic does not recognise")


def _far_cell() -> t2a.Cell:
    base = t2a.Cell().base_pose.copy()
    base[1] = -1.5
    return t2a.Cell(turntable=None, base_pose=base)


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    path = tmp_path_factory.mktemp("mesh") / "column.stl"
    trimesh.creation.box(extents=(0.1, 0.1, 0.5)).export(path)
    return path


def _label(design, direction: str) -> int:
    return next(r.label for r in design.faces.regions if r.direction == direction)


@pytest.fixture(scope="module")
def far_side(column):
    """The column with panels on its far (+y) side: they are out of reach."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the heuristic does not know a wall
        design = t2a.Design.from_mesh(column, WALL, cubes=5, cell=_far_cell())
        design.feedback(f"panels only on label {_label(design, '+y')}")
    assert design.feasible is False
    return design


def _copy(design):
    """An independent copy of a design's conversation state (the stages are shared)."""
    import copy

    d = copy.copy(design)
    d.history = t2a.History.from_dict(design.history.to_dict())
    d._checked = dict(design._checked)
    d.repair_log = list(design.repair_log)
    return d


def test_every_repair_is_checked_and_says_what_it_changes(far_side):
    d = _copy(far_side)
    far, near = _label(d, "+y"), _label(d, "-y")
    tried = d.repairs(every=True)
    assert [r.kind for r in tried] == ["place", "move", "drop"]  # 5 cubes: no scale down
    place, move, drop = tried
    assert all(r.feasible and r.failing == 0 and not r.applied for r in tried)
    assert abs(place.placement[2]) == pytest.approx(math.pi / 2)  # a quarter turn
    assert "turned the structure" in place.description
    assert move.moved == ((far, near),)
    assert f"moved 5 panels from label {far} to label {near}" in move.line()
    assert move.lost == ()  # the panels keep their part
    assert drop.dropped == (far,) and drop.lost == d.assignment.parts  # every panel went
    assert f"dropped 5 panels on label {far}: the " in drop.description
    assert d.plan is far_side.plan and d.feasible is False  # nothing applied


def test_a_repair_budget_stops_the_search_after_the_first_repair(far_side):
    d = _copy(far_side)
    first = d.repairs(every=True, budget=0.0)  # the first one runs, then time is up
    assert [r.kind for r in first] == ["place"] and first[0].feasible
    assert [r.kind for r in d.repairs(every=True, budget=600.0)] == ["place", "move", "drop"]


def test_repair_moves_the_panels_and_undo_steps_back(far_side, tmp_path):
    d = _copy(far_side)
    far, near = _label(d, "+y"), _label(d, "-y")
    revision = d.assignment.revision
    done = d.repair(kinds=("move", "drop"))
    assert done.kind == "move" and done.applied
    assert d.feasible is True and d.assignment.labels == (near,)
    assert d.assignment.revision == revision + 1
    assert d.assignment.feedback.startswith("repair: moved 5 panels")
    panels = [c for c in d.plan.components if c.kind == "panel"]
    assert len(panels) == 5 and {c.face for c in panels} == {"-y"}
    d.save(tmp_path / "run")
    back = t2a.Design.load(tmp_path / "run")
    assert back.repair_log == d.repair_log and back.feasible is True
    report = (tmp_path / "run" / "report.html").read_text()
    assert "<h2>Repairs</h2>" in report and "applied" in report
    d.undo()
    assert d.assignment.labels == (far,) and d.feasible is False


def test_a_placed_structure_keeps_its_place_through_feedback(far_side, tmp_path):
    d = _copy(far_side)
    done = d.repair()
    assert done.kind == "place" and d.feasible is True
    assert d.placement == pytest.approx(done.placement)
    d.feedback(f"panels only on labels {_label(d, '+y')} and {_label(d, '-y')}")
    assert d.plan.labels == tuple(sorted((_label(d, "+y"), _label(d, "-y"))))
    _assert_panels_on_their_cubes(d.plan)
    d.save(tmp_path / "placed")
    back = t2a.Design.load(tmp_path / "placed")
    assert back.placement == pytest.approx(d.placement)
    assert json.loads((tmp_path / "placed" / "design.json").read_text())["summary"]["placement"]


def _assert_panels_on_their_cubes(plan: t2a.AssemblyPlan) -> None:
    """Every panel lies on the face of its cube (pitch / 2 + half a panel out), in one frame."""
    cubes = {c.voxel: np.asarray(c.pose[:3]) for c in plan.components if c.kind == "structural"}
    half = plan.library.cube_edge / 2 + plan.library.panel_thickness / 2
    for c in plan.components:
        if c.kind == "panel":
            gap = np.asarray(c.pose[:3]) - cubes[c.voxel]
            assert np.linalg.norm(gap) == pytest.approx(half, abs=1e-6)
            assert np.allclose(gap / half, -np.asarray(c.approach), atol=1e-6)


def test_cli_repair_applies_the_first_repair_that_works(column, tmp_path, capsys):
    cell = tmp_path / "far.json"
    cell.write_text(_far_cell().model_dump_json())
    args = ["run", WALL, "--mesh", str(column), "--cubes", "5", "--cell", str(cell)]
    args += ["--assigner", "random", "--assigner-option", "count=1"]
    args += ["--assigner-option", "seed=4"]  # draws the far side's label
    assert main([*args, "--out", str(tmp_path / "as-is")]) == 3
    err = capsys.readouterr().err
    assert "repair: turned the structure" in err and "(--repair applies it)" in err
    assert not (tmp_path / "as-is" / "program.script").exists()
    assert main([*args, "--out", str(tmp_path / "fixed"), "--repair"]) == 0
    out = capsys.readouterr().out
    assert "repair: turned the structure" in out and "the plan is feasible" in out
    assert (tmp_path / "fixed" / "program.script").exists()


def test_cli_exits_3_when_no_repair_saves_the_plan(column, tmp_path, capsys):
    feeder = t2a.Cell().s0_pose.copy()
    feeder[0] += 2.0  # the cube feeder out of reach: every cube fails at its pick
    cell = tmp_path / "feeder.json"
    cell.write_text(t2a.Cell(s0_pose=feeder).model_dump_json())
    args = ["run", WALL, "--mesh", str(column), "--cubes", "5", "--cell", str(cell)]
    assert main([*args, "--out", str(tmp_path / "x"), "--repair"]) == 3
    err = capsys.readouterr().err
    assert "cannot build" in err and "no repair" in err


@pytest.mark.slow
def test_scale_down_by_whole_cubes_until_the_far_end_is_in_reach(tmp_path):
    path = tmp_path / "beam.stl"
    trimesh.creation.box(extents=(0.1, 0.8, 0.1)).export(path)  # a beam along y
    design = t2a.Design.from_mesh(path, "make me a beam", cubes=8, cell=_far_cell())
    assert design.feasible is False  # its far cube is 1.85 m from the base
    done = design.repair(kinds=("scale",))
    assert done.kind == "scale" and done.cubes == (8, 5)
    assert [r.cubes for r in design.repair_log] == [(8, 7), (8, 6), (8, 5)]
    assert design.feasible is True and design.grid.count == 5
    assert design.options.cubes == 5 and design.assignment.revision == 0


def test_unknown_repair_kinds_are_refused(far_side):
    with pytest.raises(t2a.T2AError, match=r"unknown repair kind.*place, move, drop, scale"):
        _copy(far_side).repairs(kinds=("shrink",))


# --- the geometry of repairs, without the robot -----------------------------------------
@pytest.fixture(scope="module")
def stool():
    return t2a.Design.from_prompt("make me a stool", cubes=5, check_robot=False)


placements = st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-math.pi, math.pi))


@settings(max_examples=25, deadline=None)
@given(first=placements, then=placements)
def test_placements_compose_and_undo(stool, first, then):
    plan = stool.plan
    twice = place_plan(place_plan(plan, first), then)
    once = place_plan(plan, compose_placements(first, then))
    back = place_plan(place_plan(plan, first), inverse_placement(first))
    for a, b in zip(twice.components, once.components):
        assert np.allclose(_matrix(a.pose), _matrix(b.pose), atol=1e-9)
    for c, b in zip(plan.components, back.components):
        assert np.allclose(_matrix(c.pose), _matrix(b.pose), atol=1e-9)


def _matrix(pose: np.ndarray) -> np.ndarray:
    from t2a.robot.frames import pose_to_matrix

    return pose_to_matrix(pose)


@settings(max_examples=10, deadline=None)
@given(placement=placements)
def test_replanning_a_placed_plan_keeps_cubes_and_panels_together(stool, placement):
    placed = place_plan(stool.plan, placement)
    plan = replan_placed(placed, stool.grid, stool.faces, stool.assignment, placement)
    assert len(plan.components) == len(stool.plan.components)
    _assert_panels_on_their_cubes(plan)
    expect = place_plan(
        t2a.replan_panels(stool.plan, stool.grid, stool.faces, stool.assignment), placement
    )
    for a, b in zip(plan.components, expect.components):
        assert np.allclose(a.pose, b.pose, atol=1e-9)


def test_the_other_side_of_a_board_and_the_part_it_serves(stool):
    faces = stool.faces
    seat = stool.assignment.labels[0]
    assert label_parts(stool.assignment, faces) == {seat: "seat"}
    side = next(r.label for r in faces.regions if r.direction == "+x" and r.label is not None)
    inner = other_side(faces, side, set())
    assert inner is not None and faces.region(inner).direction == "-x"
    assert other_side(faces, side, {inner}) != inner
    assert other_side(faces, seat, set()) is None  # the seat's underside is not labeled
