"""The turntable in URScript: one helper, a turn to 0 first, one call per checked turn."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from robot_plans import block_plan
from t2a.executors import GripperCalls, TurntableCalls, urscript_program, validate_urscript
from t2a.executors.urscript import turntable_script
from t2a.executors.validate import check_urscript
from t2a.models import Cell, Turntable
from t2a.robot.report import ComponentCheck, FeasibilityReport

_HELPER = "def t2a_turn_table(target):"


def with_turns(report: FeasibilityReport, turns: dict[int, float]) -> FeasibilityReport:
    """``report`` with a turn to ``turns[i]`` (rad) after component ``i``'s lift.

    Every later segment runs at the new angle and each component's ``table_angle``
    is the angle it is placed at, as `t2a.check_plan` writes them.
    """
    table = Turntable()
    angle = 0.0
    comps: list[ComponentCheck] = []
    for c in report.components:
        segs = []
        for seg in c.segments:
            segs.append(seg.model_copy(update={"table": (angle, angle)}))
            if seg.step == "lift" and c.index in turns:
                end = turns[c.index]
                q = seg.q_end
                turn = seg.model_copy(
                    update={
                        "kind": "turn",
                        "step": "pre_place",
                        "holding": True,
                        "path": np.stack([q, q]),
                        "tcp_start": seg.tcp_end,
                        "tcp_end": seg.tcp_end,
                        "length": 0.0,
                        "speed": 0.0,
                        "duration": table.turn_duration(angle, end),
                        "table": (angle, end),
                    }
                )
                segs.append(turn)
                angle = end
        comps.append(c.model_copy(update={"segments": tuple(segs), "table_angle": angle}))
    final = tuple(s.model_copy(update={"table": (angle, angle)}) for s in report.final)
    return report.model_copy(update={"components": tuple(comps), "final": final})


@pytest.fixture(scope="module")
def plan():
    return block_plan()


@pytest.fixture(scope="module")
def report(plan):
    rep = t2a.check_plan(plan)
    assert rep.ok
    return rep


@pytest.fixture(scope="module")
def turned(report):
    return with_turns(report, {1: math.pi / 2, 3: -math.pi / 2, 5: 0.0})


def _code(text: str) -> list[str]:
    return [ln.split("#", 1)[0].strip() for ln in text.splitlines()]


def test_turns_are_written_in_order(plan, turned):
    text = urscript_program(plan, turned)
    assert validate_urscript(text) == []
    lines = text.splitlines()
    assert lines[0] == "def t2a_build():" and lines[1] == "  " + _HELPER
    assert text.count(_HELPER) == 1
    assert "# checked build time" in text
    code = _code(text)
    first_move = next(i for i, ln in enumerate(code) if ln.startswith("movej("))
    assert code.index("t2a_turn_table(0)") < first_move
    calls = [ln for ln in lines if ln.strip().startswith("t2a_turn_table(")]
    assert calls == [
        "  t2a_turn_table(0)  # table to 0 before any motion",
        "  t2a_turn_table(90000)  # turn",
        "  t2a_turn_table(-90000)  # turn",
        "  t2a_turn_table(0)  # turn",
    ]


def test_each_turn_comes_after_the_lift_and_before_pre_place(plan, turned):
    """A turn sits between its component's close (lift) and its pre_place move."""
    lines = urscript_program(plan, turned).splitlines()
    for i, ln in enumerate(lines):
        if ln.endswith("# turn"):
            assert lines[i - 1].endswith("# lift")
            assert lines[i + 1].strip().startswith("movej(") and lines[i + 1].endswith(
                "# pre_place"
            )
    # the arm's moves are unchanged: one movej per transit, one movel per line
    segs = list(turned.segments())
    text = "\n".join(lines)
    assert text.count("movej(") == 1 + sum(s.kind == "transit" for s in segs)
    assert text.count("movel(") == sum(s.kind == "line" for s in segs)


def test_the_helper_uses_the_cells_registers(plan, turned):
    cell = plan.cell.model_copy(
        update={"turntable": Turntable(angle_register=30, request_register=70, done_register=71)}
    )
    text = urscript_program(plan, turned, cell)
    assert validate_urscript(text) == []
    assert "write_output_integer_register(30, target)" in text
    assert "write_output_boolean_register(70, True)" in text
    assert "while not read_input_boolean_register(71):" in text
    assert "write_output_boolean_register(70, False)" in text
    assert "while read_input_boolean_register(71):" in text


