"""Ladders: two rails and rungs; a step ladder stands as an A-frame.

Parts: rail, rung (and cap, the top of a step ladder). Metres in the object
frame: z up, x across the ladder, y its depth (the climbing side at -y),
centred on the z axis.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["ladder"]

SPACING = 0.28  # m, between rungs, for rungs read from a stated height


def ladder(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A ladder: two rails with rungs about 0.28 m apart ("8 rungs" sets them).

    A straight ladder stands upright, one rail-depth thick; a step ladder is
    an A-frame (front rails with the rungs, back rails, a cap joining them).
    """
    step = request.variant == "step"
    rungs = request.counts.get("rungs", request.counts.get("steps"))
    stated_h = request.sizes.get("height", request.sizes.get("size"))
    if rungs is None and stated_h:
        rungs = max(1, round(stated_h / SPACING) - 1)
    if rungs is None:
        rungs = int(rng.integers(3, 5)) if step else int(rng.integers(5, 8))
    spacing = uniform(rng, 0.26, 0.3)
    h_default = (rungs + 1) * spacing
    depth = (0.06, 0.08) if not step else (0.55, 0.7)
    dims = resolve(request, rng, (0.4, 0.5), depth, (h_default, h_default))
    w, d, h = dims.width, dims.depth, dims.height
    rail = uniform(rng, 0.04, 0.05)
    levels = np.linspace(0.0, h, rungs + 2)[1:-1]
    if not step:
        for x in (-w / 2, w / 2 - rail):
            b.box("rail", (x, -d / 2, 0.0), (x + rail, d / 2, h))
        for z in levels:
            b.box(
                "rung",
                (-w / 2 + rail, -d / 2 + d * 0.2, z - 0.015),
                (w / 2 - rail, d / 2 - d * 0.2, z + 0.015),
            )
        return dims
    r = rail / 2
    cap_t, cap_d = 0.04, min(0.2, d * 0.3)
    top = h - cap_t / 2  # the rails end inside the cap
    b.box("cap", (-w / 2, -cap_d / 2, h - cap_t), (w / 2, cap_d / 2, h))
    for x in (-w / 2 + r, w / 2 - r):
        b.rod("rail", (x, -d / 2 + r, 0.0), (x, -cap_d / 2 + r, top), r)
        b.rod("rail", (x, d / 2 - r, 0.0), (x, cap_d / 2 - r, top), r)
    for z in levels:
        if z > h - cap_t - 0.05:
            continue
        y = -d / 2 + r + (z / top) * (d / 2 - cap_d / 2)
        b.box("rung", (-w / 2 + r, y - 0.05, z - 0.015), (w / 2 - r, y + 0.05, z + 0.015))
    return dims
