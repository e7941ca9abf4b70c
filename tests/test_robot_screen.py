"""The cheap screens before the motion check, and the search over table angles."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import t2a.robot.component as component
from robot_plans import block_plan
from t2a.models import AssemblyPlan, Cell, Component, ComponentLibrary, Turntable
from t2a.models.feasibility import FeasibilityReport
from t2a.robot.check import check_plan
from t2a.robot.component import check_component, table_angles
from t2a.robot.context import CheckContext, CheckSettings
from t2a.robot.kinematics import URArm
from t2a.robot.motion import motion_limits
from t2a.robot.screen import screen_plan


@pytest.fixture
def attempts(monkeypatch):
    """Counts the full motion checks (`t2a.robot.pick_place.attempt`) per component."""
    calls: list[int] = []
    real = component.attempt

    def counted(ctx, att, q_prev):
        calls.append(att.index)
        return real(ctx, att, q_prev)

    monkeypatch.setattr(component, "attempt", counted)
    return calls


def _corner_reach(nx: int, edge: float) -> np.ndarray:
    """How far (m) each cube of an ``nx`` x ``nx`` layer reaches from the plate centre."""
    c = (np.arange(nx) - (nx - 1) / 2) * edge
    x, y = np.meshgrid(np.abs(c) + edge / 2, np.abs(c) + edge / 2)
    return np.hypot(x, y).ravel()


def test_cubes_off_the_turntable_are_one_line_and_never_motion_checked(attempts):
    cell = Cell(turntable=Turntable(radius=0.12))
    plan = block_plan(3, 3, 1, top_panels=False, cell=cell)  # only the middle cube fits
    start = time.perf_counter()
    report = check_plan(plan)
    took = time.perf_counter() - start
    off = int((_corner_reach(3, 0.1) > 0.12).sum())
    assert off == 8
    assert [i for i, _ in report.failures()] == [i for i in range(9) if i != 4]
    assert attempts == [4]  # the one cube on the plate, nothing else
    (finding,) = report.findings
    assert finding.cause == "off_plate" and len(finding.components) == off
    lines = report.summary().splitlines()
    assert lines[0] == "8 of 9 components fail:"
    assert len(lines) == 2 and "8 component(s) rest off the turntable's top (0.12 m" in lines[1]
    assert "reaches 0.21 m from the plate centre" in lines[1]
    assert took < 30


def test_screen_plan_names_the_overhang_of_a_1m_square_at_once():
    plan = block_plan(10, 10, 1, top_panels=False)  # 1 m square on the 0.6 m turntable
    start = time.perf_counter()
    (finding,) = screen_plan(plan)
    took = time.perf_counter() - start
    assert len(finding.components) == int((_corner_reach(10, 0.1) > 0.6).sum())
    assert "reaches 0.71 m" in finding.message and "0.6 m radius" in finding.message
    assert took < 5  # about 0.1 s on its own; the machine is shared


def _far_cube(step: float):
    """A cube 2.5 m out at 45 deg on a large table: in reach only when turned to about
    -90 deg (the robot's side), which no quarter turn from 45 deg gives."""
    a = math.radians(45)
    cell = Cell(turntable=Turntable(radius=3.0, step=step))
    return block_plan(
        1, 1, 1, top_panels=False, at=(2.5 * math.cos(a), 2.5 * math.sin(a)), cell=cell
    )


def test_a_cube_reachable_only_between_quarter_turns_is_placed_there(attempts):
    report = check_plan(_far_cube(math.pi / 12))
    assert report.ok, report.summary()
    angle = report.components[0].table_angle
    quarters = math.degrees(angle) / 90
    assert abs(quarters - round(quarters)) > 0.1  # not a quarter turn
    assert -165 <= math.degrees(angle) <= -105  # turned to the robot's side
    assert len(attempts) <= 2
    (turn,) = [s for s in report.segments() if s.kind == "turn"]
    assert turn.table == (0.0, angle)


def test_with_quarter_stops_the_same_cube_is_out_of_reach_in_one_line(attempts):
    report = check_plan(_far_cube(math.pi / 2))
    assert not report.ok and attempts == []
    (finding,) = report.findings
    assert finding.cause == "out_of_reach" and finding.components == (0,)
    ((_, step),) = report.failures()
    assert step.reason.endswith("(turntable at 0 deg; of its 4 angles: 4 out of reach)")


def test_angles_are_tried_from_the_current_one_by_smallest_turn():
    stops = tuple(Turntable().stops().tolist())
    order = [round(math.degrees(a)) for a in table_angles(stops, math.radians(30))]
    assert order[:5] == [30, 45, 15, 60, 0]
    assert sorted(order) == sorted(round(math.degrees(a)) for a in stops)


def test_reports_saved_before_findings_still_load():
    report = check_plan(block_plan(1, 1, 1, top_panels=False))
    data = report.model_dump(mode="json")
    del data["findings"]
    old = FeasibilityReport.model_validate(data)
    assert old.findings == () and old.summary() == report.summary()


def _tall_bin() -> AssemblyPlan:
    """A 0.8 x 0.8 x 1.0 m open box of 10 cm cubes (a bottom and four walls) with one
    panel high on the outer face of its near (-y, facing the robot) and far (+y) walls."""
    lib = ComponentLibrary()
    edge, n, layers = lib.cube_edge, 8, 10
    comps = []
    for k in range(layers):
        for j in range(n):
            for i in range(n):
                if k and 0 < i < n - 1 and 0 < j < n - 1:
                    continue  # hollow above the bottom
                at = [(i - (n - 1) / 2) * edge, (j - (n - 1) / 2) * edge, (k + 0.5) * edge]
                comps.append(
                    Component(
                        kind="structural",
                        t=0,
                        s=0,
                        pose=[*at, 0, 0, 0],
                        approach=[0, 0, -1],
                        voxel=(i, j, k),
                    )
                )
    z = (layers - 1.5) * edge
    for sign, face in ((-1, "-y"), (1, "+y")):
        normal = np.array([0.0, sign, 0.0])
        rot = np.column_stack([np.cross([0, 0, 1], normal), [0, 0, 1], normal])
        y = sign * (n * edge / 2 + lib.panel_thickness / 2)
        comps.append(
            Component(
                kind="panel",
                t=1,
                s=1,
                pose=[0.05, y, z, *Rotation.from_matrix(rot).as_rotvec()],
                approach=-normal,
                voxel=(n // 2, 0 if sign < 0 else n - 1, layers - 2),
                face=face,
            )
        )
    return AssemblyPlan(components=tuple(comps), library=lib, cell=Cell())


@pytest.mark.parametrize("step", [math.pi / 12, math.pi / 2])
def test_the_near_and_far_walls_of_a_tall_bin_are_reached_by_turning(step):
    """Square on, the near wall's upper panel puts the wrist onto the base's axis and
    the far wall's is 1.6 m away; edge-on the arm hits the side walls: both need an
    angle between, which 15 deg stops have and quarter-turn stops do not."""
    plan = _tall_bin()
    cell = Cell(turntable=Turntable(step=step))
    arm = URArm(cell.robot)
    settings = CheckSettings(max_grasp_shift=0.0, max_grasp_tilt=0.0)  # the centred grasp
    ctx = CheckContext(plan, cell, arm, motion_limits(arm.params), settings)
    home = np.asarray(cell.home_q, float)
    panels = range(len(plan.components) - 2, len(plan.components))
    results = [check_component(ctx, i, plan.components[i], home, 0, 0.0)[0] for i in panels]
    if step < math.pi / 2:
        assert all(r.ok for r in results), [r.failure() for r in results]
        for r in results:
            quarters = math.degrees(r.table_angle) / 90
            assert abs(quarters - round(quarters)) > 0.1  # between quarter turns
    else:
        assert not any(r.ok for r in results)
        assert all("of its 4 angles" in r.failure().reason for r in results)


def _block_context():
    plan = block_plan(1, 1, 1, top_panels=False)
    cell = plan.cell
    arm = URArm(cell.robot)
    return plan, CheckContext(plan, cell, arm, motion_limits(arm.params), CheckSettings())


@pytest.mark.parametrize("lift", [1.0, -4.5])  # below the horizontal, either way round
def test_an_arm_folded_below_the_shoulder_that_cannot_get_home_is_stranded(monkeypatch, lift):
    plan, ctx = _block_context()
    calls = []

    def blocked(*args):
        calls.append(args)
        raise component.StepFailure("home", "collision: forearm_link_0 hits S1 stack", np.eye(4))

    monkeypatch.setattr(component, "transit", blocked)
    q = np.asarray(ctx.cell.home_q, float).copy()
    q[1] = lift
    reason = component._stranded(ctx, 0, plan.components[0], 0, 0.0, q)
    assert reason is not None and "folded below the shoulder" in reason
    assert "forearm_link_0 hits S1 stack" in reason and len(calls) == 1


@pytest.mark.parametrize("lift", [-math.pi / 2, -0.2, -math.pi + 0.2])
def test_an_arm_above_the_shoulder_is_never_tested_for_the_way_home(monkeypatch, lift):
    plan, ctx = _block_context()
    monkeypatch.setattr(component, "transit", lambda *args: pytest.fail("tested"))
    q = np.asarray(ctx.cell.home_q, float).copy()
    q[1] = lift
    assert component._stranded(ctx, 0, plan.components[0], 0, 0.0, q) is None
