"""Solving one build state of the stability program: prune what is determinate, then HiGHS.

A body held by a single connection (every panel; in the reduced program every
column of cubes standing free on the plate, from its top down) is statically
determinate: that connection carries exactly the body's load. `solve` removes
such bodies one after another, handing each one's load on to the body it hangs
from, and computes the connection's utilization in closed form. What is left
(bodies in closed loops of connections) goes to HiGHS through ``highspy``,
written as a load factor to maximise:

    max λ   subject to   A x = λ b,   capacity rows of x <= capacity,

which is the utilization program of `t2a.assembly.stability_program` with
``u = 1 / λ`` but with the dense ``u`` column replaced by one copy of ``λ``
per body, chained equal, so the interior point method's factorisation stays
sparse. The margin is ``min(λ, every pruned connection's limit)``.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import threading
from dataclasses import dataclass
from importlib import metadata
from typing import Any

import numpy as np
from scipy import sparse

from t2a.assembly.stability_program import PARTS, Problem
from t2a.errors import PlanError

__all__ = ["LAMBDA_CAP", "Solution", "components_of", "solve", "utilization_by_mode"]

#: Load factors above this are taken as "no magnet needed" once a program
#: with no magnet capacity confirms it (see `solve`).
LAMBDA_CAP = 1e6
#: Tolerance on the plate's compression-only and friction conditions, relative to N.
_PLATE_TOL = 1e-9
_NVAR = 6


@dataclass
class Solution:
    """One build state's optimum: utilization ``1 / margin`` and the forces that reach it."""

    feasible: bool
    utilization: float
    x: np.ndarray | None  # (len(conns), 6): N, Pa, Pb, Sa, Sb, T under the actual loads
    conns: np.ndarray
    #: (len(conns), 3) per connection its share of the margin (duals) through its
    #: tension, shear and torsion capacities
    critical: np.ndarray | None = None


def components_of(wrench: np.ndarray, prob: Problem, conns: np.ndarray) -> np.ndarray:
    """(k, 6) N, Pa, Pb, Sa, Sb, T of connections given their wrench on the second body.

    ``wrench`` is (k, 6): force (N) and moment (N·m) about the contact centre.
    """
    frame = prob.frame[conns]
    normal, ea, eb = frame[:, 0], frame[:, 1], frame[:, 2]
    f, m = wrench[:, :3], wrench[:, 3:]
    ha, hb = prob.half[conns, 0], prob.half[conns, 1]
    return np.column_stack(
        [
            np.einsum("ij,ij->i", f, normal),
            np.einsum("ij,ij->i", m, np.cross(ea, normal)) / ha,
            np.einsum("ij,ij->i", m, np.cross(eb, normal)) / hb,
            np.einsum("ij,ij->i", f, ea),
            np.einsum("ij,ij->i", f, eb),
            np.einsum("ij,ij->i", m, normal),
        ]
    )


def utilization_by_mode(x: np.ndarray, prob: Problem, conns: np.ndarray, mu: float) -> np.ndarray:
    """(k, 3) share of each connection's tension, shear and torsion capacity its forces use.

    ``x`` is (k, 6): N, Pa, Pb, Sa, Sb, T. On the plate (no magnet) a share is
    0 when friction and compression carry the forces, inf when they cannot.
    """
    n, pa, pb, sa, sb, t = x.T
    demand = np.column_stack(
        [
            np.maximum(np.abs(pa), np.abs(pb)) - n,
            np.abs(sa) + np.abs(sb) - mu * n,
            np.abs(t) - mu * prob.radius[conns] * n,
        ]
    )
    cap = prob.capacity[_rows(prob, conns)][:, [0, 4, 8]]
    scale = np.abs(n)[:, None] * np.array([1.0, mu, mu]) + 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(cap > 0, demand / np.where(cap > 0, cap, 1.0), 0.0)
    return np.where((cap <= 0) & (demand > _PLATE_TOL * scale), np.inf, share)


def _rows(prob: Problem, conns: np.ndarray) -> np.ndarray:
    """(k, 10) inequality rows of each connection (`build_program` adds them type by type)."""
    return np.arange(10)[None, :] * len(prob.first) + conns[:, None]


