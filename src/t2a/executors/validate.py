"""A validator for the URScript t2a writes (and for hand-edited copies of it).

It checks structure, not semantics: one ``def name():`` at column 0, an
indented body, ``end`` at column 0; balanced brackets; no string literals or
other code outside comments; calls only to known functions (URScript built-ins
the programs use, plus the gripper functions the caller names); finite numbers;
``p[...]`` poses with six numbers and ``movej`` targets with six joint values.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from t2a.errors import ExecutionError

__all__ = ["URSCRIPT_FUNCTIONS", "check_urscript", "validate_urscript"]

#: URScript built-ins a t2a program may call.
URSCRIPT_FUNCTIONS: frozenset[str] = frozenset(
    {
        "movej",
        "movel",
        "movep",
        "stopj",
        "stopl",
        "set_tcp",
        "set_target_payload",
        "set_payload",
        "sleep",
        "sync",
        "set_standard_digital_out",
        "set_tool_digital_out",
    }
)

#: Robotiq URCap functions (accepted when the default gripper calls are used).
ROBOTIQ_FUNCTIONS: frozenset[str] = frozenset(
    {
        "rq_activate_and_wait",
        "rq_activate",
        "rq_set_speed",
        "rq_set_force",
        "rq_move_and_wait",
        "rq_move",
        "rq_close_and_wait",
        "rq_open_and_wait",
        "rq_close",
        "rq_open",
    }
)

_DEF = re.compile(r"^def ([A-Za-z_][A-Za-z0-9_]*)\(\):\s*$")
_CALL = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*\(")
_TOKEN = re.compile(
    r"\s*(?:(?P<num>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<punct>[\[\](),=]))"
)
_KEYWORD_ARGS = frozenset({"a", "v", "t", "r"})


def _strip_comment(line: str) -> str:
    return line.split("#", 1)[0]


def validate_urscript(text: str, *, functions: Iterable[str] = ROBOTIQ_FUNCTIONS) -> list[str]:
    """Problems found in a program; an empty list means it passed.

    Args:
        text: the program.
        functions: gripper or user functions the program may call besides the
            built-ins (default: Robotiq's URCap functions).
    """
    known = URSCRIPT_FUNCTIONS | frozenset(functions)
    problems: list[str] = []
    lines = text.splitlines()
    content = [(i, ln) for i, ln in enumerate(lines, 1) if ln.strip()]
    if not content:
        return ["the program is empty"]
    first_no, first = content[0]
    if not _DEF.match(first):
        problems.append(f"line {first_no}: the program must start with 'def name():' at column 0")
    last_no, last = content[-1]
    if last.rstrip() != "end":
        problems.append(f"line {last_no}: the program must end with 'end' at column 0")
    for no, line in content[1:-1]:
        if not line[0].isspace():
            problems.append(f"line {no}: the body must be indented")
        code = _strip_comment(line).strip()
        if not code:
            continue
        problems += [f"line {no}: {p}" for p in _check_statement(code, known)]
    return problems


def _check_statement(code: str, known: frozenset[str]) -> list[str]:
    out: list[str] = []
    if '"' in code or "'" in code:
        return ["string literals are not allowed outside comments"]
    pos, depth, tokens = 0, 0, []
    while pos < len(code):
        m = _TOKEN.match(code, pos)
        if m is None or m.end() == pos:
            rest = code[pos:].strip()
            if not rest:
                break
            return [f"unexpected text {rest[:20]!r}"]
        pos = m.end()
        kind = m.lastgroup
        value = m.group(kind) if kind else ""
        tokens.append((kind, value))
        if value in "([":
            depth += 1
        elif value in ")]":
            depth -= 1
            if depth < 0:
                return ["unbalanced brackets"]
    if depth != 0:
        return ["unbalanced brackets"]
    for name in _CALL.findall(code):
        if name not in known:
            out.append(f"call to unknown function {name!r}")
    names = [v for k, v in tokens if k == "name"]
    for name in names:
        if name in {"nan", "inf", "NaN", "Infinity"}:
            out.append("non-finite number")
        elif name not in known and name not in _KEYWORD_ARGS and name != "p":
            out.append(f"unexpected name {name!r} (only calls to known functions are allowed)")
    for body in re.findall(r"\bp\[([^\]]*)\]", code):
        if len([x for x in body.split(",") if x.strip()]) != 6:
            out.append("a pose p[...] needs six numbers")
    m = re.match(r"movej\(\s*\[([^\]]*)\]", code)
    if m and len([x for x in m.group(1).split(",") if x.strip()]) != 6:
        out.append("movej needs six joint values")
    if not _CALL.match(code):
        out.append("each statement must be a function call")
    return sorted(set(out))


def check_urscript(text: str, *, functions: Iterable[str] = ROBOTIQ_FUNCTIONS) -> None:
    """Raise `t2a.ExecutionError` listing the problems `validate_urscript` finds."""
    problems = validate_urscript(text, functions=functions)
    if problems:
        raise ExecutionError("the URScript program is not valid:\n  " + "\n  ".join(problems[:20]))