def test_no_turns_no_helper(plan, report):
    text = urscript_program(plan, report)
    assert validate_urscript(text) == []
    assert "t2a_turn_table" not in text and "register" not in text


def test_a_turn_needs_a_turntable(plan, turned):
    fixed = plan.cell.model_copy(update={"turntable": None})
    with pytest.raises(t2a.ExecutionError, match="cell has none"):
        urscript_program(plan, turned, fixed)


def test_motion_checked_at_another_angle_is_refused(plan, report):
    """A turn whose later segments still claim angle 0 is an inconsistent report."""
    turned = with_turns(report, {2: math.pi / 2})
    comps = list(turned.components)
    comps[4] = comps[4].model_copy(
        update={
            "segments": tuple(s.model_copy(update={"table": (0.0, 0.0)}) for s in comps[4].segments)
        }
    )
    bad = turned.model_copy(update={"components": tuple(comps)})
    with pytest.raises(t2a.ExecutionError, match="component 4 was checked with the table at 0"):
        urscript_program(plan, bad)
    wrong_place = turned.model_copy(
        update={
            "components": tuple(
                c.model_copy(update={"table_angle": 0.0}) if c.index == 2 else c
                for c in turned.components
            )
        }
    )
    with pytest.raises(t2a.ExecutionError, match="component 2 is placed with the table at 90"):
        urscript_program(plan, wrong_place)


def test_replaced_turntable_calls(plan, turned):
    mine = TurntableCalls(
        define=(),
        turn="my_table_goto({angle})",
        functions=("my_table_goto",),
    )
    text = urscript_program(plan, turned, turntable=mine)
    assert "t2a_turn_table" not in text and "register" not in text
    assert "my_table_goto(0)" in text and "my_table_goto(1.570796)" in text
    assert "my_table_goto(-1.570796)" in text
    assert validate_urscript(text, functions=GripperCalls().functions + mine.functions) == []
    assert any("unknown function 'my_table_goto'" in p for p in validate_urscript(text))


def test_replaced_definition_is_written_and_validated(plan, turned):
    mine = TurntableCalls(
        define=(
            "def table_to(mdeg):",
            "  write_output_integer_register({angle_register}, mdeg)",
            "  set_standard_digital_out(3, True)",
            "  while not read_input_boolean_register({done_register}):",
            "    sleep(0.01)",
            "  end",
            "  set_standard_digital_out(3, False)",
            "end",
        ),
        turn="table_to({millidegrees})",
    )
    text = urscript_program(plan, turned, turntable=mine)
    assert "  def table_to(mdeg):" in text and "table_to(90000)" in text
    assert validate_urscript(text) == []
    evil = mine.model_copy(update={"define": (*mine.define[:-1], '  popup("hi")', "end")})
    with pytest.raises(t2a.ExecutionError, match="string literals"):
        check_urscript(urscript_program(plan, turned, turntable=evil))


def test_executor_option_for_turntable_calls(plan, turned, fresh_plugins):
    mine = TurntableCalls(
        define=(), turn="my_table_goto({millidegrees})", functions=("my_table_goto",)
    )
    rep = t2a.get_executor("urscript").execute(plan, None, turned, turntable=mine)
    assert "my_table_goto(90000)" in rep.program
    rep = t2a.get_executor("urscript").execute(plan, None, turned)
    assert rep.program.count(_HELPER) == 1


def test_turntable_script_is_a_whole_program():
    text = turntable_script(TurntableCalls(), Turntable(), -math.pi / 2)
    assert validate_urscript(text) == []
    lines = text.splitlines()
    assert lines[0] == "def t2a_turn():" and lines[1] == "  " + _HELPER
    assert lines[-2:] == ["  t2a_turn_table(-90000)", "end"]


def test_non_finite_angle_is_refused():
    with pytest.raises(t2a.ExecutionError, match="non-finite"):
        turntable_script(TurntableCalls(), Turntable(), float("nan"))


