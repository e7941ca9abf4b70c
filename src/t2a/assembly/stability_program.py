"""The linear program behind `t2a.check_stability`: built once, solved per build state.

Variables per connection (a contact square between two bodies, or a cube and the
plate) are the net normal force, two corner-force imbalances, two shears and a
torsion; each body's six equilibrium rows are equalities, each capacity an
inequality scaled by the utilization ``u`` the program minimises. `build_program`
assembles the whole structure's program with `scipy.sparse`, once;
`t2a.assembly.stability_solve.solve` selects the bodies and connections placed
by a build step (rows and columns) and solves it. The physics is described in
`t2a.assembly.stability`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import ndimage, sparse

from t2a.assembly.components import panel_matrix
from t2a.errors import PlanError
from t2a.models import DIRECTIONS, NORMALS, AssemblyPlan
from t2a.models.stability import Overhang

__all__ = ["Problem", "build_program", "connections", "essential_connections", "find_overhangs"]

_STEP = NORMALS.astype(np.int64)
#: Per connection: net normal force N (compression positive), the corner-force
#: imbalances Pa, Pb (moments over the half sides), shears Sa, Sb, torsion T.
#: Four corners that each pull with at most F/4 hold exactly when
#: |Pa| <= N + F and |Pb| <= N + F.
_NVAR = 6
_TORSION_ARM = 0.383  # mean distance from the centre of a square, in sides
#: The same connection as ten parts that each only have a bound: four corner
#: forces (pull at most F/4 each; the plate only pushes), shear +a, -a, +b, -b
#: and torsion +, - (each >= 0). Row i gives variable i of the six above.
PARTS = np.array(
    [
        [1, 1, 1, 1, 0, 0, 0, 0, 0, 0],  # N
        [1, 1, -1, -1, 0, 0, 0, 0, 0, 0],  # Pa
        [1, -1, 1, -1, 0, 0, 0, 0, 0, 0],  # Pb
        [0, 0, 0, 0, 1, -1, 0, 0, 0, 0],  # Sa
        [0, 0, 0, 0, 0, 0, 1, -1, 0, 0],  # Sb
        [0, 0, 0, 0, 0, 0, 0, 0, 1, -1],  # T
    ],
    dtype=float,
)


@dataclass
class Problem:
    """The full LP; sub-problems select bodies and connections placed by a step."""

    a_eq: sparse.csr_matrix  # (6 bodies, vars)
    a_eq_parts: sparse.csr_matrix  # (6 bodies, 10 per connection): see `PARTS`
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
    capacity: np.ndarray  # per inequality row: the magnet capacity at full use (N, N·m)
    centres: np.ndarray  # (bodies, 3) centre of each body, m
    mid: np.ndarray  # (connections, 3) centre of each contact square, m
    frame: np.ndarray  # (connections, 3, 3) rows: normal (first to second), ea, eb
    half: np.ndarray  # (connections, 2) half sides of the contact square along ea, eb, m


def connections(plan: AssemblyPlan) -> tuple[np.ndarray, ...]:
    """(first, second, axis direction, centre, half sizes a/b, is_panel) of each connection."""
    lib = plan.library
    e = lib.cube_edge
    comps = plan.components
    types = plan.types
    voxels = np.array([c.voxel for c in comps], dtype=np.int64).reshape(-1, 3)
    centres = plan.coordinates[:, :3]
    cubes = np.flatnonzero(types == 0)
    panels = np.flatnonzero(types == 1)
    cube_vox = voxels[cubes]
    # look cubes up by voxel
    lo = cube_vox.min(axis=0) - 1
    dims = cube_vox.max(axis=0) - lo + 2
    index = np.full(tuple(dims), -1, np.int64)
    index[tuple((cube_vox - lo).T)] = cubes
    firsts, seconds, dirs, mids, half_a, half_b, holds_panel = [], [], [], [], [], [], []
    for d in (0, 2, 4):
        nb = index[tuple((cube_vox + _STEP[d] - lo).T)]
        ok = nb >= 0
        a, b = cubes[ok], nb[ok]
        firsts.append(a)
        seconds.append(b)
        dirs.append(np.full(len(a), d))
        mids.append((centres[a] + centres[b]) / 2)
        half_a.append(np.full(len(a), e / 2))
        half_b.append(np.full(len(a), e / 2))
        holds_panel.append(np.zeros(len(a), bool))
    # plate under the lowest layer
    kp = int(np.median(cube_vox[:, 2] - np.round((centres[cubes, 2] - e / 2) / e)))
    base = cubes[cube_vox[:, 2] == kp]
    firsts.append(np.full(len(base), -1))
    seconds.append(base)
    dirs.append(np.full(len(base), 4))
    mids.append(centres[base] - [0.0, 0.0, e / 2])
    half_a.append(np.full(len(base), e / 2))
    half_b.append(np.full(len(base), e / 2))
    holds_panel.append(np.zeros(len(base), bool))
    # panels on their cubes
    if len(panels):
        pdir = np.array([DIRECTIONS.index(comps[i].face) for i in panels])
        own = index[tuple((voxels[panels] - lo).T)]
        if (own < 0).any():
            i = int(panels[np.flatnonzero(own < 0)[0]])
            raise PlanError(
                f"the panel at step {i} covers voxel {comps[i].voxel}, which has no cube; "
                f"run t2a.verify_sequence(plan) to see what is wrong with the plan"
            )
        firsts.append(own)
        seconds.append(panels)
        dirs.append(pdir)
        mids.append(centres[own] + NORMALS[pdir] * e / 2)
        w, h = lib.panel_size
        ext = np.stack([np.abs(panel_matrix(d)) @ [w / 2, h / 2, 0.0] for d in range(6)])
        axes_a = (pdir // 2 + 1) % 3
        axes_b = (pdir // 2 + 2) % 3
        half_a.append(ext[pdir, axes_a])
        half_b.append(ext[pdir, axes_b])
        holds_panel.append(np.ones(len(panels), bool))
    return (
        np.concatenate(firsts),
        np.concatenate(seconds),
        np.concatenate(dirs),
        np.concatenate(mids),
        np.concatenate(half_a),
        np.concatenate(half_b),
        np.concatenate(holds_panel),
        np.array([kp]),
    )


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
    a_eq_parts = (a_eq[:, :n_var] @ sparse.kron(sparse.identity(nc), PARTS)).tocsr()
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
        a_eq_parts=a_eq_parts,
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
        capacity=-a_ub[:, n_var].toarray().ravel(),
        centres=centres,
        mid=mid,
        frame=np.stack([normal, ea, eb], axis=1),
        half=np.column_stack([ha, hb]),
    )


def essential_connections(
    plan: AssemblyPlan,
    first: np.ndarray,
    second: np.ndarray,
    dirs: np.ndarray,
    holds_panel: np.ndarray,
    plate_layer: int,
) -> np.ndarray:
    """Connections of the reduced program: all but side faces between column cubes.

    Dropping a connection means asking it to carry nothing, which it always
    can: a force distribution found without it is one of the real structure.
    So the reduced program proves stability with a margin that is a lower
    bound of the true one. It keeps the plate, every vertical face, every
    panel, and every side face that touches a cube with no column under it
    (the load paths of overhangs), which leaves columns nearly determinate.
    """
    hanging = np.zeros(len(plan.components), bool)
    for o in find_overhangs(plan, plate_layer):
        hanging[list(o.steps)] = True
    side = (first >= 0) & ~holds_panel & (dirs != 4)
    touches = hanging[np.maximum(first, 0)] | hanging[second]
    return ~side | touches


def find_overhangs(plan: AssemblyPlan, plate_layer: int) -> tuple[Overhang, ...]:
    cubes = np.flatnonzero(plan.types == 0)
    vox = np.array([plan.components[i].voxel for i in cubes], dtype=np.int64).reshape(-1, 3)
    lo = vox.min(axis=0)
    lo[2] = min(lo[2], plate_layer)
    occ = np.zeros(tuple(vox.max(axis=0) - lo + 1), bool)
    occ[tuple((vox - lo).T)] = True
    base = plate_layer - lo[2]
    column = np.zeros_like(occ)
    column[:, :, base:] = np.cumprod(occ[:, :, base:], axis=2).astype(bool)
    hanging = occ & ~column
    labels, count = ndimage.label(hanging)
    step_of = np.full(occ.shape, -1, np.int64)
    step_of[tuple((vox - lo).T)] = cubes
    out = []
    for g in range(1, count + 1):
        cells = np.argwhere(labels == g)
        steps = step_of[tuple(cells.T)]
        order = np.argsort(steps)
        out.append(
            Overhang(
                steps=tuple(int(s) for s in steps[order]),
                voxels=tuple(tuple(int(v) for v in c + lo) for c in cells[order]),
            )
        )
    return tuple(out)
