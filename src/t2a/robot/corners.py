"""Inside corners: panels the plan itself puts into each other, by one panel thickness.

A seat panel and the backrest panel above it meet at an inside corner; in the
finished object as the plan gives it (`t2a.assembly.corridor`) they overlap by
one thickness. The checks excuse that contact (`CollisionScene.excuse`) and the
PyBullet executor turns it off, from the same list. Numpy only.
"""

from __future__ import annotations

import numpy as np

from t2a.models import Component, ComponentLibrary
from t2a.robot.frames import held_size, pose_to_matrix

__all__ = ["inside_corners"]


def inside_corners(
    components: tuple[Component, ...], lib: ComponentLibrary, margin: float
) -> dict[int, tuple[int, ...]]:
    """Panel -> earlier panels its target box overlaps by at most one thickness.

    Two panels on the faces of an inside corner (a seat panel and the backrest
    panel above it) overlap by one panel thickness in the finished object as the
    plan gives it (`t2a.assembly.corridor`); the held panel is excused from
    colliding with those, nothing else is (`CollisionScene.excuse`; the PyBullet
    executor turns their contact off the same way).

    Args:
        components: the plan's components in build order (build frame).
        lib: component sizes.
        margin: the box shrink per side (m) the checks use.

    Returns:
        ``{later panel index: (earlier panel indices, ...)}``.
    """
    idx = [k for k, c in enumerate(components) if c.kind == "panel"]
    if len(idx) < 2:
        return {}
    lo, hi = [], []
    for k in idx:
        c = components[k]
        rot = pose_to_matrix(c.pose)[:3, :3]
        half = 0.5 * np.abs(rot) @ held_size("panel", lib)
        lo.append(c.pose[:3] - half)
        hi.append(c.pose[:3] + half)
    lo_a, hi_a = np.array(lo), np.array(hi)
    depth = np.minimum(hi_a[:, None], hi_a[None]) - np.maximum(lo_a[:, None], lo_a[None])
    lap = depth.min(axis=2)  # (n, n): overlap along the thinnest axis, m
    corner = (lap > 2 * margin) & (lap <= lib.panel_thickness + 1e-9)
    out: dict[int, tuple[int, ...]] = {}
    for a, b in zip(*np.nonzero(np.triu(corner, 1))):
        later, earlier = max(idx[a], idx[b]), min(idx[a], idx[b])
        out[later] = (*out.get(later, ()), earlier)
    return out
