"""check_plan: reachability, collisions, the checked motion and its timing."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from robot_plans import block_plan
from t2a.models import AssemblyPlan, Cell, Component
from t2a.robot import UR20, pose_to_matrix
from t2a.robot.check import check_plan
from t2a.robot.collision import inside_corners, table_turn
from t2a.robot.gripper import grasp_candidates, grasp_offset
from t2a.robot.report import STEPS, ComponentCheck, FeasibilityReport


@pytest.fixture(scope="module")
def small_plan() -> AssemblyPlan:
    return block_plan(2, 2, 2, side_panel=True, top_panels=True)


@pytest.fixture(scope="module")
def report(small_plan) -> FeasibilityReport:
    return check_plan(small_plan)


def test_a_small_block_with_panels_passes(report, small_plan):
    assert report.ok, report.summary()
    assert len(report.components) == len(small_plan.components)
    for c in report.components:
        assert [s.step for s in c.steps] == list(STEPS)
        assert c.cycle_time > 0
    assert report.total_time == pytest.approx(
        sum(c.cycle_time for c in report.components) + sum(s.duration for s in report.final)
    )
    assert "pass" in report.summary()


def test_is_exported_lazily():
    assert t2a.check_plan is check_plan
    assert t2a.FeasibilityReport is FeasibilityReport


def test_place_step_puts_the_part_on_its_target(report, small_plan):
    """The TCP at 'place', through the grasp, puts the component frame on its (turned) pose."""
    arm = UR20()
    cell = small_plan.cell
    base = pose_to_matrix(cell.base_pose)
    tcp = pose_to_matrix(cell.gripper.tcp)
    for check, comp in zip(report.components, small_plan.components):
        place = next(s for s in check.steps if s.step == "place")
        tcp_build = base @ arm.fk(place.q) @ tcp
        part = tcp_build @ np.linalg.inv(check.grasp(small_plan.library))
        target = table_turn(check.table_angle) @ pose_to_matrix(comp.pose)
        np.testing.assert_allclose(part[:3, 3], target[:3, 3], atol=1e-6)
        # the part's normal (z) agrees; its yaw may differ by the symmetry's quarter turns
        np.testing.assert_allclose(part[:3, 2], target[:3, 2], atol=1e-6)


def test_panel_on_a_vertical_face_is_approached_horizontally(report, small_plan):
    i = next(k for k, c in enumerate(small_plan.components) if c.face == "+y")
    check = report.components[i]
    pre = next(s for s in check.steps if s.step == "pre_place")
    place = next(s for s in check.steps if s.step == "place")
    # back in the build frame: undo the robot base and the turntable's turn
    build = np.linalg.inv(table_turn(check.table_angle)) @ pose_to_matrix(small_plan.cell.base_pose)
    p_pre = (build @ pose_to_matrix(pre.tcp))[:3, 3]
    p_place = (build @ pose_to_matrix(place.tcp))[:3, 3]
    move = p_place - p_pre
    np.testing.assert_allclose(move, [0, -small_plan.cell.safe_height, 0], atol=1e-9)
    tcp_z = (build @ pose_to_matrix(place.tcp))[:3, 2]
    np.testing.assert_allclose(tcp_z, [0, -1, 0], atol=1e-9)  # TCP z = -panel normal


def test_motion_stays_within_the_joint_limits(report):
    arm = UR20()
    tl = report.timeline(dt=0.01)
    assert np.all(tl.q >= arm.lower - 1e-9) and np.all(tl.q <= arm.upper + 1e-9)
    dq = np.abs(np.diff(tl.q, axis=0)) / np.maximum(np.diff(tl.t), 1e-9)[:, None]
    moving = np.diff(tl.t) > 1e-6
    assert np.all(dq[moving] <= arm.velocity * 1.02)
    assert tl.t[-1] == pytest.approx(report.total_time, rel=1e-6)
    assert [e[1] for e in tl.events[:2]] == ["close", "open"]
    # consecutive segments join where the previous one ended
    segs = list(report.segments())
    for a, b in itertools.pairwise(segs):
        np.testing.assert_allclose(a.path[-1], b.path[0], atol=1e-9)


def test_five_centimetre_cubes_pass():
    rep = check_plan(block_plan(2, 2, 2, edge=0.05, side_panel=True))
    assert rep.ok, rep.summary()


def test_side_panel_too_low_for_the_wrist_is_reported():
    """A 5 cm side panel on the bottom layer: the 10 cm wrist would hit the plate."""
    rep = check_plan(block_plan(1, 1, 1, edge=0.05, side_panel=True, top_panels=False))
    ((index, step),) = rep.failures()
    assert index == 1 and "plate" in step.reason


def test_report_round_trips_through_json(report):
    again = FeasibilityReport.model_validate_json(report.model_dump_json())
    assert again == report


def test_out_of_reach_component_is_named_with_pose_and_reason():
    cell = Cell(plate_size=(6.0, 6.0), turntable=None)  # on the plate, beyond the arm
    plan = block_plan(1, 1, 1, top_panels=False, cell=cell)
    far = Component(
        kind="structural",
        t=0,
        s=0,
        pose=[2.6, 0, 0.05, 0, 0, 0],
        approach=[0, 0, -1],
        voxel=(9, 0, 0),
    )
    plan = plan.model_copy(update={"components": (*plan.components, far)})
    rep = check_plan(plan)
    assert not rep.ok
    ((index, step),) = rep.failures()
    assert index == 1 and step.step == "pre_place" and not step.reachable
    assert "no joint solution" in step.reason
    with pytest.raises(t2a.FeasibilityError, match=r"component 1 \(structural at 2.600"):
        rep.raise_if_infeasible()


def test_source_out_of_reach_fails_every_cube():
    cell = Cell(s0_pose=[3.0, 0.0, 0.05, 0, 0, 0])
    rep = check_plan(block_plan(2, 1, 1, top_panels=False, cell=cell))
    assert [s.step for _, s in rep.failures()] == ["above_pick", "above_pick"]


def test_overlapping_component_is_a_collision():
    plan = block_plan(1, 1, 1, top_panels=False)
    twin = plan.components[0].model_copy(update={"voxel": (0, 0, 1)})
    rep = check_plan(plan.model_copy(update={"components": (*plan.components, twin)}))
    ((index, step),) = rep.failures()
    assert index == 1 and step.reachable and not step.collision_free
    assert "collision" in step.reason and "component 0" in step.reason


def test_cube_from_the_panel_source_is_refused():
    plan = block_plan(1, 1, 1, top_panels=False)
    bad = plan.components[0].model_copy(update={"s": 1})
    with pytest.raises(t2a.FeasibilityError, match="S0"):
        check_plan(plan.model_copy(update={"components": (bad,)}))


def test_empty_panel_stack_is_reported():
    cell = Cell(s1_count=1, s1_refill_input=None)
    rep = check_plan(block_plan(1, 1, 1, top_panels=True, side_panel=True, cell=cell))
    fails = rep.failures()
    assert len(fails) == 1 and "stack is empty" in fails[0][1].reason


def test_home_outside_the_limits_is_an_error():
    # refused when the cell is made (and again in any plan that holds it), not at the check
    with pytest.raises(ValueError, match="home_q joint 3 is 4 rad, outside the ur20 limits"):
        Cell(home_q=[0, 0, 4.0, 0, 0, 0])


def test_speed_scales_the_build_time():
    plan = block_plan(1, 1, 1, top_panels=False)
    slow = check_plan(plan, speed=0.25).total_time
    fast = check_plan(plan, speed=1.0).total_time
    assert fast < slow
    assert math.isfinite(fast)


def test_placing_from_below_is_an_unsupported_step():
    plan = block_plan(1, 1, 1, top_panels=False)
    cube = plan.components[0]
    under = Component(
        kind="panel",
        t=1,
        s=1,
        pose=[*cube.pose[:2], -0.0025, np.pi, 0, 0],
        approach=[0, 0, 1],
        voxel=(0, 0, 0),
        face="-z",
    )
    rep = check_plan(plan.model_copy(update={"components": (cube, under)}))
    ((index, step),) = rep.failures()
    assert index == 1 and step.step == "pre_place" and "from below" in step.reason


# --- off-centre and tilted grasps --------------------------------------------------


def _vertical_panel_rotation() -> np.ndarray:
    """A panel on a -y face: x along build x, y up, normal (z) towards -y."""
    return np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])


def test_grasp_candidates_move_up_first_on_a_vertical_panel():
    lib = t2a.ComponentLibrary()
    rot = _vertical_panel_rotation()
    cands = grasp_candidates(lib, rot, max_shift=0.3, max_tilt=math.radians(30))
    shift, tilt = cands[0]
    up = rot[:, :2] @ shift
    np.testing.assert_allclose(up, [0, 0, 0.3 * lib.panel_size[1]], atol=1e-12)
    np.testing.assert_allclose(tilt, 0)
    # every shift stays within the openings: at most 0.3 of a side per axis
    for s, _ in cands:
        assert np.all(np.abs(s) <= 0.3 * np.array(lib.panel_size) + 1e-12)
    # the tilted ones bring the tool down onto the panel, by at most the limit
    tilted = [(s, t) for s, t in cands if np.linalg.norm(t) > 0]
    assert tilted
    for s, t in tilted:
        g = rot @ grasp_offset("panel", lib, 0, s, t)[:3, :3]
        assert g[2, 2] < 0  # TCP z has a downward component
        assert math.acos(np.clip(-g[:, 2] @ rot[:, 2], -1, 1)) <= math.radians(30) + 1e-9
    # a horizontal panel gets shifts only
    flat = grasp_candidates(lib, np.eye(3))
    assert flat and all(np.linalg.norm(t) == 0 for _, t in flat)


@settings(max_examples=60, deadline=None)
@given(
    sx=st.floats(-0.03, 0.03),
    sy=st.floats(-0.03, 0.03),
    tx=st.floats(-0.5, 0.5),
    ty=st.floats(-0.5, 0.5),
    k_pick=st.integers(0, 3),
    k_place=st.integers(0, 3),
)
def test_the_pick_grips_the_point_the_place_needs(sx, sy, tx, ty, k_pick, k_place):
    """Held as picked, the part lands on its target at place, turned only by its symmetry."""
    lib = t2a.ComponentLibrary()
    check = ComponentCheck(
        index=0,
        kind="panel",
        pose=np.zeros(6),
        steps=(),
        grasp_yaw=(k_pick, k_place),
        grasp_shift=(sx, sy),
        grasp_tilt=(tx, ty),
    )
    target = pose_to_matrix([0.3, -0.2, 0.55, 1.0, 0.2, -0.4])
    tcp = target @ check.grasp(lib, "place")
    part = tcp @ np.linalg.inv(check.grasp(lib, "pick"))
    np.testing.assert_allclose(part[:3, 3], target[:3, 3], atol=1e-9)
    np.testing.assert_allclose(part[:3, 2], target[:3, 2], atol=1e-9)
    turn = target[:3, :3].T @ part[:3, :3]
    angle = math.atan2(turn[1, 0], turn[0, 0])
    quarters = angle / (math.pi / 2)
    assert abs(quarters - round(quarters)) < 1e-9


def test_a_centred_grasp_is_recorded_as_zero(report):
    assert all(
        c.grasp_shift == (0.0, 0.0) and c.grasp_tilt == (0.0, 0.0) for c in report.components
    )


def test_panels_meeting_at_an_inside_corner_are_found():
    """A seat panel and the backrest panel above it overlap by one thickness, no more."""
    lib = t2a.ComponentLibrary()
    t = lib.panel_thickness
    seat = Component(
        kind="panel",
        t=1,
        s=1,
        pose=[0, 0.15, 0.5 + t / 2, 0, 0, 0],
        approach=[0, 0, -1],
        voxel=(0, 1, 4),
        face="+z",
    )
    back = Component(
        kind="panel",
        t=1,
        s=1,
        pose=[0, 0.2 - t / 2, 0.55, math.pi / 2, 0, 0],
        approach=[0, 1, 0],
        voxel=(0, 2, 5),
        face="-y",
    )
    apart = Component(
        kind="panel",
        t=1,
        s=1,
        pose=[0.3, 0.15, 0.5 + t / 2, 0, 0, 0],
        approach=[0, 0, -1],
        voxel=(0, 1, 4),
        face="+z",
    )
    assert inside_corners((seat, apart, back), lib, 0.001) == {2: (0,)}
    assert inside_corners((seat, apart), lib, 0.001) == {}
