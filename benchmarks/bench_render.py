"""Benchmark: both labeled views of ~2,000 regions / ~20,000 faces vs pybullet TinyRenderer.

Run: ``python benchmarks/bench_render.py [--size 1024] [--repeat 3] [--wall]``

The object is a voxel terrain (smoothed random heights) labelled by
`t2a.label_faces`. Measured side by side in one process, best of
``--repeat`` runs each:

- ``t2a ids``: the z-buffer / ID buffer of one view (`t2a.render.label_buffer`);
- ``t2a view``: one full labeled view (ID buffer, shading, outlines, anchors,
  label placement, text, PNG), i.e. half of `t2a.render_labels`;
- ``t2a render_labels``: both default views together, as the VLM gets them;
- ``tiny``: pybullet's TinyRenderer (`getCameraImage` with
  ``ER_TINY_RENDERER``, orthographic, segmentation mask on) drawing the same
  face squares (two triangles each, both views' faces) at the same size.

Ratios above 1 mean t2a is faster.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pybullet as pb
from scipy import ndimage

import t2a
from t2a.render import label_buffer
from t2a.render.api import LABEL_VIEWS
from t2a.render.camera import fit_camera
from t2a.render.scene import face_scene


def terrain_faces(n: int = 84, levels: int = 12, sigma: float = 3.0, seed: int = 0):
    """Labeled faces of an n x n voxel terrain of smoothed random heights (pitch 0.1 m)."""
    rng = np.random.default_rng(seed)
    h = ndimage.gaussian_filter(rng.random((n, n)), sigma)
    h = (h - h.min()) / (h.max() - h.min())
    h = 1 + np.floor(h * levels * 0.999).astype(int)
    occ = np.arange(levels)[None, None, :] < h[:, :, None]
    grid = t2a.VoxelGrid(occupancy=occ, origin=np.zeros(3), pitch=0.1)
    return t2a.label_faces(grid)


def best(fn, repeat: int) -> float:
    """Best of ``repeat`` runs, in CPU seconds of this process (``--wall`` for wall time).

    CPU time is what the code costs; on a machine shared with other jobs the
    wall clock mostly measures the queue.
    """
    clock = time.perf_counter if WALL else time.process_time
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)


WALL = False


class Tiny:
    """Triangles as pybullet bodies, and an orthographic TinyRenderer camera.

    TinyRenderer culls back faces, like t2a: the face squares are given
    wound counter-clockwise seen from outside, so both draw the same faces.
    """

    MAX_TRIANGLES = 20000

    def __init__(self, triangles: np.ndarray, size: int) -> None:
        self.client = pb.connect(pb.DIRECT)
        tris = np.asarray(triangles, dtype=float)
        self.triangles = len(tris)
        for start in range(0, len(tris), self.MAX_TRIANGLES):
            chunk = tris[start : start + self.MAX_TRIANGLES]
            verts = chunk.reshape(-1, 3)
            shape = pb.createVisualShape(
                pb.GEOM_MESH,
                vertices=verts.tolist(),
                indices=list(range(len(verts))),
                rgbaColor=[0.8, 0.7, 0.6, 1.0],
                physicsClientId=self.client,
            )
            pb.createMultiBody(baseVisualShapeIndex=shape, physicsClientId=self.client)
        self.size = size
        self.points = tris.reshape(-1, 3)

    @classmethod
    def of_faces(cls, faces, size: int) -> Tiny:
        """The exterior face squares of labeled faces, two triangles each."""
        corners = face_scene(faces).corners
        return cls(np.concatenate([corners[:, [0, 1, 2]], corners[:, [0, 2, 3]]]), size)

    def matrices(self, view: str) -> tuple[list[float], list[float]]:
        cam = fit_camera(view, self.points, self.size)
        radius = float(np.linalg.norm(self.points - cam.center, axis=1).max())
        # TinyRenderer culls by the direction to the eye: a far eye makes that
        # the orthographic view direction everywhere.
        distance = radius + 1000.0
        eye = cam.center + cam.direction * distance
        view_m = pb.computeViewMatrix(eye.tolist(), cam.center.tolist(), cam.up.tolist())
        half = self.size / 2.0 / cam.scale
        near, far = distance - radius - 1.0, distance + radius + 1.0
        proj = [0.0] * 16
        proj[0] = 1.0 / half
        proj[5] = 1.0 / half
        proj[10] = -(far + near) / (far - near)
        proj[14] = -2.0 * far * near / (far - near)
        proj[15] = 1.0
        return list(view_m), proj

    def render(self, view: str) -> np.ndarray:
        view_m, proj = self.matrices(view)
        _, _, _rgb, _, seg = pb.getCameraImage(
            self.size,
            self.size,
            viewMatrix=view_m,
            projectionMatrix=proj,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        return np.asarray(seg)

    def close(self) -> None:
        pb.disconnect(self.client)


def compare(title: str, faces, size: int, repeat: int) -> None:
    """Time t2a against TinyRenderer on one labeled-faces object and print the table."""
    n_faces = sum(len(r.faces) for r in faces.regions)
    print(
        f"\n== {title}: {len(faces.regions)} regions ({len(faces.labels)} labeled), "
        f"{n_faces} exposed faces; images {size} x {size}"
    )
    tiny = Tiny.of_faces(faces, size)
    print(f"pybullet bodies hold {tiny.triangles} triangles")
    view = LABEL_VIEWS[0]

    seg = tiny.render(view)
    ids = label_buffer(faces, size=size, view=view)
    agree = float(((seg >= 0) == (ids >= 0)).mean())
    print(f"coverage agreement t2a vs TinyRenderer (pixels object/background): {agree:.4f}")

    t_tiny = best(lambda: tiny.render(view), repeat)
    t_ids = best(lambda: label_buffer(faces, size=size, view=view), repeat)
    t_view = best(
        lambda: t2a.render_labels(faces, size=size, views=(view,), extra_view=False), repeat
    )
    t_both = best(lambda: t2a.render_labels(faces, size=size, extra_view=False), repeat)
    tiny.close()

    result = t2a.render_labels(faces, size=size, extra_view=False)
    kinds: dict[str, int] = {}
    for row in result.placements:
        for p in row:
            kinds[p.placement or "not visible"] = kinds.get(p.placement or "not visible", 0) + 1
    print(f"placements over both views: {kinds}; labels in no view: {len(result.invisible_labels)}")
    print(f"{'measure':<34}{'seconds':>9}{'ratio vs tiny':>15}")
    print(f"{'TinyRenderer, one view':<34}{t_tiny:>9.3f}{1.0:>15.2f}")
    print(f"{'t2a ID buffer, one view':<34}{t_ids:>9.3f}{t_tiny / t_ids:>15.2f}")
    print(f"{'t2a labeled view, one view':<34}{t_view:>9.3f}{t_tiny / t_view:>15.2f}")
    print(f"{'t2a render_labels, both views':<34}{t_both:>9.3f}{2 * t_tiny / t_both:>15.2f}")
    print("(the last ratio compares with two TinyRenderer frames)")


def compare_mesh(size: int, repeat: int) -> None:
    """render_mesh of a 327,680-triangle sphere vs TinyRenderer drawing its triangles."""
    import trimesh

    from t2a.render.api import DEFAULT_VIEW

    tm = trimesh.creation.icosphere(subdivisions=7)
    mesh = t2a.Mesh(vertices=tm.vertices, faces=tm.faces)
    tiny = Tiny(tm.vertices[tm.faces], size)
    print(f"\n== render_mesh: icosphere, {len(tm.faces)} triangles; images {size} x {size}")
    t_tiny = best(lambda: tiny.render(DEFAULT_VIEW), repeat)
    tiny.close()
    print(f"{'measure':<34}{'seconds':>9}{'ratio vs tiny':>15}")
    print(f"{'TinyRenderer, one view':<34}{t_tiny:>9.3f}{1.0:>15.2f}")
    for ss in (1, 2):
        t = best(lambda ss=ss: t2a.render_mesh(mesh, size=size, supersample=ss), repeat)
        label = f"t2a render_mesh, supersample {ss}"
        print(f"{label:<34}{t:>9.3f}{t_tiny / t:>15.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--wall", action="store_true", help="time by wall clock, not CPU time")
    args = parser.parse_args()
    global WALL
    WALL = args.wall
    print(f"timing: best of {args.repeat}, {'wall-clock' if WALL else 'CPU'} seconds")
    size, repeat = args.size, args.repeat

    compare("voxel terrain (the issue's size)", terrain_faces(), size, repeat)
    bowl = t2a.normalize(t2a.generate("a bowl"))
    compare(
        "parametric bowl, pitch 0.04 m", t2a.label_faces(t2a.voxelize(bowl, 0.04)), size, repeat
    )

    compare_mesh(size, repeat)

    # render_boxes, the planner's assembly picture: 10,000 loose cubes and a solid block.
    rng = np.random.default_rng(1)
    loose = np.argwhere(rng.random((40, 40, 40)) < 0.16)[:10000] * 0.1
    solid = np.argwhere(np.ones((22, 22, 21), dtype=bool))[:10000] * 0.1
    colors = rng.integers(0, 255, (10000, 3)).astype(np.uint8)
    for name, lo in (("scattered", loose), ("solid block", solid)):
        for ss in (1, 2):
            t = best(
                lambda lo=lo, ss=ss: t2a.render_boxes(
                    lo, lo + 0.1, colors[: len(lo)], size=size, supersample=ss
                ),
                repeat,
            )
            print(f"render_boxes, {len(lo)} cubes, {name}, supersample {ss}: {t:.3f} s")


if __name__ == "__main__":
    main()
