"""Cabinets, wardrobes, dressers and kitchen islands: boxes with doors or drawers as panels.

Parts: side, top, bottom, back, shelf (the carcass), door or drawer (front
panels), handle, plinth, and countertop for a kitchen island. Metres in the
object frame: z up, x across the width, y along the depth with the front
(the doors) at -y, centred on the z axis.
"""

from __future__ import annotations

import itertools

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["cabinet"]

#: Variant -> (width, depth, height) ranges in metres.
_SIZES: dict[str | None, tuple[tuple[float, float], ...]] = {
    None: ((0.8, 1.0), (0.4, 0.5), (0.8, 0.95)),
    "wardrobe": ((1.0, 1.2), (0.55, 0.6), (1.8, 2.0)),
    "dresser": ((0.8, 1.0), (0.45, 0.5), (0.8, 1.0)),
    "island": ((1.2, 1.6), (0.8, 0.95), (0.9, 0.92)),
}

FRONT = 0.02  # m, thickness of a door or drawer front
HANDLE_Y = -0.0055  # m, a handle's centre from the front face: it stands out, 2 mm sunk in


def cabinet(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A carcass (sides, top, bottom, back, inner shelves) closed at the front by panels.

    Doors come from the prompt ("3 doors"), else 2 (1 on a narrow cabinet); a
    dresser, or a prompt that asks for drawers, gets a stack of drawer fronts
    ("4 drawers"); a kitchen island has a countertop overhanging its back.
    """
    variant = request.variant if request.variant in _SIZES else None
    dims = resolve(request, rng, *_SIZES[variant])
    w, d, h = dims.width, dims.depth, dims.height
    t = uniform(rng, 0.018, 0.025)
    plinth = uniform(rng, 0.06, 0.1)
    top_z = h
    if variant == "island":
        counter_t = uniform(rng, 0.03, 0.04)
        overhang = d * uniform(rng, 0.2, 0.3)  # stools tuck under the back
        b.box("countertop", (-w / 2, -d / 2, h - counter_t), (w / 2, d / 2, h))
        top_z, body_back = h - counter_t, d / 2 - overhang
    else:
        body_back = d / 2
    front = -d / 2 + FRONT
    b.box("plinth", (-w / 2 + t, front + 0.03, 0.0), (w / 2 - t, body_back - 0.01, plinth))
    for x in (-w / 2, w / 2 - t):
        b.box("side", (x, front, 0.0), (x + t, body_back, top_z))
    b.box("bottom", (-w / 2 + t, front, plinth), (w / 2 - t, body_back, plinth + t))
    if variant != "island":
        b.box("top", (-w / 2, front, top_z - t), (w / 2, body_back, top_z))
    b.box("back", (-w / 2 + t, body_back - 0.01, plinth), (w / 2 - t, body_back, top_z))
    inner = top_z - (variant != "island") * t - plinth - t
    shelves = 0 if variant == "dresser" else max(1, round(inner / 0.4) - 1)
    for z in np.linspace(plinth + t, top_z - t, shelves + 2)[1:-1]:
        b.box("shelf", (-w / 2 + t, front, z), (w / 2 - t, body_back - 0.01, z + t))
    drawers = request.counts.get("drawers")
    if drawers is None and (variant == "dresser" or request.feature("drawers")):
        drawers = int(rng.integers(3, 5))
    gap = 0.004
    handle = (0.12, 0.015, 0.02)  # m, a bar handle's width, depth and height
    if drawers:
        edges = np.linspace(plinth, top_z, drawers + 1)
        for z0, z1 in itertools.pairwise(edges):
            b.box("drawer", (-w / 2 + gap, -d / 2, z0 + gap), (w / 2 - gap, front, z1 - gap))
            b.centered_box("handle", (0.0, HANDLE_Y - d / 2, (z0 + z1) / 2), handle)
        return dims
    if request.feature("doors") is False:
        return dims
    doors = request.counts.get("doors", 1 if w < 0.6 else 2)
    edges = np.linspace(-w / 2, w / 2, doors + 1)
    for i, (x0, x1) in enumerate(itertools.pairwise(edges)):
        b.box("door", (x0 + gap, -d / 2, plinth + gap), (x1 - gap, front, top_z - gap))
        hx = x1 - 0.05 if i % 2 == 0 else x0 + 0.05
        z = plinth + (top_z - plinth) * (0.5 if h > 1.2 else 0.8)
        b.centered_box("handle", (hx, HANDLE_Y - d / 2, z), (handle[1], handle[1], handle[0]))
    return dims
