"""Benchmark: assembly planning and the stability program at 1k, 10k and 50k components.

Run as a script: ``python benchmarks/bench_assembly.py [--quick]``.

Measured side by side in one process:

1. **Planning.** The paper's shelf and chair from the offline generator,
   voxelized at pitches that give about 1k, 10k and 50k cubes, panels on every
   upward face: `plan_assembly` against the paper's own ordering (a plain
   bottom-to-top sort of the voxel centres, which checks nothing), and
   `verify_sequence`.
2. **Stability.** The finished structure's program (`check_stability`,
   ``sequence="none"``), HiGHS's interior point method against its dual
   simplex, on the 1k chair (overhanging seat and backrest: every side face
   stays in the program), and on hollow towers of about 1k, 10k and 50k
   cubes (walls on columns: the reduced program is nearly determinate), with
   the per-layer checks at 1k and 10k.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

import t2a


def timed(fn, *args, **kwargs):
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - start


def faces_and_top(grid, prompt):
    faces = t2a.label_faces(grid)
    labels = tuple(r.label for r in faces.regions if r.label is not None and r.direction == "+z")
    return faces, t2a.Assignment(prompt=prompt, labels=labels, method="rule")


def design(prompt: str, target: int):
    """A grid of ``prompt`` with about ``target`` cubes, its faces and top-panel assignment."""
    mesh = t2a.normalize(t2a.generate(prompt))
    pitch = 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        for _ in range(8):
            grid = t2a.voxelize(mesh, pitch, max_cubes=None)
            if abs(grid.count / target - 1) < 0.15:
                break
            pitch *= (grid.count / target) ** (1 / 3)
    return (grid, *faces_and_top(grid, prompt))


def tower(target: int):
    """A hollow square tower, walls one cube thick, about ``target`` cubes."""
    side = max(3, round((target / 4) ** (1 / 2) / 2))
    height = max(1, round(target / (4 * (side - 1))))
    occ = np.zeros((side, side, height), bool)
    occ[[0, -1], :, :] = True
    occ[:, [0, -1], :] = True
    grid = t2a.VoxelGrid(occupancy=occ, origin=[0.0, 0.0, 0.05], pitch=0.1)
    return (grid, *faces_and_top(grid, "a tower"))


def paper_sort(grid):
    """The paper's order: voxel centres sorted bottom to top (z, then y, then x)."""
    c = grid.centers()
    return c[np.lexsort((c[:, 0], c[:, 1], c[:, 2]))]


def bench_planning(targets) -> None:
    print("planning: plan_assembly vs the paper's bottom-to-top sort")
    print(f"{'object':8s} {'cubes':>7s} {'comps':>7s} {'plan s':>8s} {'sort s':>8s} "
          f"{'plan/sort':>10s} {'verify s':>9s}")  # fmt: skip
    for prompt, name in (("build a shelf with two tiers", "shelf"), ("make me a chair", "chair")):
        for target in targets:
            grid, faces, assignment = design(prompt, target)
            plan, t_plan = timed(t2a.plan_assembly, grid, faces, assignment)
            _, t_sort = timed(paper_sort, grid)
            found, t_verify = timed(t2a.verify_sequence, plan)
            assert not found, found[:3]
            print(
                f"{name:8s} {grid.count:7d} {len(plan.components):7d} {t_plan:8.3f} "
                f"{t_sort:8.4f} {t_plan / t_sort:10.0f} {t_verify:9.3f}",
                flush=True,
            )


def bench_stability(targets, limit: float = 300.0) -> None:
    print("\nstability: hollow towers (walls on columns), finished structure and per layer")
    print(f"{'tower':8s} {'comps':>7s} {'final s':>8s} {'layers s':>9s} {'states':>7s} "
          f"{'margin':>8s} {'exact':>6s}")  # fmt: skip
    for target in targets:
        grid, faces, assignment = tower(target)
        plan = t2a.plan_assembly(grid, faces, assignment)
        n = len(plan.components)
        report, t_final = timed(t2a.check_stability, plan, sequence="none")
        t_layers, states = float("nan"), 0
        if n <= 15_000:
            layered, t_layers = timed(t2a.check_stability, plan, sequence="layers")
            states = len(layered.checks)
        print(
            f"{'':8s} {n:7d} {t_final:8.2f} {t_layers:9.2f} {states:7d} "
            f"{report.margin:8.2f} {report.exact!s:>6s}",
            flush=True,
        )
    print("\nstability: the 1k chair (every side face of its seat and backrest stays)")
    grid, faces, assignment = design("make me a chair", 1_000)
    plan = t2a.plan_assembly(grid, faces, assignment)
    times = {}
    for method in ("highs-ipm", "highs-ds"):
        try:
            report, times[method] = timed(
                t2a.check_stability,
                plan,
                sequence="none",
                exact_limit=0,
                method=method,
                time_limit=limit,
            )
            margin = f"{report.margin:.3f}"
        except t2a.PlanError:
            times[method], margin = float("inf"), f"> {limit:.0f} s"
        print(f"chair {len(plan.components)} components, {method}: "
              f"{times[method]:.1f} s, margin {margin}", flush=True)  # fmt: skip
    print(f"dual simplex / interior point: {times['highs-ds'] / times['highs-ipm']:.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="only about 1k components")
    args = parser.parse_args()
    targets = (1_000,) if args.quick else (1_000, 10_000, 50_000)
    bench_planning(targets)
    bench_stability(targets)


if __name__ == "__main__":
    main()
