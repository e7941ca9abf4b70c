"""Benchmark: the layer-by-layer stability check at 10 to 40 cubes across, against the peer.

Run as a script: ``python benchmarks/bench_stability.py [--quick] [--peer-limit N]
[--plot PATH] [--json PATH]``.

For chairs, bookshelves, bowls, tables and bins from the offline generator at 10,
20, 30 and 40 cubes across (``t2a.Design`` with the robot check off, panels
where the heuristic puts them), and solid blocks of cubes, it times
`t2a.check_stability` (the default: each layer up to the first that falls,
refined to the step, then the finished structure) and the **peer**, the check
as it was before issue 16 (`stability_peer.py`: scipy's ``linprog``, one dense
utilization column, every layer), side by side in one process, and prints:

- components, seconds for t2a and the peer, their ratio;
- the finished structure's margin from each, whether it is exact, and whether
  the two agree on stable or not;
- on plans up to 600 components, the finished margin of both programs over
  every connection (``exact_limit`` above the size), their relative
  difference, whether they name the same weakest connection and, when not,
  whether the peer's works at the limit in t2a's optimum too (several
  connections share the limit in symmetric structures);
- the growth of t2a's time with the component count (slope of log time
  against log components: 1 is linear).

The peer takes minutes above about 1,500 components (587 s on the 30-cube
chair), so it runs only up to ``--peer-limit`` components (default 1,400).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import t2a

sys.path.insert(0, str(Path(__file__).parent))
from stability_peer import peer_check_stability

OBJECTS = {
    "chair": "make me a chair",
    "bookshelf": "a bookshelf",
    "bowl": "a bowl",
    "table": "a table",
    "bin": "a bin",
}


def plan_of(prompt: str, cubes: int) -> t2a.AssemblyPlan:
    """The plan t2a makes for ``prompt`` at ``cubes`` across (the heuristic's panels)."""
    from t2a.pipeline.options import DesignOptions
    from t2a.pipeline.scale import fit_cell

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        mesh = t2a.normalize(t2a.generate(prompt))
        mesh, grid, _ = fit_cell(mesh, DesignOptions(cubes=cubes, check_robot=False))
        faces = t2a.label_faces(grid)
        assignment = t2a.assign(prompt, faces, method="heuristic", grid=grid, mesh=mesh)
    return t2a.plan_assembly(grid, faces, assignment)


def block(across: int, height: int) -> t2a.AssemblyPlan:
    """A solid block of cubes, ``across`` × ``across`` × ``height``, panels on its top."""
    occ = np.ones((across, across, height), bool)
    origin = np.array([-(across - 1) * 0.05, -(across - 1) * 0.05, 0.05])
    grid = t2a.VoxelGrid(occupancy=occ, origin=origin, pitch=0.1)
    faces = t2a.label_faces(grid)
    top = tuple(r.label for r in faces.regions if r.label is not None and r.direction == "+z")
    assignment = t2a.Assignment(prompt="a block", labels=top, method="rule")
    return t2a.plan_assembly(grid, faces, assignment)


def timed(fn, *args, **kwargs):
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - start


def weakest_of(report) -> tuple | None:
    w = report.weakest
    return None if w is None else (frozenset(w.voxels), w.mode)


def binds_in_ours(plan: t2a.AssemblyPlan, weakest) -> bool:
    """Whether the peer's weakest connection works at the limit in t2a's optimum too.

    Where several connections share the limit (symmetric structures) each
    program names one of them; this says the peer's is one of t2a's.
    """
    from t2a.assembly.stability_program import build_program
    from t2a.assembly.stability_solve import solve, utilization_by_mode

    prob = build_program(plan, 9.81)
    sol = solve(prob, len(plan.components) - 1, mu=plan.library.friction)
    pair = {weakest.first, weakest.second}
    j = next(i for i, c in enumerate(sol.conns) if {prob.first[c], prob.second[c]} == pair)
    x = sol.x[[j]]
    used = float(utilization_by_mode(x, prob, sol.conns[[j]], plan.library.friction).max())
    return used >= sol.utilization * (1 - 1e-6)


def run(cases, peer_limit: int) -> list[dict]:
    rows = []
    for name, plan in cases:
        n = len(plan.components)
        ours, t_ours = timed(t2a.check_stability, plan)
        row = {
            "object": name,
            "components": n,
            "t2a_s": round(t_ours, 3),
            "t2a_margin": ours.margin,
            "t2a_exact": ours.exact,
            "t2a_stable": ours.stable,
            "first_unstable_step": ours.first_unstable_step,
        }
        if n <= peer_limit:
            peer, t_peer = timed(peer_check_stability, plan)
            row.update(
                peer_s=round(t_peer, 3),
                ratio=round(t_peer / t_ours, 2),
                peer_margin=peer.margin,
                peer_exact=peer.exact,
                agree=peer.stable == ours.stable or not peer.exact,
            )
        if n <= 600:
            full = t2a.check_stability(plan, sequence="none", exact_limit=10**9)
            old = peer_check_stability(plan, sequence="none", exact_limit=10**9)
            both_inf = math.isinf(full.margin) and math.isinf(old.margin)
            rel = 0.0 if both_inf else abs(full.margin - old.margin) / max(old.margin, 1e-300)
            same = weakest_of(full) == weakest_of(old)
            tied = same or (old.weakest is not None and binds_in_ours(plan, old.weakest))
            row.update(exact_rel_diff=rel, same_weakest=same, peer_weakest_binds=tied)
        rows.append(row)
        print(_line(row), flush=True)
    return rows


def _line(row: dict) -> str:
    parts = [f"{row['object']:<14} {row['components']:>6} comps  t2a {row['t2a_s']:>7.2f} s"]
    if "peer_s" in row:
        parts.append(f"peer {row['peer_s']:>8.2f} s  x{row['ratio']:<6}")
    else:
        parts.append(" " * 26)
    exact = "exact" if row["t2a_exact"] else "bound"
    parts.append(f"margin {row['t2a_margin']:.4g} ({exact})")
    if "peer_margin" in row:
        parts.append(f"peer {row['peer_margin']:.4g}{'' if row['peer_exact'] else ' (bound)'}")
    if "exact_rel_diff" in row:
        parts.append(
            f"exact diff {row['exact_rel_diff']:.1e} same weakest {row['same_weakest']}"
            f" (peer's binds here too: {row['peer_weakest_binds']})"
        )
    return "  ".join(parts)


def growth(rows: list[dict]) -> float:
    """Slope of log(seconds) against log(components) over the plans above 200 components."""
    pts = [(r["components"], r["t2a_s"]) for r in rows if r["components"] > 200 and r["t2a_s"] > 0]
    x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    kinds = sorted({r["object"].split()[0] for r in rows})
    for kind in kinds:
        mine = sorted(
            (r for r in rows if r["object"].split()[0] == kind), key=lambda r: r["components"]
        )
        ax.plot(
            [r["components"] for r in mine], [r["t2a_s"] for r in mine], "o-", label=f"t2a {kind}"
        )
        peer = [r for r in mine if "peer_s" in r]
        if peer:
            ax.plot(
                [r["components"] for r in peer], [r["peer_s"] for r in peer], "x--", color="grey"
            )
    ax.plot([], [], "x--", color="grey", label="peer (before issue 16)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("components")
    ax.set_ylabel("layer-by-layer check, s (2 cores)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 and 20 cubes across only")
    parser.add_argument("--peer-limit", type=int, default=1400)
    parser.add_argument("--plot", type=Path, help="write the growth plot (PNG) here")
    parser.add_argument("--json", type=Path, help="write the rows (JSON) here")
    args = parser.parse_args()
    sizes = (10, 20) if args.quick else (10, 20, 30, 40)
    cases = []
    for kind, prompt in OBJECTS.items():
        for cubes in sizes:
            cases.append((f"{kind} {cubes}", plan_of(prompt, cubes)))
    for across, height in ((10, 5), (20, 5), (30, 5), (40, 6)) if not args.quick else ((10, 5),):
        cases.append((f"block {across}x{across}x{height}", block(across, height)))
    cases.sort(key=lambda c: len(c[1].components))
    rows = run(cases, args.peer_limit)
    print(f"growth of t2a's time: components^{growth(rows):.2f}")
    if args.plot:
        plot(rows, args.plot)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1, default=str))


if __name__ == "__main__":
    main()
