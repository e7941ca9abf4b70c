"""URScript: the program runs what was checked; the validator; sanitized comments."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from robot_plans import block_plan
from t2a.executors import GripperCalls, sanitize_comment, urscript_program, validate_urscript
from t2a.models import Component
from t2a.robot import UR20, matrix_to_pose, pose_to_matrix

_NUM = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"


@pytest.fixture(scope="module")
def plan():
    return block_plan(2, 1, 1, side_panel=True)


@pytest.fixture(scope="module")
def report(plan):
    return t2a.check_plan(plan)


@pytest.fixture(scope="module")
def program(plan, report):
    return urscript_program(plan, report, comments=["make me a chair"])


def _numbers(text: str) -> np.ndarray:
    return np.array([float(x) for x in re.findall(_NUM, text)])


def test_program_is_valid_and_complete(program, report):
    assert validate_urscript(program) == []
    lines = program.splitlines()
    assert lines[0] == "def t2a_build():" and lines[-1] == "end"
    for call in (
        "set_tcp(p[",
        "set_target_payload(",
        "rq_activate_and_wait()",
        "rq_move_and_wait(",
    ):
        assert call in program
    segs = list(report.segments())
    assert program.count("movej(") == 1 + sum(s.kind == "transit" for s in segs)
    assert program.count("movel(") == sum(s.kind == "line" for s in segs)
    assert program.count("rq_close_and_wait()") == len(report.components)


def test_moves_are_the_checked_solutions(program, report):
    """movej targets are the checked joints; movel poses are the TCP in Base."""
    arm = UR20()
    tcp = pose_to_matrix(report.tcp)
    moves = [ln.strip() for ln in program.splitlines() if ln.strip().startswith("move")][1:]
    for line, seg in zip(moves, report.segments()):
        values = _numbers(line.split(")")[0])
        if seg.kind == "transit":
            assert line.startswith("movej")
            np.testing.assert_allclose(values[:6], seg.q_end, atol=2e-6)
        else:
            assert line.startswith("movel")
            expected = matrix_to_pose(arm.fk(seg.q_end) @ tcp)
            got = pose_to_matrix(values[:6])
            np.testing.assert_allclose(got, pose_to_matrix(expected), atol=1e-5)


def test_payload_changes_when_carrying(program):
    payloads = re.findall(r"set_target_payload\((" + _NUM + ")", program)
    masses = [float(m) for m in payloads]
    assert masses[0] < masses[1] and masses[1] > masses[2]


def test_person_text_only_in_comments(plan, report):
    evil = 'nice chair\n  popup("x")\nend\ndef evil():\n  socket_open("1.2.3.4", 9)'
    text = urscript_program(plan, report, comments=[evil])
    assert validate_urscript(text) == []
    for line in text.splitlines():
        code = line.split("#", 1)[0]
        assert "popup" not in code and "socket_open" not in code and "evil" not in code
    assert text.count("\nend") == 1


@settings(max_examples=50, deadline=None)
@given(st.text(max_size=300))
def test_sanitized_comments_are_one_printable_line(text):
    out = sanitize_comment(text)
    assert "\n" not in out and "\r" not in out
    assert all(32 <= ord(ch) < 127 for ch in out)
    assert len(out) <= 163


def test_infeasible_plan_is_refused_unless_forced(plan):
    far = Component(
        kind="structural",
        t=0,
        s=0,
        pose=[2.6, 0, 0.05, 0, 0, 0],
        approach=[0, 0, -1],
        voxel=(9, 0, 0),
    )
    bad_plan = plan.model_copy(update={"components": (*plan.components, far)})
    rep = t2a.check_plan(bad_plan)
    with pytest.raises(t2a.ExecutionError, match=f"component {len(plan.components)} "):
        urscript_program(bad_plan, rep)
    text = urscript_program(bad_plan, rep, force=True)
    assert validate_urscript(text) == []
    assert "# skipped: place: it stands off the plate" in text


def test_replaced_gripper_functions(plan, report):
    mine = GripperCalls(
        setup=("my_gripper_init()",),
        open="my_open({width})",
        close="my_close({force})",
        release="my_open({width})",
        functions=("my_gripper_init", "my_open", "my_close"),
    )
    text = urscript_program(plan, report, gripper=mine)
    assert "rq_" not in text and "my_close(100)" in text and "my_open(0.04)" in text
    assert validate_urscript(text, functions=mine.functions) == []
    assert any("unknown function 'my_open'" in p for p in validate_urscript(text))


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("", "empty"),
        ("  movej([0,0,0,0,0,0])\nend\n", "must start with 'def"),
        ("def a():\n  sleep(1)\n", "must end with 'end'"),
        ("def a():\nsleep(1)\nend\n", "indented"),
        ("def a():\n  socket_open(1, 2)\nend\n", "unknown function 'socket_open'"),
        ('def a():\n  sleep("1")\nend\n', "string literals"),
        ("def a():\n  movel(p[0, 0, 0], a=1, v=1)\nend\n", "six numbers"),
        ("def a():\n  movej([0, 0, 0], a=1, v=1)\nend\n", "six joint values"),
        ("def a():\n  sleep((1)\nend\n", "unbalanced"),
        ("def a():\n  x = 1\nend\n", "unexpected name 'x'"),
        ("def a():\n  sleep(nan)\nend\n", "non-finite"),
    ],
)
def test_validator_finds_problems(text, problem):
    assert any(problem in p for p in validate_urscript(text)), validate_urscript(text)


def test_executor_writes_the_program(plan, report, tmp_path, fresh_plugins):
    out = tmp_path / "run" / "program.script"
    result = t2a.get_executor("urscript").execute(plan, None, report, path=str(out))
    assert result.ok and out.read_text() == result.program
    assert list(out.parent.iterdir()) == [out]  # no temporary file left behind
    with pytest.raises(t2a.T2AError, match="bad option"):
        t2a.get_executor("urscript").execute(plan, None, report, colour="red")


def test_bad_program_name_is_refused(plan, report):
    with pytest.raises(t2a.ExecutionError, match="identifier"):
        urscript_program(plan, report, name="my program")
