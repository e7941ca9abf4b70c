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
5. With ``--failing``: a tall bin (a 0.8 x 0.8 x 1.0 m open box with 5 cm walls,
   made with trimesh, panels on its walls by the heuristic) checked as it is at
   the default cell, then the same plan where it cannot be built: on a smaller
   turntable (a few corner cubes off its top), with the robot out of reach of
   all of it, with a 0.6 m gripper body (a harder cell: about a third of the
   parts fail, and every move that passes costs several times more to check),
   and on a table with quarter-turn stops (the check before the angle search). Failing components
   and check time (CPU seconds, which the other jobs on a shared machine do not
   inflate, and wall seconds) side by side, with the ratio to the feasible check.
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


def bin_plan(folder: str) -> t2a.AssemblyPlan:
    """The heuristic plan of a 0.8 x 0.8 x 1.0 m open box with 5 cm walls, 10 cm cubes."""
    import trimesh

    w, h, t = 0.8, 1.0, 0.05
    boxes = [((w, w, t), (0, 0, t / 2))]
    for sign in (-1, 1):
        boxes.append(((t, w, h), (sign * (w - t) / 2, 0, h / 2)))
        boxes.append(((w, t, h), (0, sign * (w - t) / 2, h / 2)))
    parts = []
    for size, at in boxes:
        part = trimesh.creation.box(extents=size)
        part.apply_translation(at)
        parts.append(part)
    path = f"{folder}/bin.stl"
    trimesh.util.concatenate(parts).export(path)
    design = t2a.Design.from_mesh(
        path, "a trash can", pitch=0.1, height=1.0, image_size=64, check_robot=False
    )
    return design.plan


def bench_failing() -> None:
    import math
    import tempfile

    from t2a.models import Gripper, Turntable

    with tempfile.TemporaryDirectory() as folder:
        plan = bin_plan(folder)
    default = plan.cell
    far = default.base_pose.copy()
    far[1] = -3.5
    cases = [
        ("feasible, default cell", default),
        (
            "turntable 0.55 m radius",
            default.model_copy(update={"turntable": Turntable(radius=0.55)}),
        ),
        ("robot 3.5 m away", default.model_copy(update={"base_pose": far})),
        ("gripper body 0.6 m", default.model_copy(update={"gripper": Gripper(body=(0.6, 0.6))})),
        (
            "quarter-turn stops",
            default.model_copy(update={"turntable": Turntable(step=math.pi / 2)}),
        ),
    ]
    n = len(plan.components)
    print(f"check_plan, a 0.8 x 0.8 x 1.0 m bin ({n} components), feasible and failing:")
    print(f"  {'case':26s} {'fail':>5s} {'cpu s':>7s} {'wall s':>7s} {'x feasible':>10s}")
    base = None
    for name, cell in cases:
        t0, c0 = time.perf_counter(), time.process_time()
        report = t2a.check_plan(plan.model_copy(update={"cell": cell}))
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        base = base or cpu
        fails = len(report.failures())
        print(f"  {name:26s} {fails:5d} {cpu:7.1f} {wall:7.1f} {cpu / base:10.2f}")
        if report.findings:
            for f in report.findings:
                print(f"    {f.message[:110]}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="IK only")
    ap.add_argument("--objects", action="store_true", help="also the paper's objects")
    ap.add_argument("--failing", action="store_true", help="only a bin, feasible and failing")
    args = ap.parse_args()
    if args.failing:
        bench_failing()
        return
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