_HELPER_TEXT = """def a():
  def t2a_turn_table(target):
    write_output_integer_register(24, target)
    write_output_boolean_register(64, True)
    while not read_input_boolean_register(64):
      sync()
    end
    write_output_boolean_register(64, False)
  end
  t2a_turn_table(90000)
end
"""


def test_validator_accepts_the_helper():
    assert validate_urscript(_HELPER_TEXT) == []


@pytest.mark.parametrize(
    ("old", "new", "problem"),
    [
        ("      sync()\n    end\n", "      sync()\n", "line 2: this 'def' block is never closed"),
        ("  end\n  t2a_turn", "  t2a_turn", "never closed with 'end'"),
        (
            "      sync()",
            "      socket_open(1, 2)",
            "line 6: call to unknown function 'socket_open'",
        ),
        ("      sync()", '      textmsg("hi")', "line 6: string literals"),
        ("(24, target)", "(24, other)", "line 3: unexpected name 'other'"),
        (
            "  t2a_turn_table(90000)",
            "  t2a_turn_table(target)",
            "line 10: unexpected name 'target'",
        ),
        ("  t2a_turn_table(90000)", "  turn_it(90000)", "unknown function 'turn_it'"),
        ("(24, target)", "(24, nan)", "non-finite"),
        ("while not read", "while not not read", "unexpected name 'not'"),
        ("while not read_input_boolean_register(64):", "while True:", "must be a function call"),
        (
            "while not read_input_boolean_register(64):",
            "while x == 1:",
            "line 5: unexpected name 'x'",
        ),
        (
            "def t2a_turn_table(target):",
            'def t2a_turn_table("t"):',
            "line 2: a function definition",
        ),
        ("def t2a_turn_table(target):", "def movej(target):", "redefine a built-in"),
        ("def t2a_turn_table(target):", "def t2a_turn_table(a):", "argument name 'a' is reserved"),
        ("      sync()\n", "      sync()\n      def b():\n      end\n", "defined at the top"),
        ("  t2a_turn_table(90000)", "  t2a_turn_table(90000) sleep(1)", "one function call"),
        ("  t2a_turn_table(90000)\n", "  t2a_turn_table(90000)\n  end\n", "'end' closes no"),
    ],
)
def test_validator_stays_strict_about_blocks(old, new, problem):
    assert old in _HELPER_TEXT
    text = _HELPER_TEXT.replace(old, new, 1)
    problems = validate_urscript(text)
    assert any(problem in p for p in problems), problems


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(_HELPER_TEXT.splitlines()[1:-1]), max_size=20))
def test_validator_balances_any_mix_of_lines(body):
    """Shuffled helper lines pass exactly when every def/while is closed in order."""
    text = "def a():\n" + "\n".join(body) + "\nend\n"
    problems = validate_urscript(text)
    defs = sum(line.strip().startswith("def ") for line in body)
    depth, balanced, in_def = 0, defs <= 1, False
    for line in body:
        code = line.strip()
        if code == "end":
            depth -= 1
            balanced &= depth >= 0
            depth = max(depth, 0)
            in_def = in_def and depth > 0
        elif code.startswith(("def ", "while ")):
            if code.startswith("def "):
                balanced &= depth == 0  # helpers only at the top of the body
                in_def = True
            depth += 1
        elif "target" in code:
            balanced &= in_def  # the argument exists only inside the helper
        elif code.startswith("t2a_turn_table("):
            balanced &= defs == 1  # calls to the program's own helper only
    balanced &= depth == 0
    assert (problems == []) == balanced, (body, problems)


def test_the_program_waits_for_the_operator_to_refill_the_stack():
    plan = block_plan(2, 2, 1, top_panels=True, cell=Cell(s1_count=1, s1_refill_input=3))
    report = t2a.check_plan(plan)
    assert report.ok, report.summary()
    text = urscript_program(plan, report)
    assert validate_urscript(text) == []
    lines = [line.strip() for line in text.splitlines()]
    wait = lines.index("while not get_standard_digital_in(3):")
    assert lines[wait + 1 : wait + 6] == [
        "sync()",
        "end",
        "while get_standard_digital_in(3):",
        "sync()",
        "end",
    ]
    # once, right before the pick of the second panel (component 5)
    assert text.count("get_standard_digital_in(3)") == 2
    assert lines[wait - 2].startswith("# component 5: panel at")
