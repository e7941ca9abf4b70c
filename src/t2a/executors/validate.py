"""A validator for the URScript t2a writes (and for hand-edited copies of it).

It checks structure, not semantics: one ``def name():`` at column 0, an
indented body, ``end`` at column 0. Inside the body: one function call per
line, helper functions ``def name(arg, ...):`` … ``end`` (at the body's top
level) and ``while <call>:`` / ``while not <call>:`` … ``end`` loops, every
block closed. Calls go only to known functions: URScript built-ins the
programs use, the gripper or other functions the caller names, and the
functions the program defines itself. No string literals or other code
outside comments; names are only functions, a helper's own arguments,
``True``/``False`` and keyword arguments; finite numbers; ``p[...]`` poses
with six numbers and ``movej`` targets with six joint values.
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
        "write_output_integer_register",
        "write_output_boolean_register",
        "read_input_boolean_register",
        "get_standard_digital_in",
        "read_input_integer_register",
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

_IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
_DEF = re.compile(rf"^def ({_IDENT})\(\):\s*$")
_HELPER = re.compile(rf"^def\s+({_IDENT})\s*\(\s*((?:{_IDENT}\s*(?:,\s*{_IDENT}\s*)*)?)\)\s*:$")
_WHILE = re.compile(r"^while\b(.*?):$")
_CALL = re.compile(rf"({_IDENT})\s*\(")
_TOKEN = re.compile(
    r"\s*(?:(?P<num>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<punct>[\[\](),=]))"
)
_KEYWORD_ARGS = frozenset({"a", "v", "t", "r"})
_CONSTANTS = frozenset({"True", "False"})
_RESERVED = frozenset(
    {"def", "end", "while", "if", "elif", "else", "not", "and", "or", "return", "thread"}
    | {"run", "kill", "global", "local", "halt", "break", "continue", "p"}
)


def _strip_comment(line: str) -> str:
    return line.split("#", 1)[0]


def validate_urscript(text: str, *, functions: Iterable[str] = ROBOTIQ_FUNCTIONS) -> list[str]:
    """Problems found in a program; an empty list means it passed.

    Args:
        text: the program.
        functions: gripper or user functions the program may call besides the
            built-ins and the helpers it defines (default: Robotiq's URCap functions).

    Returns:
        One message per problem, each starting with ``line N:``.
    """
    external = URSCRIPT_FUNCTIONS | frozenset(functions)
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
    body = [(no, _strip_comment(ln).strip(), ln) for no, ln in content[1:-1]]
    defined, def_problems = _helpers(body, external)
    problems += def_problems
    known = external | defined
    # the open blocks: (kind, line number, the helper's arguments)
    stack: list[tuple[str, int, frozenset[str]]] = []
    for no, code, line in body:
        if not line[0].isspace():
            problems.append(f"line {no}: the body must be indented")
        if not code:
            continue
        local = stack[0][2] if stack and stack[0][0] == "def" else frozenset()
        if code == "end":
            if not stack:
                problems.append(f"line {no}: 'end' closes no 'def' or 'while' block")
            else:
                stack.pop()
            continue
        if code.startswith("def") and re.match(r"def\b", code):
            m = _HELPER.match(code)
            if stack:
                problems.append(f"line {no}: a function can only be defined at the top of the body")
            if m is None:
                problems.append(f"line {no}: a function definition must read 'def name(arg, ...):'")
                stack.append(("def", no, frozenset()))
            else:
                args = frozenset(a.strip() for a in m.group(2).split(",") if a.strip())
                stack.append(("def", no, args))
            continue
        if re.match(r"while\b", code):
            m = _WHILE.match(code)
            if m is None:
                problems.append(
                    f"line {no}: a loop must read 'while <call>:' or 'while not <call>:'"
                )
            else:
                cond = m.group(1).strip()
                cond = cond[3:].strip() if re.match(r"not\b", cond) else cond
                problems += [f"line {no}: {p}" for p in _check_statement(cond, known, local)]
            stack.append(("while", no, frozenset()))
            continue
        problems += [f"line {no}: {p}" for p in _check_statement(code, known, local)]
    for kind, no, _ in stack:
        problems.append(f"line {no}: this '{kind}' block is never closed with 'end'")
    return problems


def _helpers(
    body: list[tuple[int, str, str]], external: frozenset[str]
) -> tuple[frozenset[str], list[str]]:
    """The names of the helper functions the body defines, and problems with them."""
    names: set[str] = set()
    problems: list[str] = []
    for no, code, _ in body:
        m = _HELPER.match(code)
        if m is None:
            continue
        name = m.group(1)
        args = [a.strip() for a in m.group(2).split(",") if a.strip()]
        if name in external or name in _RESERVED:
            problems.append(f"line {no}: function {name!r} would redefine a built-in or keyword")
        elif name in names:
            problems.append(f"line {no}: function {name!r} is defined twice")
        names.add(name)
        for a in args:
            if a in external or a in _RESERVED or a in _CONSTANTS or a in _KEYWORD_ARGS:
                problems.append(f"line {no}: argument name {a!r} is reserved; rename it")
        if len(set(args)) != len(args):
            problems.append(f"line {no}: an argument name is repeated")
    return frozenset(names), problems


def _check_statement(code: str, known: frozenset[str], local: frozenset[str]) -> list[str]:
    """Problems with one statement: a single call to a known function."""
    out: list[str] = []
    if '"' in code or "'" in code:
        return ["string literals are not allowed outside comments"]
    pos, depth, tokens = 0, 0, []
    closed_at = -1  # where the first call's brackets close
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
            if depth == 0 and closed_at < 0:
                closed_at = pos
    if depth != 0:
        return ["unbalanced brackets"]
    for name in _CALL.findall(code):
        if name not in known:
            out.append(f"call to unknown function {name!r}")
    names = [v for k, v in tokens if k == "name"]
    allowed = known | local | _CONSTANTS | _KEYWORD_ARGS | {"p"}
    for name in names:
        if name in {"nan", "inf", "NaN", "Infinity"}:
            out.append("non-finite number")
        elif name not in allowed:
            out.append(f"unexpected name {name!r} (only calls to known functions are allowed)")
    for body in re.findall(r"\bp\[([^\]]*)\]", code):
        if len([x for x in body.split(",") if x.strip()]) != 6:
            out.append("a pose p[...] needs six numbers")
    m = re.match(r"movej\(\s*\[([^\]]*)\]", code)
    if m and len([x for x in m.group(1).split(",") if x.strip()]) != 6:
        out.append("movej needs six joint values")
    if not _CALL.match(code):
        out.append("each statement must be a function call")
    elif code[closed_at:].strip():
        out.append("each line must hold one function call and nothing after it")
    return sorted(set(out))


def check_urscript(text: str, *, functions: Iterable[str] = ROBOTIQ_FUNCTIONS) -> None:
    """Raise `t2a.ExecutionError` listing the problems `validate_urscript` finds."""
    problems = validate_urscript(text, functions=functions)
    if problems:
        raise ExecutionError("the URScript program is not valid:\n  " + "\n  ".join(problems[:20]))
