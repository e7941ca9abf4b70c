"""Benchmark: t2a ``voxelize + label_faces`` against trimesh ``mesh.voxelized(pitch).fill()``.

Run as a script (``python benchmarks/bench_discretize.py``). Both sides run in
this one process on the same meshes and grids, alternating, and the best of a
few repeats is kept. Two meshes:

- a closed 327,680-triangle icosphere (radius 0.5 m);
- an open polygon soup of about 50,000 triangles: overlapping capless
  cylinders, open boxes and sphere patches at random poses.

Grids of about 32³, 64³ and 128³ cells (pitch = largest extent / n). The ratio
printed is t2a time / trimesh time (below 1: t2a is faster).
"""

from __future__ import annotations

import argparse
import time
import warnings
from collections.abc import Callable

import numpy as np
import trimesh

import t2a


def closed_sphere() -> trimesh.Trimesh:
    """A watertight icosphere of 327,680 triangles, radius 0.5 m."""
    return trimesh.creation.icosphere(subdivisions=7, radius=0.5)


def polygon_soup(target: int = 50_000, seed: int = 0) -> trimesh.Trimesh:
    """An open, non-manifold soup of about ``target`` triangles in a ~1 m box."""
    rng = np.random.default_rng(seed)
    pieces: list[trimesh.Trimesh] = []
    count = 0
    while count < target:
        kind = rng.integers(3)
        if kind == 0:
            piece = trimesh.creation.cylinder(
                radius=rng.uniform(0.02, 0.15), height=rng.uniform(0.1, 0.8), sections=48
            )
        elif kind == 1:
            piece = trimesh.creation.box(extents=rng.uniform(0.05, 0.5, 3))
            piece = piece.subdivide().subdivide()
        else:
            piece = trimesh.creation.icosphere(subdivisions=3, radius=rng.uniform(0.05, 0.25))
        # open it: drop a random third of the faces
        keep = rng.random(len(piece.faces)) > 0.33
        piece = trimesh.Trimesh(piece.vertices, piece.faces[keep], process=False)
        rotation = trimesh.transformations.random_rotation_matrix(rng.random(3))
        rotation[:3, 3] = rng.uniform(-0.4, 0.4, 3)
        piece.apply_transform(rotation)
        pieces.append(piece)
        count += len(piece.faces)
    return trimesh.util.concatenate(pieces)


def best_of(fn: Callable[[], object], repeats: int) -> float:
    """Best wall time of ``repeats`` calls, seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[32, 64, 128])
    args = parser.parse_args()

    meshes = {"closed sphere": closed_sphere(), "open soup": polygon_soup()}
    print(
        f"{'mesh':<14} {'tris':>7} {'grid':>5} {'cubes':>8} {'t2a s':>8} {'trimesh s':>10} "
        f"{'ratio':>6} {'t2a µs/cell':>12} {'regions':>8}"
    )
    for name, tm in meshes.items():
        mesh = t2a.normalize(tm)
        for n in args.sizes:
            pitch = float(mesh.extents.max()) / n

            def ours(mesh=mesh, pitch=pitch) -> tuple[t2a.LabeledFaces, t2a.VoxelGrid]:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", t2a.T2AWarning)
                    grid = t2a.voxelize(mesh, pitch, max_cubes=None, islands="keep")
                return t2a.label_faces(grid), grid

            def theirs(tm=tm, pitch=pitch) -> object:
                return tm.voxelized(pitch).fill()

            ours()  # warm caches and imports
            t_ours = best_of(ours, args.repeats)
            t_theirs = best_of(theirs, args.repeats)
            faces, grid = ours()
            per_cell = 1e6 * t_ours / int(np.prod(grid.shape))
            print(
                f"{name:<14} {len(tm.faces):>7} {n:>4}³ {grid.count:>8} {t_ours:>8.3f} "
                f"{t_theirs:>10.3f} {t_ours / t_theirs:>6.2f} {per_cell:>12.3f} "
                f"{len(faces.regions):>8}"
            )


if __name__ == "__main__":
    main()
