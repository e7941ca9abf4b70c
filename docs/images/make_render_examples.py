"""Regenerate the pictures of docs/render.md: ``python docs/images/make_render_examples.py``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import t2a

HERE = Path(__file__).resolve().parent
SIZE = 512


def main() -> None:
    chair = t2a.normalize(t2a.generate("a chair"))
    (HERE / "render_chair_mesh.png").write_bytes(t2a.render_mesh(chair, size=SIZE))
    grid = t2a.voxelize(chair, 0.05)
    faces = t2a.label_faces(grid)
    views = t2a.render_labels(faces, size=SIZE, extra_view=False)
    for name, data in zip(views.views, views.images):
        (HERE / f"render_chair_labels_{name}.png").write_bytes(data)

    # The assembly picture: cubes, and thin panels on the upward regions.
    lo = grid.centers() - grid.pitch / 2
    hi = lo + grid.pitch
    panels_lo, panels_hi = [], []
    for region in faces.regions:
        if region.direction == "+z" and region.label is not None:
            half = np.array([grid.pitch / 2, grid.pitch / 2, 0.0])
            top = grid.origin + grid.pitch * region.faces + np.array([0.0, 0.0, grid.pitch / 2])
            panels_lo.append(top - half)
            panels_hi.append(top + half + np.array([0.0, 0.0, 0.012]))
    p_lo, p_hi = np.vstack(panels_lo), np.vstack(panels_hi)
    colors = np.vstack(
        [
            np.tile([[205, 205, 210]], (len(lo), 1)),
            np.tile([[232, 128, 40]], (len(p_lo), 1)),
        ]
    ).astype(np.uint8)
    boxes = t2a.render_boxes(
        np.vstack([lo, p_lo]),
        np.vstack([hi, p_hi]),
        colors,
        size=SIZE,
        view="front-left-above",
        supersample=2,
    )
    (HERE / "render_chair_boxes.png").write_bytes(boxes)

    for prompt, name, pitch in (
        ("a bowl", "bowl", 0.04),
        ("a round coffee table", "coffee_table", 0.05),
    ):
        mesh = t2a.normalize(t2a.generate(prompt))
        faces = t2a.label_faces(t2a.voxelize(mesh, pitch))
        views = t2a.render_labels(faces, size=SIZE, extra_view=False)
        (HERE / f"render_{name}_labels.png").write_bytes(views.images[0])


if __name__ == "__main__":
    main()
