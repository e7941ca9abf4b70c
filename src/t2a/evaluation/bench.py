"""`t2a bench`: objects × assigners, judged for function, with counts, checks and timings.

Each job designs one object with one assigner (`t2a.Design`) and measures:
functional agreement (`t2a.evaluation.manifest.agreement`), panel count,
the reachable share of the exterior faces, stability, robot cycle time (when
the robot check runs) and the time per stage. Jobs run in several processes
(``workers``), or on a Ray cluster when ``ray_address`` is given and the
``t2a[ray]`` extra is installed.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from t2a._files import write_atomic
from t2a.errors import T2AError
from t2a.evaluation.manifest import BenchObject, Manifest, agreement, covered_parts, load_manifest

__all__ = ["BenchResult", "markdown_table", "run_bench", "summarize", "write_results"]

DEFAULT_ASSIGNERS = ("heuristic", "rule", "random")


@dataclass
class BenchResult:
    """One object designed by one assigner."""

    object: str
    assigner: str
    agrees: bool | None = None
    covered: list[str] = field(default_factory=list)
    labels: list[int] = field(default_factory=list)
    panels: int = 0
    cubes: int = 0
    reachable_share: float = 0.0
    stable: bool | None = None
    margin: float | None = None
    feasible: bool | None = None
    cycle_time: float | None = None
    timings: dict[str, float] = field(default_factory=dict)
    error: str | None = None


def _job(args: tuple[BenchObject, str | None, str, dict[str, Any]]) -> BenchResult:
    obj, mesh_path, assigner, options = args
    from t2a.pipeline.design import Design

    result = BenchResult(object=obj.name, assigner=assigner)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            opts = {**options, **obj.options, "assigner": assigner}
            if mesh_path is not None:
                if obj.up:
                    opts["up"] = obj.up
                design = Design.from_mesh(mesh_path, obj.prompt, **opts)
            else:
                design = Design.from_prompt(obj.prompt, **opts)
    except T2AError as exc:
        result.error = str(exc)
        return result
    faces, a = design.faces, design.assignment
    assert faces is not None and design.plan is not None and design.grid is not None
    result.labels = list(a.labels)
    result.agrees = agreement(a.labels, faces, obj)
    result.covered = sorted(covered_parts(a.labels, faces, obj))
    result.panels = int((design.plan.types == 1).sum())
    result.cubes = design.grid.count
    total = sum(len(r.faces) for r in faces.regions)
    result.reachable_share = sum(len(r.faces) for r in faces.regions if r.reachable) / total
    if design.stability is not None:
        result.stable = bool(design.stability.stable)
        result.margin = float(design.stability.margin)
    if design.feasibility is not None:
        result.feasible = bool(design.feasibility.ok)
        result.cycle_time = float(design.feasibility.total_time)
    result.timings = dict(design.timings)
    return result


def run_bench(
    manifest: Manifest | str | Path | None = None,
    assigners: Sequence[str] = DEFAULT_ASSIGNERS,
    *,
    workers: int | None = None,
    ray_address: str | None = None,
    progress: Callable[[int, int, BenchResult], None] | None = None,
    **options: Any,
) -> list[BenchResult]:
    """Design every manifest object with every assigner.

    Args:
        manifest: a `Manifest`, a manifest file, or None for the built-in objects.
        assigners: assigner names; ``vlm`` needs a configured provider.
        workers: processes (default: the CPU count; 1 runs in this process).
        ray_address: run the jobs on this Ray cluster (``"auto"`` or ``"local"``
            for a local instance) instead of local processes.
        progress: called with ``(done, total, result)`` as each job finishes.
        **options: `t2a.pipeline.options.DesignOptions` fields for every job
            (e.g. ``check_robot=False``).

    Returns:
        One `BenchResult` per object and assigner, in manifest order.
    """
    if not isinstance(manifest, Manifest):
        manifest = load_manifest(manifest)
    jobs = []
    for obj in manifest.objects:
        path = manifest.mesh_path(obj)
        for assigner in assigners:
            jobs.append((obj, str(path) if path else None, assigner, dict(options)))
    report = progress or (lambda done, total, result: None)
    if ray_address is not None:
        results = _run_ray(jobs, ray_address)
        for i, r in enumerate(results):
            report(i + 1, len(jobs), r)
        return results
    workers = workers or os.cpu_count() or 1
    if workers <= 1 or len(jobs) <= 1:
        results = []
        for j in jobs:
            results.append(_job(j))
            report(len(results), len(jobs), results[-1])
        return results
    # Spawned, not forked: a process that has solved a stability program holds HiGHS's
    # thread pool, and a forked child of it hangs in its first solve.
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=spawn) as pool:
        futures = {pool.submit(_job, j): i for i, j in enumerate(jobs)}
        slots: list[BenchResult | None] = [None] * len(jobs)
        for done, future in enumerate(as_completed(futures), start=1):
            slots[futures[future]] = future.result()
            report(done, len(jobs), future.result())
    return [r for r in slots if r is not None]


def _run_ray(jobs: list[Any], address: str) -> list[BenchResult]:
    try:
        import ray
    except ImportError:
        raise T2AError(
            "a Ray address was given but Ray is not installed: pip install 't2a[ray]'"
        ) from None
    ray.init(address=None if address == "local" else address, ignore_reinit_error=True)
    remote = ray.remote(_job)
    return list(ray.get([remote.remote(j) for j in jobs]))


def summarize(results: Sequence[BenchResult]) -> dict[str, dict[str, float]]:
    """Per assigner: agreement rate, mean panels, stable share, failures."""
    out: dict[str, dict[str, float]] = {}
    for name in dict.fromkeys(r.assigner for r in results):
        rows = [r for r in results if r.assigner == name]
        done = [r for r in rows if r.error is None]
        out[name] = {
            "objects": len(rows),
            "agreement": sum(bool(r.agrees) for r in done) / len(rows) if rows else 0.0,
            "mean_panels": sum(r.panels for r in done) / len(done) if done else 0.0,
            "stable_share": sum(bool(r.stable) for r in done) / len(done) if done else 0.0,
            "errors": len(rows) - len(done),
        }
    return out


def markdown_table(results: Sequence[BenchResult]) -> str:
    """Objects as rows, assigners as columns: agreement mark and panel count, then a summary."""
    assigners = list(dict.fromkeys(r.assigner for r in results))
    objects = list(dict.fromkeys(r.object for r in results))
    cell = {(r.object, r.assigner): r for r in results}
    lines = [
        "| object | " + " | ".join(assigners) + " |",
        "|---" * (len(assigners) + 1) + "|",
    ]
    for obj in objects:
        marks = []
        for a in assigners:
            r = cell.get((obj, a))
            if r is None:
                marks.append("")
            elif r.error is not None:
                marks.append("error")
            else:
                marks.append(f"{'yes' if r.agrees else 'no'} ({r.panels} panels)")
        lines.append(f"| {obj} | " + " | ".join(marks) + " |")
    summary = summarize(results)
    lines.append(
        "| **agreement** | "
        + " | ".join(f"**{100 * summary[a]['agreement']:.0f} %**" for a in assigners)
        + " |"
    )
    return "\n".join(lines)


def write_results(results: Sequence[BenchResult], folder: str | Path) -> Path:
    """Write ``results.json``, ``results.md`` and, with matplotlib, ``agreement.png``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    data = {"results": [asdict(r) for r in results], "summary": summarize(results)}
    write_atomic(folder / "results.json", json.dumps(data, indent=2))
    write_atomic(folder / "results.md", markdown_table(results) + "\n")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return folder
    summary = summarize(results)
    fig, ax = plt.subplots(figsize=(5, 3), dpi=120)
    names = list(summary)
    ax.bar(names, [100 * summary[n]["agreement"] for n in names], color="#4c78a8")
    ax.set_ylabel("functional agreement (%)")
    ax.set_ylim(0, 100)
    fig.tight_layout()
    fig.savefig(folder / "agreement.png")
    plt.close(fig)
    return folder
