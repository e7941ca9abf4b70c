"""`check_stability`: does the structure stand, with what margin, and while it is built?

A static check as a linear program (HiGHS through ``highspy``, no commercial
solver).
Each component is a rigid body loaded by gravity at its centre. Bodies meet
in **connections**, each a contact square with four corner points:

- cube on plate: compression only at each corner, friction ``μ N``
  (the plate has no magnets);
- cube–cube and cube–panel faces: magnets. A corner may pull with at most a
  quarter of ``magnet_force`` (so a face resists prying off one edge with
  half of it), and the face resists sliding with ``magnet_shear + μ N``
  (``N`` the net compression; tension lowers it) in any direction within an
  inscribed diamond, and twisting with that force times the mean distance
  from the centre of the square (0.383 × its side).

The program finds the smallest **utilization** ``u`` (the fraction of every
magnet capacity in use at the worst connection) for which the forces balance
every body. Because every other constraint is homogeneous, the structure
withstands gravity times ``1 / u`` — the **margin** (infinite when it stands on
compression and friction alone). It is stable when ``u <= 1``; when no forces
balance at all, it would tip over its footprint or slide on the plate
whatever the magnets hold. The LP is built once with `scipy.sparse`
(`t2a.assembly.stability_program`); the intermediate states of the build
(after each layer, or after every step) are sub-problems of it, selected by
rows and columns (`t2a.assembly.stability_states`) and solved by
`t2a.assembly.stability_solve`. **Loads** in use (`t2a.Load`) are checked on
the finished structure on top of gravity; the margin of a load case is the
factor on all its loads, gravity included.

**Overhangs** are cubes with no column of cubes under them down to the plate:
they hold only by magnets, and are named whatever the margin.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Literal

import numpy as np

from t2a._lazy import deprecated_names
from t2a.assembly.load_advice import with_advice
from t2a.assembly.loads import as_cases, load_vector
from t2a.assembly.stability_program import Problem, build_program, find_overhangs
from t2a.assembly.stability_solve import Solution, utilization_by_mode
from t2a.assembly.stability_states import StateResult, States
from t2a.errors import PlanError
from t2a.models import AssemblyPlan
from t2a.models.loads import Load, LoadCase
from t2a.models.stability import (
    BuildStateCheck,
    ConnectionLoad,
    LoadCaseCheck,
    Overhang,
    StabilityReport,
)

__all__ = [
    "GRAVITY",
    "BuildStateCheck",
    "ConnectionLoad",
    "Load",
    "LoadCase",
    "LoadCaseCheck",
    "Overhang",
    "StabilityReport",
    "check_stability",
]

#: Standard gravity, m/s².
GRAVITY = 9.81


def _connection_loads(
    prob: Problem, sol: Solution, plan: AssemblyPlan, limit: int
) -> list[ConnectionLoad]:
    """The ``limit`` most used magnet connections in ``sol``, the one limiting the margin first.

    The limiting one is the connection with the largest dual value (how much
    its capacity limits the margin); the rest follow by utilization.
    """
    if sol.x is None:
        return []
    magnet = prob.magnet[sol.conns]
    if not magnet.any():
        return []
    conns = sol.conns[magnet]
    table = utilization_by_mode(sol.x[magnet], prob, conns, plan.library.friction)
    value = table.max(axis=1)
    order = list(np.argsort(-value, kind="stable"))
    by_mode = None if sol.critical is None else sol.critical[magnet]
    share = None if by_mode is None else by_mode.sum(axis=1)
    modes = np.argmax(table, axis=1)
    if share is not None and by_mode is not None and share.max(initial=0.0) > 1e-12:
        # several connections often share the limit (symmetric structures): the
        # largest share, and among equal shares the earliest connection
        best = int(np.flatnonzero(share >= share.max() * (1 - 1e-6))[0])
        modes[best] = int(np.argmax(by_mode[best]))  # the capacity that limits it
        order.remove(best)
        order.insert(0, best)
    comps = plan.components
    out: list[ConnectionLoad] = []
    for i in order:
        if len(out) == limit:
            break
        if value[i] <= 1e-9:
            continue
        j = int(conns[i])
        a, b = int(prob.first[j]), int(prob.second[j])
        out.append(
            ConnectionLoad(
                first=a,
                second=b,
                voxels=(comps[a].voxel, comps[b].voxel),
                kind="cube-panel" if prob.panel[j] else "cube-cube",
                mode=("tension", "shear", "torsion")[int(modes[i])],
                utilization=float(value[i]),
            )
        )
    return out


def _checkpoints(plan: AssemblyPlan, sequence: str) -> list[tuple[int, int]]:
    """(step, layer) after which the build state is checked."""
    n = len(plan.components)
    layers = np.array([c.voxel[2] for c in plan.components])
    if sequence == "none":
        return [(n - 1, int(layers.max()))]
    if sequence == "steps":
        return [(s, int(layers[s])) for s in range(n)]
    is_cube = plan.types == 0
    out = []
    top = None
    for s in range(n):
        if is_cube[s] and top is not None and layers[s] > top:
            out.append((s - 1, int(top)))
        if is_cube[s]:
            top = layers[s] if top is None else max(top, layers[s])
    out.append((n - 1, int(layers.max())))
    return out


def check_stability(
    plan: AssemblyPlan,
    *,
    sequence: Literal["layers", "steps", "none"] = "layers",
    gravity: float = GRAVITY,
    exact_limit: int = 600,
    method: Literal["highs-ipm", "highs-ds", "highs"] = "highs-ipm",
    time_limit: float | None = None,
    loads: Iterable[Load | LoadCase] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> StabilityReport:
    """Check that a plan's structure stands, and that it stands while it is built.

    Args:
        plan: the plan (masses, magnets and friction come from its library).
        sequence: which build states to check besides the finished one:
            ``"layers"`` (default) after each layer up to the first unstable
            one, refined down to the step; ``"steps"`` after every step;
            ``"none"``. The finished structure is always checked.
        gravity: m/s².
        exact_limit: up to this many components the finished structure is
            solved over every connection, for its exact margin; above it, when
            the reduced program (see `essential_connections`) proves it stable,
            that margin (a lower bound) is reported. A state the reduced
            program cannot prove stable is always solved over every
            connection, so stable or not is exact at any size.
        method: the HiGHS solver: its interior point method (default; HiPO
            when highspy-extras is installed, else IPX), the dual simplex, or
            HiGHS's own choice.
        time_limit: seconds allowed per program (None: no limit).
        loads: forces in use (`t2a.Load`, N and m in the build frame) the
            finished structure must hold on top of gravity: loose loads form
            one case named ``"loads"``, each `t2a.LoadCase` its own. A case's
            margin is the factor on all its loads, gravity included.
        progress: called with ``(states done, states to check)`` as the
            build states are checked (not for the refining of the first
            unstable layer, nor the load cases).

    Returns:
        The report: stable or not, the margin (gravity factor withstood), the
        weakest magnet connection, overhangs held by magnets only, the checked
        build states and the first unstable step, and one `LoadCaseCheck`
        per load case.

    Raises:
        PlanError: a plan with no cube, a panel without its cube, a program
            that did not finish within ``time_limit``, or a load no component
            holds.
    """
    if method not in ("highs-ipm", "highs-ds", "highs"):
        raise PlanError(f"method must be 'highs-ipm', 'highs-ds' or 'highs', got {method!r}")
    if sequence not in ("layers", "steps", "none"):
        raise PlanError(f"sequence must be 'layers', 'steps' or 'none', got {sequence!r}")
    if not (plan.types == 0).any():
        raise PlanError("the plan has no cube; make it with t2a.plan_assembly")
    cases = as_cases(loads)
    rhs = [load_vector(plan, case.loads, gravity) for case in cases]  # errors before solving
    prob = build_program(plan, gravity)
    n = len(plan.components)
    layers = [c.voxel[2] for c in plan.components]
    states = States(prob, plan, method, time_limit, exact_limit)
    points = _checkpoints(plan, sequence)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, len(points))

    results = states.in_order([step for step, _ in points[:-1]], tick, stop=sequence == "layers")
    final = states.check(n - 1)
    if progress is not None:
        progress(len(points), len(points))
    # the states checked in order (all, or up to the first unstable), then the finished one
    checked = [*zip(points, results, strict=False), ((n - 1, points[-1][1]), final)]
    checks = [_state_check(step, layer, r) for (step, layer), r in checked]
    first_bad: int | None = None
    i = next((k for k, (_, r) in enumerate(checked) if not r.stable), None)
    if i is not None:
        lo = points[i - 1][0] if i else -1  # stable (or nothing built)
        hi = points[i][0]
        if sequence == "layers":
            hi, refined = states.first_unstable(lo, hi)
            checks.extend(_state_check(step, int(layers[step]), r) for step, r in refined)
        first_bad = hi
    overhangs = find_overhangs(plan, prob.plate_layer)
    worked = _connection_loads(prob, final.solution, plan, 1)
    weakest = worked[0] if worked else None
    stable, margin, final_exact = final.stable, final.margin, final.exact
    case_checks = []
    for case, load in zip(cases, rhs, strict=True):
        r = states.check(n - 1, load=load)
        worked_case = _connection_loads(prob, r.solution, plan, LISTED_CONNECTIONS)
        check = _case_check(plan, case, worked_case, r)
        case_checks.append(with_advice(plan, check, gravity_margin=margin, gravity=gravity))
    checks.sort(key=lambda c: c.step)
    return StabilityReport(
        stable=stable,
        margin=margin,
        exact=final_exact,
        weakest=weakest,
        overhangs=overhangs,
        checks=tuple(checks),
        first_unstable_step=first_bad,
        message=_message(
            plan,
            stable,
            final.solution.feasible,
            margin,
            final_exact,
            weakest,
            overhangs,
            first_bad,
        ),
        load_cases=tuple(case_checks),
    )


def _state_check(step: int, layer: int, state: StateResult) -> BuildStateCheck:
    return BuildStateCheck(
        step=step, layer=layer, stable=state.stable, margin=state.margin, exact=state.exact
    )


#: How many of the most used connections a load case lists.
LISTED_CONNECTIONS = 24


def _case_check(
    plan: AssemblyPlan, case: LoadCase, worked: list[ConnectionLoad], state: StateResult
) -> LoadCaseCheck:
    weakest = worked[0] if worked else None
    ok, margin, exact = state.stable, state.margin, state.exact
    if not state.solution.feasible:
        text = (
            f"under {case.name} the structure has no equilibrium: "
            f"it tips over or slides whatever the magnets hold"
        )
    elif math.isinf(margin):
        text = f"{case.name} is carried on compression and friction alone"
    else:
        word = "holds" if ok else "does not hold"
        bound = "" if exact else "at least "
        text = (
            f"the structure {word} {case.name} "
            f"(withstands {bound}{margin:.2f} × the loads and gravity)"
        )
    if weakest is not None:
        text += f"; the weakest connection is {_connection_text(plan, weakest)}"
    return LoadCaseCheck(
        name=case.name,
        loads=case.loads,
        stable=ok,
        margin=margin,
        exact=exact,
        weakest=weakest,
        utilization=tuple(worked),
        message=text,
    )


def _connection_text(plan: AssemblyPlan, load: ConnectionLoad) -> str:
    if load.kind == "cube-panel":
        face = plan.components[load.second].face
        what = f"the panel on face {face} of voxel {load.voxels[0]}"
    else:
        what = f"the face between voxels {load.voxels[0]} and {load.voxels[1]}"
    return f"{what} ({load.mode}, {load.utilization:.0%} of capacity)"


def _message(
    plan: AssemblyPlan,
    stable: bool,
    feasible: bool,
    margin: float,
    exact: bool,
    weakest: ConnectionLoad | None,
    overhangs: tuple[Overhang, ...],
    first_bad: int | None,
) -> str:
    parts = []
    if not feasible:
        parts.append(
            "the finished structure has no static equilibrium: whatever the magnets hold, "
            "it tips over its footprint or slides on the plate"
        )
    elif math.isinf(margin):
        parts.append("the finished structure stands on compression and friction alone")
    else:
        word = "stands" if stable else "does not stand"
        bound = "" if exact else "at least "
        parts.append(f"the finished structure {word} (withstands {bound}{margin:.2f} × gravity)")
    if weakest is not None:
        parts.append(f"the weakest connection is {_connection_text(plan, weakest)}")
    if overhangs:
        count = sum(len(o.voxels) for o in overhangs)
        where = ", ".join(str(o.voxels[0]) for o in overhangs[:3])
        parts.append(
            f"{count} cube(s) in {len(overhangs)} overhang(s) hold only by magnets "
            f"(starting at voxel {where})"
        )
    if first_bad is not None:
        c = plan.components[first_bad]
        parts.append(f"the build is first unstable at step {first_bad} (voxel {c.voxel})")
    return "; ".join(parts)


__getattr__ = deprecated_names(
    __name__, {"StepCheck": (BuildStateCheck, "t2a.models.stability.BuildStateCheck")}
)
