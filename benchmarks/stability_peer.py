"""The peer: `t2a.check_stability` as it was before issue 16 (scipy linprog, one dense u column).

Frozen here so `bench_stability.py` runs it side by side with today's check.
Original docstring follows.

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
from typing import Any, Literal

import numpy as np
from scipy import sparse
from scipy.optimize import linprog

from t2a.assembly.stability_program import connections, essential_connections, find_overhangs
from t2a.errors import PlanError
from t2a.models import NORMALS, AssemblyPlan
from t2a.models.stability import (
    BuildStateCheck,
    ConnectionLoad,
    Overhang,
    StabilityReport,
)

_STEP = NORMALS.astype(np.int64)
#: Per connection: net normal force N (compression positive), the corner-force
#: imbalances Pa, Pb (moments over the half sides), shears Sa, Sb, torsion T.
#: Four corners that each pull with at most F/4 hold exactly when
#: |Pa| <= N + F and |Pb| <= N + F.
_NVAR = 6
_TORSION_ARM = 0.383  # mean distance from the centre of a square, in sides


@dataclass
class Problem:
    """The full LP; sub-problems select bodies and connections placed by a step."""

    a_eq: sparse.csr_matrix  # (6 bodies, vars)
    b_eq: np.ndarray
    a_ub: sparse.csr_matrix  # (rows, vars)
    row_conn: np.ndarray  # connection of each inequality row
    lower: np.ndarray  # variable lower bounds (without u)
    conn_step: np.ndarray  # step at which each connection exists
    essential: np.ndarray  # kept in the reduced program (see `essential_connections`)
    first: np.ndarray  # body index of A (-1 plate)
    second: np.ndarray
    magnet: np.ndarray  # bool per connection
    radius: np.ndarray  # torsion arm per connection
    panel: np.ndarray  # bool: the connection holds a panel
    n_bodies: int
    plate_layer: int


def build_program(plan: AssemblyPlan, gravity: float) -> Problem:
    lib = plan.library
    n = len(plan.components)
    centres = plan.coordinates[:, :3]
    first, second, dirs, mid, ha, hb, holds_panel, kp = connections(plan)
    nc = len(first)
    axis = dirs // 2
    normal = NORMALS[dirs]  # from first to second
    ea = np.eye(3)[(axis + 1) % 3]
    eb = np.eye(3)[(axis + 2) % 3]
    # force (3), point (3) and pure moment (3) of each of the 6 variables
    force = np.zeros((nc, _NVAR, 3))
    force[:, 0] = normal
    force[:, 3] = ea
    force[:, 4] = eb
    point = np.broadcast_to(mid[:, None, :], (nc, _NVAR, 3))
    pure_moment = np.zeros((nc, _NVAR, 3))
    pure_moment[:, 1] = ha[:, None] * np.cross(ea, normal)
    pure_moment[:, 2] = hb[:, None] * np.cross(eb, normal)
    pure_moment[:, 5] = normal
    rows, cols, vals = [], [], []
    var = np.arange(nc * _NVAR).reshape(nc, _NVAR)
    for body, sign in ((second, 1.0), (first, -1.0)):
        real = body >= 0
        b = body[real]
        f = sign * force[real]
        moment = np.cross(point[real] - centres[b][:, None, :], f) + sign * pure_moment[real]
        wrench = np.concatenate([f, moment], axis=2)  # (k, 7, 6)
        r = 6 * b[:, None, None] + np.arange(6)[None, None, :]
        c = np.broadcast_to(var[real][:, :, None], wrench.shape)
        r = np.broadcast_to(r, wrench.shape)
        keep = np.abs(wrench) > 1e-15
        rows.append(r[keep])
        cols.append(c[keep])
        vals.append(wrench[keep])
    n_var = nc * _NVAR
    a_eq = sparse.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(6 * n, n_var + 1),
    )
    mass = np.where(plan.types == 0, lib.cube_mass, lib.panel_mass)
    b_eq = np.zeros(6 * n)
    b_eq[2::6] = mass * gravity
    # inequalities
    mu, fm, fs = lib.friction, lib.magnet_force, lib.magnet_shear
    magnet = first >= 0
    radius = _TORSION_ARM * (ha + hb)
    u = n_var
    r_rows, r_cols, r_vals, r_conn = [], [], [], []
    row = 0

    def add(conn: np.ndarray, entries: list[tuple[np.ndarray, Any]]) -> None:
        nonlocal row
        k = len(conn)
        ids = row + np.arange(k)
        for col, val in entries:
            r_rows.append(ids)
            r_cols.append(col)
            r_vals.append(np.broadcast_to(val, (k,)).astype(float))
        r_conn.append(conn)
        row += k

    all_idx = np.arange(nc)
    for j in (1, 2):  # corner forces: |Pa|, |Pb| <= N + Fm u (plate: <= N)
        for sign in (1.0, -1.0):
            add(
                all_idx,
                [
                    (var[:, j], sign),
                    (var[:, 0], -1.0),
                    (np.full(nc, u), np.where(magnet, -fm, 0.0)),
                ],
            )
    for sa, sb in ((1, 1), (1, -1), (-1, 1), (-1, -1)):  # shear diamond
        entries: list[tuple[np.ndarray, Any]] = [
            (var[:, 3], float(sa)),
            (var[:, 4], float(sb)),
            (var[:, 0], -mu),
        ]
        entries.append((np.full(nc, u), np.where(magnet, -fs, 0.0)))
        add(all_idx, entries)
    for sign in (1.0, -1.0):  # torsion
        entries = [(var[:, 5], sign), (var[:, 0], -mu * radius)]
        entries.append((np.full(nc, u), np.where(magnet, -fs * radius, 0.0)))
        add(all_idx, entries)
    a_ub = sparse.csr_matrix(
        (np.concatenate(r_vals), (np.concatenate(r_rows), np.concatenate(r_cols))),
        shape=(row, n_var + 1),
    )
    lower = np.full((nc, _NVAR), -np.inf)
    lower[~magnet, 0] = 0.0  # the plate only pushes
    return Problem(
        a_eq=a_eq,
        b_eq=b_eq,
        a_ub=a_ub,
        row_conn=np.concatenate(r_conn),
        lower=lower.ravel(),
        conn_step=np.maximum(first, second),
        essential=essential_connections(plan, first, second, dirs, holds_panel, int(kp[0])),
        first=first,
        second=second,
        magnet=magnet,
        radius=radius,
        panel=holds_panel,
        n_bodies=n,
        plate_layer=int(kp[0]),
    )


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
            "it tips over its footprint on the plate"
        )
    elif math.isinf(margin):
        parts.append("the finished structure stands on compression and friction alone")
    else:
        word = "stands" if stable else "does not stand"
        bound = "" if exact else "at least "
        parts.append(f"the finished structure {word} (withstands {bound}{margin:.2f} × gravity)")
    if weakest is not None:
        if weakest.kind == "cube-panel":
            face = plan.components[weakest.second].face
            what = f"the panel on face {face} of voxel {weakest.voxels[0]}"
        else:
            what = f"the face between voxels {weakest.voxels[0]} and {weakest.voxels[1]}"
        parts.append(
            f"the weakest connection is {what} ({weakest.mode}, "
            f"{weakest.utilization:.0%} of capacity)"
        )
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
