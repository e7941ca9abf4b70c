"""The PyBullet reference executor builds what was checked and measures it."""

from __future__ import annotations

import pytest
from PIL import Image

import t2a
from robot_plans import block_plan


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
    from t2a.executors.pybullet_sim import simulate
    from t2a.models import Cell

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
