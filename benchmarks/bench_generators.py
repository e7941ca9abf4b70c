"""Benchmark: the generators' own cost against their nearest peers.

Run as a script (``python benchmarks/bench_generators.py``). Both sides of
each ratio run in this one process, alternating, best of a few repeats.

- ``load_mesh`` (flattening a scene, keeping group names, checking values)
  against plain ``trimesh.load(path, force="mesh", process=False)``, on the
  shared real meshes and a 20-node GLB scene. Ratio = t2a / trimesh.
- ``build_mesh`` for the paper's prompts (reading the request and building
  the parts), against ``trimesh.creation`` making and concatenating the same
  number of primitives (boxes and 32-sided cylinders). Ratio = t2a / trimesh.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import trimesh

from t2a.generators import build_mesh, load_mesh

PAPER = [
    "Make me a chair",
    "A wide bowl",
    "Assemble a lamp",
    "Build a shelf with two tiers",
    "I want a round coffee table",
    "a table",
    "a trash can",
    "a stool",
]
SHARED = Path(__file__).resolve().parents[2] / "shared" / "meshes"


def best(fn: Callable[[], object], repeats: int) -> float:
    """Fastest of ``repeats`` runs, seconds."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def scene_file(folder: Path) -> Path:
    """A GLB scene of 20 transformed nodes (boxes and cylinders)."""
    rng = np.random.default_rng(0)
    scene = trimesh.Scene()
    for i in range(20):
        geom = (
            trimesh.creation.box((0.1, 0.2, 0.3)) if i % 2 else trimesh.creation.cylinder(0.05, 0.4)
        )
        pose = trimesh.transformations.random_rotation_matrix(rng.random(3))
        pose[:3, 3] = rng.random(3)
        scene.add_geometry(geom, node_name=f"Node_{i:02d}.001", transform=pose)
    path = folder / "scene.glb"
    scene.export(path)
    return path


def peer_primitives(n_box: int, n_round: int) -> trimesh.Trimesh:
    parts = [trimesh.creation.box((0.1, 0.1, 0.1)) for _ in range(n_box)]
    parts += [trimesh.creation.cylinder(0.05, 0.3, sections=32) for _ in range(n_round)]
    return trimesh.util.concatenate(parts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"load_mesh vs trimesh.load (ms, best of {args.repeats})")
    with tempfile.TemporaryDirectory() as tmp:
        files = (
            sorted(SHARED.glob("*.obj")) + sorted(SHARED.glob("*.stl")) if SHARED.is_dir() else []
        )
        files.append(scene_file(Path(tmp)))
        for path in files:
            ours = best(lambda p=path: load_mesh(p), args.repeats)
            peer = best(
                lambda p=path: trimesh.load(str(p), force="mesh", process=False), args.repeats
            )
            print(f"  {path.name:24} t2a {ours * 1e3:8.2f}  trimesh {peer * 1e3:8.2f}  "
                  f"ratio {ours / peer:5.2f}")  # fmt: skip
    print("build_mesh vs trimesh.creation of as many primitives (ms)")
    for prompt in PAPER:
        mesh = build_mesh(prompt)
        faces = len(mesh.faces)
        n_round = faces // 128
        n_box = max(1, (faces - 128 * n_round) // 12)
        ours = best(lambda p=prompt: build_mesh(p), args.repeats)
        peer = best(lambda b=n_box, r=n_round: peer_primitives(b, r), args.repeats)
        print(f"  {prompt:30} {faces:5d} faces  t2a {ours * 1e3:7.2f}  trimesh {peer * 1e3:7.2f}  "
              f"ratio {ours / peer:5.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
