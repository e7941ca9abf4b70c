"""The turntable in check_plan: turns when a side is out of reach, the sweep, refills."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robot_plans import block_plan
from t2a.models import Cell, Component, Turntable
from t2a.robot import UR20, pose_to_matrix
from t2a.robot.check import check_plan
from t2a.robot.collision import CollisionScene, table_turn


def _far_panel_plan(cell: Cell):
    """A 3 x 3 x 3 block with a panel high on its far (+y) side, away from the robot."""
    return block_plan(3, 3, 3, top_panels=False, side_panel=True, cell=cell)


@pytest.fixture(scope="module")
def turned():
    plan = _far_panel_plan(Cell())
    return plan, check_plan(plan)


def test_a_far_side_panel_needs_the_turntable(turned):
    plan, report = turned
    assert report.ok, report.summary()
    panel = report.components[-1]
    assert panel.kind == "panel" and panel.table_angle != 0.0
    assert "the table turns 1 time(s)" in report.summary()
    # without the table the same panel is out of reach
    fixed = check_plan(plan.model_copy(update={"cell": Cell(turntable=None)}))
    assert [i for i, _ in fixed.failures()] == [len(plan.components) - 1]


def test_the_turn_comes_after_the_lift_and_is_timed(turned):
    _, report = turned
    panel = report.components[-1]
    kinds = [(s.kind, s.step) for s in panel.segments]
    turn = kinds.index(("turn", "pre_place"))
    assert kinds[turn - 1] == ("line", "lift")
    seg = panel.segments[turn]
    assert seg.table == (0.0, panel.table_angle)
    np.testing.assert_allclose(seg.q_start, seg.q_end)  # the arm stands still
    assert seg.holding
    assert seg.duration == pytest.approx(Cell().turntable.turn_duration(0.0, panel.table_angle))
    # every later segment runs with the structure turned
    assert all(s.table == (panel.table_angle,) * 2 for s in panel.segments[turn + 1 :])
    assert all(s.table == (0.0, 0.0) for c in report.components[:-1] for s in c.segments)
    assert panel.cycle_time == pytest.approx(sum(s.duration for s in panel.segments) + 1.0)


def test_the_place_pose_puts_the_panel_on_its_turned_target(turned):
    plan, report = turned
    cell, arm = plan.cell, UR20()
    panel, comp = report.components[-1], plan.components[-1]
    place = next(s for s in panel.steps if s.step == "place")
    tcp = pose_to_matrix(cell.base_pose) @ arm.fk(place.q) @ pose_to_matrix(cell.gripper.tcp)
    part = tcp @ np.linalg.inv(panel.grasp(plan.library))
    want = table_turn(panel.table_angle) @ pose_to_matrix(comp.pose)
    np.testing.assert_allclose(part, want, atol=1e-6)


def test_unreachable_everywhere_names_every_stop():
    cell = Cell(turntable=Turntable(radius=3.5))  # a large table, the cube far out on it
    plan = block_plan(1, 1, 1, top_panels=False, at=(3.0, 0.0), cell=cell)
    report = check_plan(plan)
    ((_, step),) = report.failures()
    assert "no joint solution" in step.reason
    assert "of its 24 angles: 24 out of reach" in step.reason


@pytest.mark.parametrize(
    ("cell", "words"),
    [(Cell(), "radius of 0.6 m"), (Cell(turntable=None), "the plate is 1.2 x 1.2 m")],
)
def test_a_cube_beside_the_plate_is_refused(cell, words):
    plan = block_plan(1, 1, 1, top_panels=False, at=(0.7, 0.0), cell=cell)
    ((_, step),) = check_plan(plan).failures()
    assert step.step == "place" and "stands off the plate" in step.reason and words in step.reason


def test_a_quarter_turn_sweeping_into_the_arm_is_a_collision():
    """A tall box beside the waiting arm: turning it a quarter brings it onto the arm."""
    arm = UR20()
    cell = Cell()
    q = np.asarray(cell.home_q, float)
    scene_free = CollisionScene(arm, cell, block_plan(1, 1, 1).library, [])
    # where the wrist is at home, in the build frame
    wrist = pose_to_matrix(cell.base_pose) @ arm.fk(q)
    x, y = wrist[0, 3], wrist[1, 3]
    r = math.hypot(x, y)
    # a component at the same radius a quarter turn before the wrist, at its height
    phi = math.atan2(y, x) - math.pi / 2
    pose = [r * math.cos(phi), r * math.sin(phi), float(wrist[2, 3]), 0, 0, 0]
    box = Component(kind="structural", t=0, s=0, pose=pose, approach=[0, 0, -1], voxel=(0, 0, 0))
    lib = block_plan(1, 1, 1).library
    scene = CollisionScene(arm, cell, lib, [box])
    scene.set_state(placed=1, holding=None, source_parts=True, stack_picked=0)
    assert scene.collisions(q) == []
    hits = scene.turn_collisions(q, 0.0, math.pi / 2, 0.01)
    assert hits and "component 0" in str(hits[0])
    assert scene.table_angle == math.pi / 2
    # turning the other way keeps it clear; an empty plate never collides
    scene.set_state(placed=1, holding=None, source_parts=True, stack_picked=0)
    assert scene.turn_collisions(q, 0.0, -math.pi / 2, 0.01) == []
    assert scene_free.turn_collisions(q, 0.0, math.pi, 0.01) == []


def test_without_refills_an_empty_stack_is_reported():
    plan = block_plan(2, 2, 1, top_panels=True, cell=Cell(s1_count=1, s1_refill_input=None))
    report = check_plan(plan)
    failing = [i for i, _ in report.failures()]
    assert failing == [5]  # the second panel
    assert "empty after 1 panels" in report.failures()[0][1].reason


def test_an_empty_stack_is_refilled_by_the_operator():
    plan = block_plan(2, 2, 1, top_panels=True, cell=Cell(s1_count=1))
    report = check_plan(plan)
    assert report.ok, report.summary()
    assert [c.refill for c in report.components] == [False] * 5 + [True]
    assert "the S1 stack is refilled 1 time(s)" in report.summary()


@given(step=st.floats(0.05, 2 * math.pi))
def test_stops_start_at_zero_and_grow(step):
    stops = Turntable(step=step).stops()
    assert stops[0] == 0.0
    assert np.all(np.diff(np.abs(stops)) >= -1e-12)
    assert np.all((stops > -math.pi) & (stops <= math.pi + 1e-12))
    assert len(stops) == max(1, round(2 * math.pi / step))


@given(a=st.floats(-math.pi, math.pi), b=st.floats(-math.pi, math.pi))
def test_turn_time_grows_with_the_turn(a, b):
    table = Turntable()
    t = table.turn_duration(a, b)
    assert t == pytest.approx(table.turn_duration(b, a))
    if abs(a - b) > 1e-9:
        assert t >= table.settle + abs(a - b) / table.speed
    assert table.turn_duration(a, a) == 0.0


def test_a_gripper_body_of_its_own_size_is_what_collides():
    """`Gripper.body` replaces the model's body box: a wide one hits a neighbour."""
    from t2a.models import Gripper
    from t2a.robot.gripper import gripper_shape

    assert gripper_shape(Gripper()).body == (0.09, 0.07)
    assert gripper_shape(Gripper(body=(0.3, 0.3))).body == (0.3, 0.3)
    with pytest.raises(ValueError, match="two positive lengths"):
        Gripper(body=(0.0, 0.1))
    plan = block_plan(2, 2, 2, top_panels=False, side_panel=True)  # a panel 0.15 m up
    assert check_plan(plan).ok
    huge = Cell(gripper=Gripper(body=(0.6, 0.6)))  # reaches 0.3 m round the tool's axis
    report = check_plan(plan.model_copy(update={"cell": huge}), max_grasp_shift=0.0)
    ((index, _),) = report.failures()  # the side panel: the body hits the plate at every stop
    assert index == len(plan.components) - 1
