"""Placement search: move the structure on the plate to where the arm reaches it."""

from __future__ import annotations

import math

import numpy as np

import t2a
from robot_plans import block_plan
from t2a.models import Cell
from t2a.robot.placement import apply_placement, search_placement


def test_apply_placement_moves_poses_and_approaches():
    plan = block_plan(1, 1, 1, side_panel=True, top_panels=False)
    moved = apply_placement(plan, 0.2, -0.1, math.pi / 2)
    cube, panel = moved.components
    np.testing.assert_allclose(cube.pose[:3], [0.2, -0.1, 0.05], atol=1e-12)
    # the +y panel turned a quarter: its approach was -y, now +x
    np.testing.assert_allclose(panel.approach, [1, 0, 0], atol=1e-12)
    assert panel.voxel == plan.components[1].voxel and panel.face == "+y"


def test_reachable_structure_stays_where_it_is():
    plan = block_plan(2, 2, 1, top_panels=False)
    found = search_placement(plan)
    assert (found.x, found.y, found.yaw) == (0.0, 0.0, 0.0)
    assert found.reachable == found.total == 4


def test_search_brings_a_far_structure_into_reach():
    cell = Cell(plate_size=(3.0, 3.0), turntable=None)  # a fixed plate: no turn helps
    plan = block_plan(2, 1, 1, top_panels=False, at=(1.4, 1.0), cell=cell)
    assert not t2a.check_plan(plan).ok
    report = t2a.check_plan(plan, search_placement=True)
    assert report.ok, report.summary()
    assert report.placement != (0.0, 0.0, 0.0)


def test_with_a_turntable_the_footprint_stays_on_the_round_top():
    cell = Cell()  # the default turntable, radius 0.6 m
    plan = block_plan(4, 2, 1, top_panels=False, cell=cell)
    found = search_placement(plan)
    moved = apply_placement(plan, found.x, found.y, found.yaw)
    corners = np.array([c.pose[:2] for c in moved.components])
    reach = np.hypot(np.abs(corners[:, 0]) + 0.05, np.abs(corners[:, 1]) + 0.05).max()
    assert reach <= cell.turntable.radius + 1e-9
    assert found.reachable == found.total
