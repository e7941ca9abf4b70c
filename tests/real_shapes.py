"""Furniture and containers as polygon soup, at real sizes (metres, z up).

Boxes (or prisms) concatenated without merging, the way downloaded meshes
are made; shared by the tests of the heuristic and of whole runs.
"""

from __future__ import annotations

import trimesh


def box(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float):
    b = trimesh.creation.box(extents=[x1 - x0, y1 - y0, z1 - z0])
    b.apply_translation([(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2])
    return b


def soup(parts):
    return trimesh.util.concatenate(parts)


def bookcase(boards: int = 3, width: float = 0.8, divider: bool = True):
    """0.3 m deep, 1.0 m tall, 2 cm boards; a middle divider from floor to top."""
    d, h, t = 0.3, 1.0, 0.02
    w = width
    parts = [
        box(-w / 2, -w / 2 + t, 0, d, 0, h),
        box(w / 2 - t, w / 2, 0, d, 0, h),
        box(-w / 2, w / 2, 0, d, h - t, h),
        box(-w / 2, w / 2, 0, d, 0, t),
    ]
    for k in range(1, boards + 1):
        z = k * h / (boards + 1)
        parts.append(box(-w / 2, w / 2, 0, d, z - t / 2, z + t / 2))
    if divider:
        parts.append(box(-t / 2, t / 2, 0, d, 0, h))
    return soup(parts)


def sofa():
    """1.8 m wide, 0.85 m deep: seat at 0.45 m, back at the rear (+y) to 0.9 m, arms."""
    w, d, h, seat = 1.8, 0.85, 0.9, 0.45
    parts = [
        box(-w / 2, w / 2, 0, d, 0.1, seat),
        box(-w / 2, w / 2, d - 0.2, d, 0.1, h),
        box(-w / 2, -w / 2 + 0.2, 0, d, 0.1, 0.65),
        box(w / 2 - 0.2, w / 2, 0, d, 0.1, 0.65),
    ]
    for x in (-w / 2 + 0.05, w / 2 - 0.05):
        for y in (0.05, d - 0.05):
            parts.append(box(x - 0.04, x + 0.04, y - 0.04, y + 0.04, 0, 0.1))
    return soup(parts)


def split_table(step: float = 0.0):
    """1.2 x 0.8 m, 0.75 m tall; the top is two boards with a 25 cm gap (the right one
    ``step`` metres higher), a rail under the gap, four legs."""
    w, d, h, t, gap = 1.2, 0.8, 0.75, 0.05, 0.25
    parts = [
        box(-w / 2, -gap / 2, 0, d, h - t, h),
        box(gap / 2, w / 2, 0, d, h - t + step, h + step),
        box(-w / 2, w / 2, d / 2 - 0.05, d / 2 + 0.05, h - t - 0.05, h - t),
    ]
    for x in (-w / 2 + 0.05, w / 2 - 0.05):
        for y in (0.05, d - 0.05):
            parts.append(box(x - 0.03, x + 0.03, y - 0.03, y + 0.03, 0, h - t))
    return soup(parts)


def prism_bin(sections: int, radius: float = 0.3, height: float = 0.8, wall: float = 0.02):
    """An open bin: a prism of ``sections`` sides (48: round) with 2 cm walls and floor."""
    outer = trimesh.creation.cylinder(radius=radius, height=height, sections=sections)
    inner = trimesh.creation.cylinder(radius=radius - wall, height=height, sections=sections)
    outer.apply_translation([0, 0, height / 2])
    inner.apply_translation([0, 0, height / 2 + wall])
    return outer.difference(inner)


def l_planter(arm: float = 0.8, thick: float = 0.3, height: float = 0.6, wall: float = 0.03):
    """An L-shaped open planter: two arms ``thick`` wide meeting at a corner."""
    outer = trimesh.boolean.union(
        [box(0, arm, 0, thick, 0, height), box(0, thick, 0, arm, 0, height)]
    )
    inner = trimesh.boolean.union(
        [
            box(wall, arm - wall, wall, thick - wall, wall, height + 0.1),
            box(wall, thick - wall, wall, arm - wall, wall, height + 0.1),
        ]
    )
    return outer.difference(inner)
