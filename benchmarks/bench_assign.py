"""Benchmark: the offline ``heuristic`` assigner against the ``rule`` baseline and ``label_faces``.

Run as a script (``python benchmarks/bench_assign.py``). On the same labeled
faces, in this one process, alternating and keeping the best of a few repeats:

- ``label_faces`` (the stage before; the peer the assigner should be cheap next to);
- ``assign(method="rule")`` (the paper's baseline: one pass over the regions);
- ``assign(method="heuristic")`` (descriptors, finders, notes);
- ``feedback("no panels on the backrest")`` with the heuristic reader.

Objects: the parametric chair, shelf and bowl at 5 cm cubes, and a closed
icosphere (the worst case: a round surface breaks into thousands of small
regions) at about 24³ and 40³ cells. Ratios are heuristic / peer.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable

import trimesh

import t2a


def best(fn: Callable[[], object], repeats: int = 5) -> float:
    """Best wall time of ``repeats`` calls, seconds."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def cases() -> list[tuple[str, str, str, t2a.Mesh, float]]:
    """(name, prompt, feedback request, mesh, pitch) of each case."""
    out = []
    for prompt, request in (
        ("Make me a chair", "no panels on the backrest"),
        ("a bookshelf with five shelves", "only the bottom two tiers"),
        ("A wide bowl", "Panels only for the bottom"),
    ):
        out.append((prompt, prompt, request, t2a.normalize(t2a.generate(prompt)), 0.05))
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=0.5)
    mesh = t2a.normalize(t2a.Mesh(vertices=sphere.vertices, faces=sphere.faces))
    for n in (24, 40):
        out.append((f"icosphere {n}^3", "a bowl", "also the rim", mesh, 1.0 / n))
    return out


def measure(name: str, prompt: str, request: str, mesh: t2a.Mesh, pitch: float) -> None:
    """Time one case and print its row."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, pitch)
        faces = t2a.label_faces(grid)
    first = t2a.assign(prompt, faces, grid=grid)
    t_label = best(lambda: t2a.label_faces(grid))
    t_rule = best(lambda: t2a.assign(prompt, faces, method="rule"))
    t_heur = best(lambda: t2a.assign(prompt, faces, grid=grid))
    t_fb = best(lambda: t2a.feedback(first, request, faces, grid=grid))
    print(
        f"{name:32} {grid.count:7d} {len(faces.regions):7d} {1e3 * t_label:9.1f}ms "
        f"{1e3 * t_rule:6.2f}ms {1e3 * t_heur:7.1f}ms {1e3 * t_fb:6.1f}ms "
        f"{t_heur / t_label:7.2f} {t_heur / t_rule:7.0f}"
    )


def main() -> None:
    t2a.get_assigner("heuristic")  # load the plugins outside the timings
    print(
        f"{'case':32} {'cells':>7} {'regions':>7} {'label_faces':>11} {'rule':>8} "
        f"{'heuristic':>9} {'feedback':>8} {'h/label':>7} {'h/rule':>7}"
    )
    for case in cases():
        measure(*case)


if __name__ == "__main__":
    main()
