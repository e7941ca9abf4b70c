"""Checking build states: the reduced program first, every connection when it must.

A build state is the structure after some step. `States.check` solves its
reduced program (`t2a.assembly.stability_program.essential_connections`),
whose margin is a lower bound; when that cannot prove the state stable, or
when the exact margin of a small finished structure is asked for, the program
over every connection decides. So stable or not is exact at any size.
`States.in_order` checks the states of a build in order, a few at once
(one per core: the solver releases Python's lock while it works), and stops at
the first that falls, if asked.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass

import numpy as np

from t2a.assembly.stability_program import Problem
from t2a.assembly.stability_solve import Solution, solve
from t2a.models import AssemblyPlan

__all__ = ["LONG_CHECK", "StateResult", "States", "long_check", "margin_of"]


#: A check of more components than this is announced as long (`long_check`).
LONG_CHECK = 1500


def long_check(plan: AssemblyPlan) -> str:
    """Why the stability check of ``plan`` will take a while, or "" when it will not."""
    n = len(plan.components)
    if n <= LONG_CHECK:
        return ""
    layers = len({c.voxel[2] for c in plan.components})
    return (
        f"{n} components in {layers} layers: the stability check solves a program of "
        f"thousands of contacts for each layer, which takes seconds to minutes (about a "
        f"minute for 6,000 components on two cores)"
    )


def _cores() -> int:
    """Cores this process may use, at most 8 (more states at once would mostly be wasted)."""
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        n = os.cpu_count() or 1
    return max(1, min(n, 8))


def margin_of(utilization: float) -> float:
    """The load factor withstood at ``utilization`` (inf when no magnet works)."""
    return math.inf if utilization <= 1e-12 else 1.0 / utilization


@dataclass
class StateResult:
    """One build state: its solution, whether it stands, its margin and whether that is exact."""

    solution: Solution
    stable: bool
    margin: float
    exact: bool


class States:
    """The build states of one plan's program."""

    def __init__(
        self,
        prob: Problem,
        plan: AssemblyPlan,
        method: str,
        time_limit: float | None,
        exact_limit: int,
    ) -> None:
        self.prob = prob
        self.mu = plan.library.friction
        self.last = len(plan.components) - 1
        self.method = method
        self.time_limit = time_limit
        self.exact_limit = exact_limit
        self.threads = 0  # HiGHS's own choice; 1 while states run side by side

    def _solve(self, step: int, reduced: bool, load: np.ndarray | None) -> Solution:
        return solve(
            self.prob,
            step,
            reduced=reduced,
            method=self.method,
            time_limit=self.time_limit,
            rhs=load,
            mu=self.mu,
            threads=self.threads,
        )

    def check(
        self, step: int, load: np.ndarray | None = None, *, near_failure: bool = False
    ) -> StateResult:
        """The state after ``step``, under gravity or the loads ``load`` (see `solve`).

        ``near_failure`` (a state between a stable and an unstable one) goes
        straight to the program over every connection, which will decide it.
        """
        prob = self.prob
        exact = bool(prob.essential[prob.conn_step <= step].all())
        if near_failure and not exact:
            sol, ok = None, False
        else:
            sol = self._solve(step, True, load)
            ok = sol.feasible and sol.utilization <= 1 + 1e-9
        want_exact = step == self.last and step + 1 <= self.exact_limit
        if not exact and (want_exact or not ok):
            sol = self._solve(step, False, load)
            ok = sol.feasible and sol.utilization <= 1 + 1e-9
            exact = True
        assert sol is not None
        margin = margin_of(sol.utilization) if sol.feasible else 0.0
        return StateResult(sol, ok, margin, exact)

    def in_order(
        self, steps: Sequence[int], done: Callable[[], None] | None = None, *, stop: bool = True
    ) -> list[StateResult]:
        """Check ``steps`` in order, a batch side by side (one per core).

        With ``stop``, the states after the first unstable one are not checked
        (the build falls there). ``done`` is called as each state is checked.
        """
        workers = min(len(steps), _cores())
        out: list[StateResult] = []
        if not steps:
            return out
        if workers > 1:
            self.threads = 1
        try:
            with ThreadPoolExecutor(max_workers=workers) as pool:
                for start in range(0, len(steps), workers):
                    batch = steps[start : start + workers]
                    futures = [pool.submit(self.check, step) for step in batch]
                    for future in as_completed(futures):
                        future.result()
                        if done is not None:
                            done()
                    out.extend(f.result() for f in futures)
                    if stop and not all(r.stable for r in out):
                        break
        finally:
            self.threads = 0
        bad = next((i for i, r in enumerate(out) if not r.stable), None)
        return out if bad is None or not stop else out[: bad + 1]

    def first_unstable(self, lo: int, hi: int) -> tuple[int, list[tuple[int, StateResult]]]:
        """The first unstable step after ``lo`` (stable, or -1) up to ``hi`` (unstable).

        A bisection, each state over every connection (HiGHS uses every core
        on one program; two probes at once measured no faster). Returns the
        step and the states it checked.
        """
        checked: list[tuple[int, StateResult]] = []
        while hi - lo > 1:
            mid = (lo + hi) // 2
            result = self.check(mid, near_failure=True)
            checked.append((mid, result))
            lo, hi = (mid, hi) if result.stable else (lo, mid)
        return hi, checked
