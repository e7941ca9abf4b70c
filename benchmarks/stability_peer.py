"""The peer: `t2a.check_stability` as it was before issue 16 (scipy linprog, one dense u column).

Frozen here so `bench_stability.py` runs it side by side with today's check:
its solve and its loop over the build states. The program itself
(`t2a.assembly.stability_program.build_program`, which still holds the
utilization form) and the report's wording are t2a's. Original docstring:

The linear program behind `t2a.check_stability`: built once, solved per build state.

Variables per connection (a contact square between two bodies, or a cube and the
plate) are the net normal force, two corner-force imbalances, two shears and a
torsion; each body's six equilibrium rows are equalities, each capacity an
inequality scaled by the utilization ``u`` the program minimises. `build_program`
assembles the whole structure's program with `scipy.sparse`; `solve` selects the
bodies and connections placed by a build step (rows and columns) and solves it
with scipy's HiGHS. The physics is described in `t2a.assembly.stability`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.optimize import linprog

from t2a.assembly.stability import _checkpoints, _message
from t2a.assembly.stability_program import Problem, build_program, find_overhangs
from t2a.errors import PlanError
from t2a.models import AssemblyPlan
from t2a.models.stability import (
    BuildStateCheck,
    ConnectionLoad,
    StabilityReport,
)

_NVAR = 6


@dataclass
class Solution:
    feasible: bool
    utilization: float
    x: np.ndarray | None
    conns: np.ndarray
    critical: np.ndarray | None = None  # per connection: how much it limits u (duals)


def solve(
    prob: Problem,
    step: int,
    *,
    reduced: bool = False,
    method: str = "highs-ipm",
    time_limit: float | None = None,
) -> Solution:
    """The LP of the structure built up to ``step`` (inclusive)."""
    keep = prob.conn_step <= step
    if reduced:
        keep &= prob.essential
    conns = np.flatnonzero(keep)
    n_var = len(prob.first) * _NVAR
    var_cols = (conns[:, None] * _NVAR + np.arange(_NVAR)).ravel()
    cols = np.concatenate([var_cols, [n_var]])
    body_rows = np.arange(6 * (step + 1))
    a_eq = prob.a_eq[body_rows][:, cols]
    rows = np.flatnonzero(keep[prob.row_conn])
    a_ub = prob.a_ub[rows][:, cols]
    lower = np.concatenate([prob.lower[var_cols], [0.0]])
    bounds = np.column_stack([lower, np.full(len(cols), np.inf)])
    c = np.zeros(len(cols))
    c[-1] = 1.0
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=np.zeros(a_ub.shape[0]),
        A_eq=a_eq,
        b_eq=prob.b_eq[body_rows],
        bounds=bounds,
        method=method,
        options={} if time_limit is None else {"time_limit": float(time_limit)},
    )
    if res.status == 2:
        return Solution(False, math.inf, None, conns)
    critical = None
    if res.status == 1:
        raise PlanError(
            f"the stability program of {step + 1} components did not finish within "
            f"{time_limit} s; raise time_limit, check fewer states (sequence='none') "
            f"or plan on a coarser grid"
        )
    if res.status != 0:
        raise PlanError(
            f"the stability program did not solve ({res.message}); "
            f"report this plan with its plan.json"
        )
    marginals = getattr(getattr(res, "ineqlin", None), "marginals", None)
    if marginals is not None:
        full = np.bincount(
            prob.row_conn[rows], weights=np.abs(marginals), minlength=len(prob.first)
        )
        critical = full[conns]
    x = res.x[:-1].reshape(-1, _NVAR)
    return Solution(True, max(float(res.x[-1]), 0.0), x, conns, critical)


GRAVITY = 9.81


def _weakest(prob: Problem, sol: Solution, plan: AssemblyPlan) -> ConnectionLoad | None:
    if sol.x is None:
        return None
    lib = plan.library
    magnet = prob.magnet[sol.conns]
    if not magnet.any():
        return None
    x = sol.x[magnet]
    conns = sol.conns[magnet]
    normal = x[:, 0]
    friction = lib.friction * normal
    tension = (np.maximum(np.abs(x[:, 1]), np.abs(x[:, 2])) - normal) / lib.magnet_force
    shear = (np.abs(x[:, 3]) + np.abs(x[:, 4]) - friction) / lib.magnet_shear
    torsion = (np.abs(x[:, 5]) / prob.radius[conns] - friction) / lib.magnet_shear
    table = np.column_stack([tension, shear, torsion])
    if sol.critical is not None and sol.critical[magnet].max(initial=0.0) > 1e-12:
        # the connection whose capacity limits the margin most (largest dual value)
        best = int(np.argmax(sol.critical[magnet]))
    else:
        best = int(np.argmax(table.max(axis=1)))
    value = float(table[best].max())
    if value <= 1e-9:
        return None
    mode = ("tension", "shear", "torsion")[int(np.argmax(table[best]))]
    j = int(conns[best])
    a, b = int(prob.first[j]), int(prob.second[j])
    comps = plan.components
    return ConnectionLoad(
        first=a,
        second=b,
        voxels=(comps[a].voxel, comps[b].voxel),
        kind="cube-panel" if prob.panel[j] else "cube-cube",
        mode=mode,
        utilization=value,
    )


def peer_check_stability(
    plan: AssemblyPlan,
    *,
    sequence: Literal["layers", "steps", "none"] = "layers",
    gravity: float = GRAVITY,
    exact_limit: int = 600,
    method: Literal["highs-ipm", "highs-ds", "highs"] = "highs-ipm",
    time_limit: float | None = None,
) -> StabilityReport:
    """Check that a plan's structure stands, and that it stands while it is built.

    Args:
        plan: the plan (masses, magnets and friction come from its library).
        sequence: which build states to check besides the finished one:
            ``"layers"`` (default) after each layer, refining the first unstable
            layer down to the step; ``"steps"`` after every step; ``"none"``.
        gravity: m/s².
        exact_limit: up to this many components, a state found unstable by the
            reduced program (see `essential_connections`) and the finished structure are
            solved over every connection, for the exact margin; above it the
            reduced program's margin (a lower bound) is reported.
        method: the HiGHS solver `scipy.optimize.linprog` uses: its interior
            point method (default; several times faster than the dual simplex
            on these highly indeterminate programs), the dual simplex, or
            HiGHS's own choice.
        time_limit: seconds allowed per program (None: no limit).

    Returns:
        The report: stable or not, the margin (gravity factor withstood), the
        weakest magnet connection, overhangs held by magnets only, the checked
        build states and the first unstable step.

    Raises:
        PlanError: a plan with no cube, a panel without its cube, or a program
            that did not finish within ``time_limit``.
    """
    if method not in ("highs-ipm", "highs-ds", "highs"):
        raise PlanError(f"method must be 'highs-ipm', 'highs-ds' or 'highs', got {method!r}")
    if sequence not in ("layers", "steps", "none"):
        raise PlanError(f"sequence must be 'layers', 'steps' or 'none', got {sequence!r}")
    if not (plan.types == 0).any():
        raise PlanError("the plan has no cube; make it with t2a.plan_assembly")
    prob = build_program(plan, gravity)
    plate_layer = prob.plate_layer
    checks: list[BuildStateCheck] = []
    first_bad: int | None = None
    last_good = -1
    final: Solution | None = None
    final_exact = True
    n = len(plan.components)
    layers = [c.voxel[2] for c in plan.components]

    def state(step: int, want_exact: bool = False) -> tuple[Solution, bool, float, bool]:
        small = step + 1 <= exact_limit
        sol = solve(prob, step, reduced=True, method=method, time_limit=time_limit)
        ok = sol.feasible and sol.utilization <= 1 + 1e-9
        exact = bool(prob.essential[prob.conn_step <= step].all())
        if not exact and small and (want_exact or not ok):
            sol = solve(prob, step, method=method, time_limit=time_limit)
            ok = sol.feasible and sol.utilization <= 1 + 1e-9
            exact = True
        margin = 0.0 if not sol.feasible else _margin(sol.utilization)
        return sol, ok, margin, exact

    for step, layer in _checkpoints(plan, sequence):
        sol, ok, margin, exact = state(step, want_exact=step == n - 1)
        checks.append(
            BuildStateCheck(step=step, layer=layer, stable=ok, margin=margin, exact=exact)
        )
        if step == n - 1:
            final, final_exact = sol, exact
        if not ok and first_bad is None:
            lo, hi = last_good, step  # lo stable (or nothing built), hi unstable
            while hi - lo > 1 and sequence == "layers":
                mid = (lo + hi) // 2
                _, ok_mid, m_mid, x_mid = state(mid)
                checks.append(
                    BuildStateCheck(
                        step=mid, layer=int(layers[mid]), stable=ok_mid, margin=m_mid, exact=x_mid
                    )
                )
                if ok_mid:
                    lo = mid
                else:
                    hi = mid
            first_bad = hi
        if ok:
            last_good = step
    assert final is not None
    overhangs = find_overhangs(plan, plate_layer)
    weakest = _weakest(prob, final, plan)
    stable = final.feasible and final.utilization <= 1 + 1e-9
    margin = 0.0 if not final.feasible else _margin(final.utilization)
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
            plan, stable, final.feasible, margin, final_exact, weakest, overhangs, first_bad
        ),
    )


def _margin(utilization: float) -> float:
    return math.inf if utilization <= 1e-12 else 1.0 / utilization
