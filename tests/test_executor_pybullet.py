"""The PyBullet reference executor builds what was checked and measures it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

import t2a
from robot_plans import block_plan
from t2a.executors.pybullet_sim import simulate
from t2a.models import Cell, Turntable
from t2a.robot.collision import table_turn
from t2a.robot.kinematics import pose_to_matrix
from t2a.robot.report import turn_angles


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    plan = block_plan(2, 1, 1, side_panel=True)
    report = t2a.check_plan(plan)
    gif = tmp_path_factory.mktemp("sim") / "build.gif"
    sim = t2a.get_executor("pybullet").execute(plan, None, report, gif=str(gif), frame_period=4.0)
    return plan, report, sim, gif


def test_every_component_lands_within_5_mm(built):
    plan, _, sim, _ = built
    assert sim.ok, sim.message
    assert len(sim.components) == len(plan.components)
    for c in sim.components:
        assert c.placed and c.position_error < 0.005 and c.angle_error < 0.01
        assert c.contacts == ()
        assert c.settled_displacement < 0.005


def test_stats_and_frames(built):
    _, report, sim, gif = built
    assert sim.stats["sim_time"] >= report.total_time
    assert sim.stats["real_time_factor"] > 0
    assert sim.files == (str(gif),)
    with Image.open(gif) as im:
        assert im.n_frames >= 2 and im.size == (320, 240)


def test_unplanned_contact_is_reported():
    """The checked motion run in a cell whose feeder stands 4 cm higher: the fingers
    close 4 cm deep in the part, which lands 4 cm off and is still in them at retreat."""
    plan = block_plan(1, 1, 1, top_panels=False)
    report = t2a.check_plan(plan)
    pose = plan.cell.s0_pose.copy()
    pose[2] += 0.04
    sim = simulate(plan, report, Cell(s0_pose=pose), settle=0.0)
    assert not sim.ok
    (result,) = sim.components
    assert any(c.startswith("gripper") for c in result.contacts), result.contacts
    assert not result.placed and abs(result.position_error - 0.04) < 0.005
    assert "unplanned contacts: [0]" in sim.message


# --- the turntable ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def turned():
    """A cube far out on +y with a panel on its far side: the check turns the table for it."""
    plan = block_plan(1, 1, 1, top_panels=False, side_panel=True, at=(0.0, 0.45))
    report = t2a.check_plan(plan)
    sim = simulate(plan, report, settle=0.5)
    return plan, report, sim


def test_the_far_panel_needs_a_turn(turned):
    _, report, _ = turned
    assert report.ok, report.summary()
    turns = [s for s in report.segments() if s.kind == "turn"]
    assert len(turns) == 1 and turns[0].component == 1
    assert turns[0].table[0] == 0.0 and abs(turns[0].table[1]) > 1.0
    assert report.components[0].table_angle == 0.0
    assert report.components[1].table_angle == turns[0].table[1]


def test_the_arm_stands_still_while_the_table_turns(turned):
    plan, report, _ = turned
    tl = report.timeline(0.01, plan.cell.turntable)
    k = next(i for i, s in enumerate(report.segments()) if s.kind == "turn")
    turn = list(report.segments())[k]
    rows = np.flatnonzero(tl.segment == k)
    assert np.ptp(tl.q[rows], axis=0).max() == 0.0
    assert tl.t[rows[-1]] - tl.t[rows[0]] == pytest.approx(turn.duration)
    angles = tl.table[rows]
    assert angles[0] == turn.table[0] and angles[-1] == pytest.approx(turn.table[1])
    assert np.all(np.diff(angles) * np.sign(turn.table[1]) >= 0)
    # before the turn the table is at 0, after it at the new angle
    assert np.all(tl.table[: rows[0]] == 0.0)
    assert np.all(tl.table[rows[-1] + 1 :] == turn.table[1])


def test_turned_build_lands_on_turned_targets(turned):
    _, report, sim = turned
    assert sim.ok, sim.message
    for c in sim.components:
        assert c.placed and c.position_error < 0.005 and c.angle_error < 0.01
        assert c.contacts == ()
        assert c.settled_displacement < 0.005
    assert sim.stats["sim_time"] >= report.total_time
    assert sim.stats["real_time_factor"] > 0


def test_parts_placed_before_the_turn_turn_with_the_table(turned):
    plan, report, sim = turned
    angle = report.components[-1].table_angle
    assert sim.stats["table_angle"] == pytest.approx(angle)
    final = np.asarray(sim.details["final_positions"][0])
    cube = pose_to_matrix(plan.components[0].pose)
    assert np.linalg.norm(final - (table_turn(angle) @ cube)[:3, 3]) < 0.005
    assert np.linalg.norm(final - cube[:3, 3]) > 0.5  # it did move with the table
    assert sim.stats["max_final_error"] < 0.005


def test_a_fixed_plate_holds_parts_beyond_the_turntable_radius():
    """Without a turntable the plate is the square one: a cube outside the disc stands."""
    cell = Cell(turntable=None)
    plan = block_plan(1, 1, 1, top_panels=False, cell=cell, at=(0.5, 0.5))
    assert np.hypot(0.5, 0.5) > Cell().turntable.radius
    report = t2a.check_plan(plan)
    assert report.ok and not any(s.kind == "turn" for s in report.segments())
    sim = simulate(plan, report, settle=0.5)
    assert sim.ok, sim.message
    (c,) = sim.components
    assert c.position_error < 0.005 and c.settled_displacement < 0.005
    assert sim.stats["table_angle"] == 0.0 and sim.stats["max_final_error"] < 0.005
    # on the turntable's round top the same cube would stand beyond the edge: refused
    on_disc = block_plan(1, 1, 1, top_panels=False, at=(0.5, 0.5))
    ((_, step),) = t2a.check_plan(on_disc).failures()
    assert "stands off the plate" in step.reason


def test_a_turning_report_needs_a_cell_with_a_turntable(turned):
    plan, report, _ = turned
    with pytest.raises(t2a.ExecutionError, match="the cell has none"):
        simulate(plan, report, Cell(turntable=None), settle=0.0)


@settings(max_examples=60, deadline=None)
@given(
    start=st.floats(-math.pi, math.pi),
    delta=st.floats(-2 * math.pi, 2 * math.pi),
    speed=st.floats(0.1, 3.0),
    acceleration=st.floats(0.1, 6.0),
)
def test_turn_angles_follow_the_tables_profile(start, delta, speed, acceleration):
    """From start to end in the table's turn time, monotonic, never faster than its speed."""
    table = Turntable(speed=speed, acceleration=acceleration)
    end = start + delta
    duration = table.turn_duration(start, end)
    t = np.linspace(0.0, duration, 400)
    for profile in (table, None):
        a = turn_angles(start, end, t, duration, profile)
        assert a[0] == pytest.approx(start, abs=1e-9)
        assert a[-1] == pytest.approx(end, abs=1e-9)
        assert np.all(np.diff(a) * np.sign(delta) >= -1e-12)
        assert np.all(np.minimum(start, end) - 1e-9 <= a) and np.all(
            a <= np.maximum(start, end) + 1e-9
        )
    if abs(delta) > 1e-6:
        rate = np.abs(np.diff(turn_angles(start, end, t, duration, table)) / np.diff(t))
        assert rate.max() <= speed * (1 + 1e-6)


def test_the_last_panel_of_a_stack_and_the_refill_after_it_are_placed():
    """Two panels a stack: the second is its last (on the stand), the third needs a refill."""
    plan = block_plan(3, 1, 1, top_panels=True, cell=Cell(s1_count=2))
    report = t2a.check_plan(plan)
    assert report.ok, report.summary()
    assert [c.refill for c in report.components] == [False] * 5 + [True]
    sim = simulate(plan, report, settle=0.0)
    assert sim.ok, sim.message
    assert all(c.placed and c.position_error < 0.005 for c in sim.components)
