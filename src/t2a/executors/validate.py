"""What is checked before anything reaches a robot: the motion, then the program text.

`check_motion` runs first, in every function that turns a feasibility report
into motion (`t2a.executors.urscript_program`, `t2a.executors.rtde.run_rtde`,
`t2a.executors.pybullet_sim.simulate`, so every executor). It trusts nothing
in the report that it can check quickly (vectorised, a few milliseconds for
20,000 segments):

- the report was made for this plan: its ``plan_digest`` is the SHA-256 of the
  plan's JSON (`t2a.robot.report.plan_digest`; of the `t2a.EditPlan` for an
  edit's report, `t2a.check_edit`); a report without one (an older
  t2a, or made by hand) is refused too;
- it was made in this cell: the same robot model, TCP and home;
- its joint speed limits are within the robot's published ones;
- every joint value of every segment that will run is within the robot's
  joint limits, and each segment starts where the one before it ends (the
  first at home);
- no segment end puts the TCP or the flange below the plate (z < 0 in the
  build frame);
- every ``movel`` target is within reach, where the segment's checked joint
  values put the TCP.

The first bad segment is named (its index in ``report.segments()``, the
component, the step, the joint or pose, the value and the limit) in a
`t2a.FeasibilityError`.

`validate_urscript` then checks the structure of the URScript t2a writes (and
of hand-edited copies of it), not its semantics: one ``def name():`` at column
0, an indented body, ``end`` at column 0. Inside the body: one function call per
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
from typing import TYPE_CHECKING

import numpy as np

from t2a.errors import ExecutionError, FeasibilityError

if TYPE_CHECKING:
    from t2a.models import AssemblyPlan, Cell, EditPlan
    from t2a.models.feasibility import FeasibilityReport, Segment
    from t2a.robot.params import URParams

__all__ = ["URSCRIPT_FUNCTIONS", "check_motion", "check_urscript", "validate_urscript"]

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


# --- the motion ---------------------------------------------------------------

_JOINTS = ("shoulder pan", "shoulder lift", "elbow", "wrist 1", "wrist 2", "wrist 3")
#: joint values this far outside a limit still count as inside (rad), as `URArm.within_limits`
_LIMIT_TOL = 1e-9
#: a segment must start this close to where the one before it ends (rad)
_GAP_TOL = 1e-5
#: how far below the plate's top (z = 0) a TCP or flange may reach (m): rounding only
_Z_TOL = 1e-3
#: a movel target may be this far from the TCP its joint values give (m, rad)
_POSE_TOL = 1e-3
_AGAIN = (
    "the checked motion was changed after the check; re-run the check (t2a.check_plan, or "
    "`t2a run` the design again) rather than editing feasibility.json"
)


def check_motion(
    plan: AssemblyPlan | EditPlan, report: FeasibilityReport, cell: Cell | None = None
) -> None:
    """Refuse a report whose motion is not the checked motion of ``plan`` in ``cell``.

    See the module for what is checked. Only the segments a program runs are
    checked: those of the components that passed, and the way home. ``plan``
    may be an edit (its ``cell`` defaults to the built plan's).

    Raises:
        FeasibilityError: naming the first problem, and saying to re-run the check.
    """
    from t2a.models import AssemblyPlan
    from t2a.robot.params import ur_params
    from t2a.robot.report import plan_digest

    cell = cell or (plan.cell if isinstance(plan, AssemblyPlan) else plan.built.cell)
    if report.plan_digest is None:
        raise FeasibilityError(
            "this feasibility report does not record which plan it checked (no plan_digest: "
            "it was written by an older t2a or by hand); re-run the check (t2a.check_plan, or "
            "`t2a run` the design again) before writing or running a robot program"
        )
    digest = plan_digest(plan)
    if report.plan_digest != digest:
        raise FeasibilityError(
            f"this feasibility report was made for another plan (plan digest "
            f"{report.plan_digest[:12]}..., this plan's is {digest[:12]}...: the plan or "
            "plan.json changed after the check); re-run the check on this plan"
        )
    params = ur_params(cell.robot)
    if ur_params(report.robot).name != params.name:
        raise FeasibilityError(
            f"this feasibility report was checked for a {report.robot.upper()}, but the cell "
            f"has a {params.name.upper()}; re-run the check in this cell"
        )
    for what, mine, theirs in (
        ("TCP", report.tcp, cell.gripper.tcp),
        ("home configuration", report.home, cell.home_q),
    ):
        if not np.allclose(mine, theirs, rtol=0.0, atol=1e-9):
            raise FeasibilityError(
                f"this feasibility report was checked with the {what} "
                f"{np.round(mine, 4).tolist()}, but the cell's is {np.round(theirs, 4).tolist()}; "
                "re-run the check in this cell"
            )
    home = np.asarray(report.home, float)
    outside = np.flatnonzero((home < np.asarray(params.lower)) | (home > np.asarray(params.upper)))
    if outside.size:
        j = int(outside[0])
        raise FeasibilityError(
            f"the home configuration puts the {_JOINTS[j]} joint at {home[j]:.4f} rad, outside "
            f"the {params.name.upper()} limits [{params.lower[j]:.4f}, {params.upper[j]:.4f}] "
            "rad; set Cell.home_q within them and re-run the check"
        )
    fast = np.flatnonzero(report.limits.velocity > np.asarray(params.velocity) * (1 + 1e-9))
    if fast.size:
        j = int(fast[0])
        raise FeasibilityError(
            f"the report's speed limit of the {_JOINTS[j]} joint, "
            f"{report.limits.velocity[j]:.4f} rad/s, is above the {params.name.upper()}'s "
            f"{params.velocity[j]:.4f} rad/s; {_AGAIN}"
        )
    _check_segments(report, cell, params)


def _check_segments(report: FeasibilityReport, cell: Cell, params: URParams) -> None:
    from t2a.robot.frames import pose_to_matrix

    run: list[tuple[int, Segment]] = []
    k = 0
    for comp in report.components:
        if comp.ok:
            run += [(k + i, seg) for i, seg in enumerate(comp.segments)]
        k += len(comp.segments)
    run += [(k + i, seg) for i, seg in enumerate(report.final)]
    if not run:
        return
    index = np.array([i for i, _ in run])
    segs = [seg for _, seg in run]
    counts = np.array([len(s.path) for s in segs])
    q = np.concatenate([s.path for s in segs])
    last = np.cumsum(counts) - 1
    first = last - counts + 1
    lower, upper = np.asarray(params.lower), np.asarray(params.upper)
    problems: dict[int, str] = {}  # position in ``run`` -> message (the first per check)

    out = (q < lower - _LIMIT_TOL) | (q > upper + _LIMIT_TOL)
    rows = np.flatnonzero(out.any(axis=1))
    if rows.size:
        row = int(rows[0])
        j = int(np.argmax(out[row]))
        n = int(np.searchsorted(last, row))
        problems[n] = (
            f"moves the {_JOINTS[j]} joint to {q[row, j]:.4f} rad, outside the "
            f"{params.name.upper()} limits [{lower[j]:.4f}, {upper[j]:.4f}] rad"
        )
    before = np.vstack([np.asarray(report.home, float)[None], q[last[:-1]]])
    gaps = np.flatnonzero(np.abs(q[first] - before).max(axis=1) > _GAP_TOL)
    if gaps.size:
        n = int(gaps[0])
        was = "home" if n == 0 else "the end of the move before it"
        problems.setdefault(
            n,
            f"starts at joints {np.round(q[first[n]], 4).tolist()} rad, not at {was} "
            f"{np.round(before[n], 4).tolist()} rad",
        )
    base = pose_to_matrix(cell.base_pose)
    flange = _tool0(params, q[last])  # (n, 4, 4) in the robot Base frame
    tcp = flange @ pose_to_matrix(cell.gripper.tcp)
    lines = np.flatnonzero([s.kind == "line" for s in segs])
    target = _pose_matrices(np.array([segs[i].tcp_end for i in lines]).reshape(-1, 6))
    # the lowest of the TCP and the flange at each segment's end, and of each movel target
    z = np.minimum(tcp[:, :3, 3] @ base[2, :3], flange[:, :3, 3] @ base[2, :3])
    z[lines] = np.minimum(z[lines], target[:, :3, 3] @ base[2, :3])
    z += base[2, 3]
    low = np.flatnonzero(z < -_Z_TOL)
    if low.size:
        n = int(low[0])
        problems.setdefault(n, f"takes the tool to z = {z[n]:.3f} m, below the plate (z = 0)")
    dp = np.linalg.norm(target[:, :3, 3] - tcp[lines, :3, 3], axis=1)
    rel = np.einsum("nji,njk->nik", tcp[lines, :3, :3], target[:, :3, :3])
    angle = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0))
    off = np.flatnonzero((dp > _POSE_TOL) | (angle > _POSE_TOL))
    if off.size:
        i = int(off[0])
        n = int(lines[i])
        problems.setdefault(n, _line_problem(params, cell, segs[n], target[i], dp[i], angle[i]))
    if problems:
        n = min(problems)
        seg = segs[n]
        who = "the way home" if seg.component < 0 else f"component {seg.component}"
        raise FeasibilityError(
            f"segment {int(index[n])} ({seg.kind} '{seg.step}' of {who}) {problems[n]}; {_AGAIN}"
        )


def _line_problem(
    params: URParams, cell: Cell, seg: Segment, target: np.ndarray, dp: float, angle: float
) -> str:
    """Why a movel target is not where its joint values put the TCP: out of reach, or moved."""
    from t2a.robot.frames import pose_to_matrix
    from t2a.robot.kinematics import analytic_ik

    goal = target @ np.linalg.inv(pose_to_matrix(cell.gripper.tcp))  # tool0 at the target
    xyz = np.round(seg.tcp_end[:3], 3).tolist()
    solutions = analytic_ik(params, goal)
    lower, upper = np.asarray(params.lower), np.asarray(params.upper)
    if not any(np.all((s >= lower) & (s <= upper)) for s in solutions):
        dist = float(np.linalg.norm(goal[:3, 3] - np.array([0.0, 0.0, params.d1])))
        return (
            f"sends the TCP (movel) to {xyz} m in the robot Base frame, out of the "
            f"{params.name.upper()}'s reach (the flange would be {dist:.3f} m from the "
            "shoulder; no joint solution)"
        )
    return (
        f"sends the TCP (movel) to {xyz} m in the robot Base frame, {dp * 1000:.1f} mm and "
        f"{angle:.4f} rad from where its checked joint values put it"
    )


def _pose_matrices(poses: np.ndarray) -> np.ndarray:
    """(n, 6) poses (m, rotation vector) to (n, 4, 4) matrices."""
    from scipy.spatial.transform import Rotation

    out = np.zeros((len(poses), 4, 4))
    out[:, :3, :3] = Rotation.from_rotvec(poses[:, 3:]).as_matrix()
    out[:, :3, 3] = poses[:, :3]
    out[:, 3, 3] = 1.0
    return out


def _tool0(params: URParams, q: np.ndarray) -> np.ndarray:
    """``tool0`` in the robot Base frame for (n, 6) joint values: (n, 4, 4), by UR's DH table.

    The same kinematics as `t2a.robot.URArm.fk` (they agree to rounding), vectorised.
    """
    a = (0.0, params.a2, params.a3, 0.0, 0.0, 0.0)
    d = (params.d1, 0.0, 0.0, params.d4, params.d5, params.d6)
    alpha = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
    n = len(q)
    out = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
    for i in range(6):
        ct, st = np.cos(q[:, i]), np.sin(q[:, i])
        ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
        link = np.zeros((n, 4, 4))
        link[:, 0] = np.stack([ct, -st * ca, st * sa, a[i] * ct], axis=1)
        link[:, 1] = np.stack([st, ct * ca, -ct * sa, a[i] * st], axis=1)
        link[:, 2, 1:] = (sa, ca, d[i])
        link[:, 3, 3] = 1.0
        out = out @ link
    return out
