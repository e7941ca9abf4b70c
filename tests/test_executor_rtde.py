"""rtde: segment by segment on a controller; live tests only with T2A_RTDE_HOST."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

import t2a
from robot_plans import block_plan
from t2a.executors import validate_urscript
from t2a.executors.rtde import HOST_VARIABLE, rtde_host, run_rtde
from test_executor_turntable_script import with_turns


class _FakeControl:
    """Records the calls an RTDEControlInterface would receive."""

    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def setTcp(self, tcp):
        self.calls.append(("tcp", tuple(tcp)))

    def moveJ(self, q, speed, acc):
        self.calls.append(("movej", tuple(q)))
        return True

    def moveL(self, pose, speed, acc):
        self.calls.append(("movel", tuple(pose)))
        return True

    def sendCustomScript(self, text):
        self.calls.append(("script", text))
        return True

    def stopScript(self):
        self.calls.append(("stop",))


def test_runs_every_checked_segment_in_order():
    plan = block_plan(1, 1, 1, top_panels=True)
    report = t2a.check_plan(plan)
    fake = _FakeControl()
    count = run_rtde(plan, report, control=fake)
    segs = list(report.segments())
    assert count == len(segs)
    moves = [c for c in fake.calls if c[0] in ("movej", "movel")][1:]
    for call, seg in zip(moves, segs):
        assert call[0] == ("movej" if seg.kind == "transit" else "movel")
        target = seg.q_end if seg.kind == "transit" else seg.tcp_end
        np.testing.assert_allclose(call[1], target)
    scripts = [c[1] for c in fake.calls if c[0] == "script"]
    assert sum("rq_close_and_wait()" in s for s in scripts) == len(plan.components)
    assert all(s.startswith("def t2a_gripper():") for s in scripts)


def test_turns_are_sent_as_handshake_scripts():
    """The table goes to 0 before any move and to each checked angle at its turn."""
    plan = block_plan(2, 1, 1, top_panels=False)
    report = with_turns(t2a.check_plan(plan), {1: math.pi / 2})
    fake = _FakeControl()
    count = run_rtde(plan, report, control=fake)
    assert count == len(list(report.segments()))
    kinds = [c[0] if c[0] != "script" else c[1].splitlines()[0] for c in fake.calls]
    turns = [i for i, k in enumerate(kinds) if k == "def t2a_turn():"]
    assert len(turns) == 2 and turns[0] < kinds.index("movej")
    texts = [fake.calls[i][1] for i in turns]
    assert all(validate_urscript(t) == [] for t in texts)
    assert texts[0].count("def t2a_turn_table(target):") == 1
    assert texts[0].splitlines()[-2:] == ["  t2a_turn_table(0)", "end"]
    assert texts[1].splitlines()[-2:] == ["  t2a_turn_table(90000)", "end"]
    # the turn comes after component 1's lift: after its close, before its pre_place move
    closes = [i for i, c in enumerate(fake.calls) if c[0] == "script" and "rq_close" in c[1]]
    assert closes[1] < turns[1]
    lift = next(s for s in report.components[1].segments if s.step == "lift")
    assert fake.calls[turns[1] - 1][0] == "movel"
    np.testing.assert_allclose(fake.calls[turns[1] - 1][1], lift.tcp_end)


def test_no_host_is_a_clear_error(monkeypatch):
    monkeypatch.delenv(HOST_VARIABLE, raising=False)
    with pytest.raises(t2a.ExecutionError, match=HOST_VARIABLE):
        rtde_host()


@pytest.mark.skipif(not os.environ.get(HOST_VARIABLE), reason=f"set {HOST_VARIABLE} to a URSim")
def test_live_controller(fresh_plugins):  # pragma: no cover - needs a controller
    plan = block_plan(1, 1, 1, top_panels=False)
    rep = t2a.get_executor("rtde").execute(plan, None, None)
    assert rep.ok
