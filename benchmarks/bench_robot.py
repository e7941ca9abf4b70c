"""Robot benchmark: IK against ur-analytic-ik, check_plan against robot time, sim speed.

Run: ``python benchmarks/bench_robot.py [--quick]``. Prints, in one process:

1. IK per pose on the UR20: t2a's ``URArm.ik`` (Pinocchio CLIK from a nearby
   seed, as the checks call it; and without a seed) and the closed-form
   ``analytic_ik``, against ``ur_analytic_ik.ur20.inverse_kinematics`` (the
   peer; skipped with a note when not installed: ``pip install ur-analytic-ik``).
2. ``check_plan`` on the paper's chair at the default cube size (10 cm): wall
   time per component against the robot time it checks.
3. The PyBullet reference executor on the same chair: real-time factor and
   the largest placement error.
4. With ``--objects``: the paper's objects (`t2a.evaluation.paper.PAPER_BUILDS`)
   through `t2a.Design` at the default cell: components, turns of the table,
   check wall time against the robot time it checks.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import t2a
from t2a.robot import UR20
from t2a.robot.kinematics import analytic_ik


def _per_call(fn, items, repeat: int = 1) -> float:
    t0 = time.perf_counter()
    for _ in range(repeat):
        for item in items:
            fn(item)
    return (time.perf_counter() - t0) / (repeat * len(items))


def bench_ik(n: int) -> None:
    arm = UR20()
    rng = np.random.default_rng(0)
    qs = rng.uniform(-2.5, 2.5, (n, 6))
    poses = [arm.fk(q) for q in qs]
    seeds = qs + rng.normal(0, 0.05, qs.shape)  # the checks seed from a nearby solution
    pairs = list(zip(poses, seeds))
    seeded = _per_call(lambda ps: arm.ik(ps[0], ps[1]), pairs)
    unseeded = _per_call(arm.ik, poses)
    closed = _per_call(lambda p: analytic_ik(arm.params, p), poses)
    print("IK per pose (UR20):")
    print(f"  t2a URArm.ik, seeded (CLIK)      {seeded * 1e6:9.1f} us")
    print(f"  t2a URArm.ik, no seed            {unseeded * 1e6:9.1f} us")
    print(f"  t2a analytic_ik (8 branches)     {closed * 1e6:9.1f} us")
    try:
        import ur_analytic_ik
    except ImportError:
        print("  ur-analytic-ik: not installed (pip install ur-analytic-ik); peer skipped")
        return
    peer = _per_call(ur_analytic_ik.ur20.inverse_kinematics, poses)
    print(f"  ur_analytic_ik.ur20 (peer)       {peer * 1e6:9.1f} us")
    print(f"  ratio seeded CLIK / peer          {seeded / peer:9.2f}")
    print(f"  ratio t2a analytic / peer         {closed / peer:9.2f}")


def chair_plan() -> t2a.AssemblyPlan:
    prompt = "make me a chair"
    mesh = t2a.normalize(t2a.generate(prompt))
    grid = t2a.voxelize(mesh, 0.1)
    faces = t2a.label_faces(grid)
    seat = tuple(r.label for r in faces.regions if "seat" in r.parts and r.direction == "+z")
    assignment = t2a.Assignment(prompt=prompt, labels=seat, method="rule")
    return t2a.plan_assembly(grid, faces, assignment)


def bench_check(plan: t2a.AssemblyPlan) -> t2a.FeasibilityReport:
    t0 = time.perf_counter()
    report = t2a.check_plan(plan)
    wall = time.perf_counter() - t0
    n = len(plan.components)
    robot = report.total_time
    print(f"check_plan, chair at 10 cm ({n} components, ok={report.ok}):")
    print(f"  wall time per component          {wall / n * 1e3:9.1f} ms")
    print(f"  robot time per component         {robot / n:9.2f} s")
    print(f"  robot time / check time           {robot / wall:9.1f} x")
    return report


def bench_sim(plan: t2a.AssemblyPlan, report: t2a.FeasibilityReport) -> None:
    sim = t2a.get_executor("pybullet").execute(plan, None, report)
    s = sim.stats
    print("PyBullet reference executor, same chair:")
    print(f"  simulated {s['sim_time']:.0f} s in {s['wall_time']:.0f} s wall")
    print(f"  real-time factor                 {s['real_time_factor']:9.1f} x")
    print(f"  max placement error              {s['max_position_error'] * 1e3:9.2f} mm")
    print(f"  max settling displacement        {s['max_settled'] * 1e3:9.2f} mm")
    print(f"  ok: {sim.ok} ({sim.message})")


def bench_objects() -> None:
    from t2a.evaluation.paper import PAPER_BUILDS

    print("check_plan on the paper's objects (t2a.Design, default cell, 10 cm):")
    print(
        f"  {'object':20s} {'parts':>6s} {'ok':>5s} {'turns':>6s} {'check s':>8s} "
        f"{'robot s':>8s} {'ratio':>6s}"
    )
    for name, (prompt, feedback) in PAPER_BUILDS.items():
        design = t2a.Design.from_prompt(prompt, image_size=64, check_robot=False)
        if feedback:
            design.feedback(feedback)
        t0 = time.perf_counter()
        report = t2a.check_plan(design.plan)
        wall = time.perf_counter() - t0
        turns = sum(s.kind == "turn" for s in report.segments())
        print(
            f"  {name:20s} {len(design.plan.components):6d} {report.ok!s:>5s} "
            f"{turns:6d} {wall:8.1f} {report.total_time:8.0f} {report.total_time / wall:6.1f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="IK only")
    ap.add_argument("--objects", action="store_true", help="also the paper's objects")
    args = ap.parse_args()
    bench_ik(200 if args.quick else 1000)
    if args.quick:
        return
    plan = chair_plan()
    report = bench_check(plan)
    bench_sim(plan, report)
    if args.objects:
        bench_objects()


if __name__ == "__main__":
    main()