def _prune(
    prob: Problem, conns: np.ndarray, rhs: np.ndarray, n_bodies: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Remove bodies held by one connection, from the outside in.

    Returns the connections left, the load of every body after the hand-overs
    ((n_bodies, 6), about each centre), the pruned connections, their wrench on
    the second body about the contact centre, and which bodies were removed.
    """
    load = rhs[: 6 * n_bodies].reshape(n_bodies, 6).copy()
    first, second = prob.first[conns], prob.second[conns]
    alive = np.ones(len(conns), bool)
    degree = np.bincount(first[first >= 0], minlength=n_bodies) + np.bincount(
        second, minlength=n_bodies
    )
    gone = np.zeros(n_bodies, bool)
    pruned: list[np.ndarray] = []
    wrenches: list[np.ndarray] = []
    while True:
        leaf = (degree == 1) & ~gone
        if not leaf.any():
            break
        # the one live connection of each leaf
        live = np.flatnonzero(alive)
        at_first = live[(first[live] >= 0) & leaf[np.maximum(first[live], 0)]]
        at_second = live[leaf[second[live]]]
        both = np.intersect1d(at_first, at_second)
        if len(both):  # two bodies holding only each other: they float; leave to the program
            leaf[first[both]] = leaf[second[both]] = False
            at_first = np.setdiff1d(at_first, both)
            at_second = np.setdiff1d(at_second, both)
            if not len(at_first) and not len(at_second):
                break
        j = np.concatenate([at_second, at_first])
        body = np.concatenate([second[at_second], first[at_first]])
        other = np.concatenate([first[at_second], second[at_first]])
        sign = np.concatenate([np.ones(len(at_second)), -np.ones(len(at_first))])
        cj = conns[j]
        f = load[body, :3] * sign[:, None]  # wrench on the second body
        m = load[body, 3:] * sign[:, None]
        mid = prob.mid[cj]
        m_mid = m - np.cross(mid - prob.centres[body], f)
        pruned.append(cj)
        wrenches.append(np.column_stack([f, m_mid]))
        real = other >= 0
        o = other[real]
        s_o = -sign[real]  # +1 when the other body is the connection's second
        # the connection's wrench on the other body moves to that body's load
        mo = m_mid[real] + np.cross(mid[real] - prob.centres[o], f[real])
        np.add.at(load, o, -s_o[:, None] * np.column_stack([f[real], mo]))
        np.subtract.at(degree, o, 1)
        degree[body] = 0
        gone[body] = True
        alive[j] = False
    if pruned:
        return conns[alive], load, np.concatenate(pruned), np.concatenate(wrenches), gone
    return conns, load, np.zeros(0, int), np.zeros((0, 6)), gone


def _new_highs() -> Any:
    """A silent ``highspy.Highs`` (the first one a process makes prints a banner to stdout)."""
    import highspy

    global _BANNER_DONE
    with _BANNER_LOCK:  # states are solved in threads: one redirect at a time
        if _BANNER_DONE:
            return highspy.Highs()
        _BANNER_DONE = True
        try:
            sys.stdout.flush()
            saved, quiet = os.dup(1), os.open(os.devnull, os.O_WRONLY)
        except (OSError, ValueError):  # no file descriptor 1 (a GUI process): let it print
            return highspy.Highs()
        os.dup2(quiet, 1)
        try:
            h = highspy.Highs()
            with contextlib.suppress(OSError, TypeError, AttributeError):
                ctypes.CDLL(None).fflush(None)  # C's buffer, before stdout comes back
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            os.close(quiet)
        return h


_BANNER_DONE = False
_BANNER_LOCK = threading.Lock()


def _hipo_available() -> bool:
    try:
        return metadata.version("highspy-extras") == metadata.version("highspy")
    except metadata.PackageNotFoundError:
        return False


def _lp(
    prob: Problem,
    conns: np.ndarray,
    bodies: np.ndarray,
    load: np.ndarray,
    method: str,
    time_limit: float | None,
    mu: float,
    threads: int,
    magnets: bool = True,
) -> tuple[float, np.ndarray, np.ndarray]:
    """Max load factor λ of the bodies and connections left.

    The connections are written as their ten bounded parts (`PARTS`), so each
    needs only two rows: shear parts <= magnet shear + μ N, torsion parts <=
    its arm × the same. Returns λ, the six forces of each connection at λ, and
    each connection's share of λ (its duals times its capacities).
    """
    import highspy

    nc = len(conns)
    part_cols = (conns[:, None] * 10 + np.arange(10)).ravel()
    body_rows = (bodies[:, None] * 6 + np.arange(6)).ravel()
    a_eq = prob.a_eq_parts[body_rows][:, part_cols]
    magnet = prob.magnet[conns] & magnets
    radius = prob.radius[conns]
    lib_shear = prob.capacity[_rows(prob, conns)][:, 4]  # magnet shear (0 on the plate)
    shear_cap = np.where(magnet, lib_shear, 0.0)
    corner_pull = np.where(magnet, prob.capacity[_rows(prob, conns)][:, 0] / 4, 0.0)
    # shear row: s+a + s-a + s+b + s-b - μ Σ corners <= cap; torsion: t+ + t- - μ r Σ corners
    rows = np.repeat(np.arange(2 * nc), [8, 6] * nc)
    local = np.tile(np.r_[0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 8, 9], nc)
    cols = np.repeat(np.arange(nc) * 10, 14) + local
    vals = np.column_stack(
        [
            np.full((nc, 4), -mu),
            np.ones((nc, 4)),
            -mu * radius[:, None] * np.ones((nc, 4)),
            np.ones((nc, 2)),
        ]
    ).ravel()
    a_ub = sparse.csr_matrix((vals, (rows, cols)), shape=(2 * nc, 10 * nc))
    cap = np.column_stack([shear_cap, shear_cap * radius]).ravel()
    b = load[bodies].ravel()
    loaded = np.flatnonzero(np.abs(load[bodies]).max(axis=1) > 0)
    k = len(loaded)
    # λ_i (one per loaded body) on its six rows, chained λ_0 = λ_1 = ...
    lam_rows = (loaded[:, None] * 6 + np.arange(6)).ravel()
    lam = sparse.csr_matrix(
        (-b[lam_rows], (lam_rows, np.repeat(np.arange(k), 6))), shape=(len(body_rows), k)
    )
    chain = sparse.diags([np.ones(k - 1), -np.ones(k - 1)], [0, 1], shape=(k - 1, k))
    nv = 10 * nc
    a = sparse.vstack(
        [
            sparse.hstack([a_eq, lam]),
            sparse.hstack([a_ub, sparse.csr_matrix((2 * nc, k))]),
            sparse.hstack([sparse.csr_matrix((k - 1, nv)), chain]),
        ]
    ).tocsc()
    a.eliminate_zeros()
    inf = highspy.kHighsInf
    n_eq = len(body_rows)
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = a.shape[1], a.shape[0]
    cost = np.zeros(a.shape[1])
    cost[nv] = -1.0
    lp.col_cost_ = cost
    lower = np.zeros((nc, 10))
    lower[:, :4] = -corner_pull[:, None]
    lp.col_lower_ = np.concatenate([lower.ravel(), np.zeros(k)])
    lp.col_upper_ = np.concatenate([np.full(nv, inf), np.full(k, LAMBDA_CAP)])
    lp.row_lower_ = np.concatenate([np.zeros(n_eq), np.full(2 * nc, -inf), np.zeros(k - 1)])
    lp.row_upper_ = np.concatenate([np.zeros(n_eq), cap, np.zeros(k - 1)])
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = a.indptr
    lp.a_matrix_.index_ = a.indices
    lp.a_matrix_.value_ = a.data
    h = _new_highs()
    h.setOptionValue("output_flag", False)
    if method == "highs-ipm":
        if _hipo_available():
            h.setOptionValue("solver", "hipo")
            h.setOptionValue("hipo_system", "normaleq")
        else:
            h.setOptionValue("solver", "ipx")
        h.setOptionValue("presolve", "off")  # presolve would fold the λ chain back
        h.setOptionValue("run_crossover", "off")
    elif method == "highs-ds":
        h.setOptionValue("solver", "simplex")
        h.setOptionValue("simplex_strategy", 1)
    if time_limit is not None:
        h.setOptionValue("time_limit", float(time_limit))
    if threads:
        h.setOptionValue("threads", int(threads))
    h.passModel(lp)
    h.run()
    status = h.getModelStatus()
    if status == highspy.HighsModelStatus.kTimeLimit:
        raise PlanError(
            f"the stability program of {len(bodies)} bodies did not finish within "
            f"{time_limit} s; raise time_limit, check fewer states (sequence='none') "
            f"or plan on a coarser grid"
        )
    if status != highspy.HighsModelStatus.kOptimal:
        raise PlanError(
            f"the stability program did not solve ({h.modelStatusToString(status)}); "
            f"report this plan with its plan.json"
        )
    sol = h.getSolution()
    values = np.asarray(sol.col_value)
    parts = values[:nv].reshape(nc, 10)
    row_share = np.abs(np.asarray(sol.row_dual)[n_eq : n_eq + 2 * nc]) * cap
    col_share = np.abs(np.asarray(sol.col_dual)[:nv].reshape(nc, 10)[:, :4]) * corner_pull[:, None]
    share = np.column_stack([col_share.sum(axis=1), row_share.reshape(nc, 2)])
    return float(values[nv]), parts @ PARTS.T, share


def solve(
    prob: Problem,
    step: int,
    *,
    reduced: bool = False,
    method: str = "highs-ipm",
    time_limit: float | None = None,
    rhs: np.ndarray | None = None,
    mu: float,
    threads: int = 0,
) -> Solution:
    """The program of the structure built up to ``step`` (inclusive).

    Args:
        prob: the whole structure's program.
        step: the last build step placed.
        reduced: leave out the connections `essential_connections` drops.
        method: ``"highs-ipm"`` (HiGHS's interior point: HiPO when
            highspy-extras is installed, else IPX), ``"highs-ds"`` (dual
            simplex) or ``"highs"`` (HiGHS chooses).
        time_limit: seconds for the program (None: no limit).
        rhs: (6 n,) loads (see `t2a.assembly.loads.load_vector`); None: gravity.
        mu: the friction coefficient.
        threads: threads HiGHS may use (0: its own choice).
    """
    keep = prob.conn_step <= step
    if reduced:
        keep &= prob.essential
    conns = np.flatnonzero(keep)
    n_bodies = step + 1
    load_in = prob.b_eq if rhs is None else rhs
    left, load, pruned, wrench, gone = _prune(prob, conns, load_in, n_bodies)
    x = np.zeros((len(conns), _NVAR))
    critical = np.zeros((len(conns), 3))
    pos_pruned = np.searchsorted(conns, pruned)  # conns is sorted
    pos_left = np.searchsorted(conns, left)
    u_pruned = 0.0
    if len(pruned):
        x[pos_pruned] = components_of(wrench, prob, pruned)
        by_mode = utilization_by_mode(x[pos_pruned], prob, pruned, mu)
        need = np.maximum(by_mode.max(axis=1), 0.0)
        if np.isinf(need).any():
            return Solution(False, math.inf, None, conns)
        u_pruned = float(need.max(initial=0.0))
        limiting = np.flatnonzero(need >= u_pruned * (1 - 1e-12))
        critical[pos_pruned[limiting], np.argmax(by_mode[limiting], axis=1)] = need[limiting]
    bodies = np.flatnonzero(
        np.bincount(
            np.concatenate([prob.first[left][prob.first[left] >= 0], prob.second[left]]),
            minlength=n_bodies,
        )
        > 0
    )
    loaded = np.abs(load).max(axis=1) > 1e-12
    stray = loaded & ~gone
    stray[bodies] = False
    if stray.any():  # a loaded body with no connection left: nothing holds it
        return Solution(False, math.inf, None, conns)
    u_left = 0.0
    if len(left) and loaded[bodies].any():
        lam, x_lam, share = _lp(prob, left, bodies, load, method, time_limit, mu, threads)
        if lam <= 1e-9:
            return Solution(False, math.inf, None, conns)
        if lam >= LAMBDA_CAP * (1 - 1e-6):
            # no magnet may be needed at all: a program without magnet capacity decides
            free, _, _ = _lp(
                prob, left, bodies, load, method, time_limit, mu, threads, magnets=False
            )
            u_left = 0.0 if free > 0 else 1.0 / lam
        else:
            u_left = 1.0 / lam
        x[pos_left] = x_lam / lam
        critical[pos_left] = share
        if u_pruned > u_left:
            critical[pos_left] = 0.0
        elif u_pruned < u_left:
            critical[pos_pruned] = 0.0
    return Solution(True, max(u_left, u_pruned), x, conns, critical)
