"""Mugs, cups and tumblers: a thin revolved wall on a bottom disc, with a handle.

Parts: bottom, wall, handle. Real size (a mug about 9 cm across and 10 cm
tall); metres in the object frame: z up, the handle on the +x side, the cup
centred on the z axis.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["mug"]


def mug(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A mug or cup: a straight (a cup: slightly flared) wall and a C-shaped handle.

    A tumbler or glass has no handle, nor has a cup asked for "without a handle".
    """
    cup = request.variant == "cup"
    handle = request.feature("handles", request.variant != "tumbler")
    dims = resolve(
        request, rng, (0.08, 0.095), (0.08, 0.095), (0.08, 0.09) if cup else (0.095, 0.11),
        round_=True,
    )  # fmt: skip
    r_top, h = dims.width / 2, dims.height
    r_foot = r_top * (uniform(rng, 0.75, 0.85) if cup or not handle else 1.0)
    wall = max(0.004, r_top * 0.08)
    bottom_t = 0.008
    b.cylinder("bottom", r_foot, 0.0, bottom_t)
    b.tube("wall", r_foot, r_top, bottom_t * 0.5, h, wall)
    if handle:
        reach = r_top * uniform(rng, 0.55, 0.7)  # how far it stands out from the wall
        rod = max(0.005, h * 0.06)
        z0, z1 = h * 0.25, h * 0.8
        x_in = r_foot + (r_top - r_foot) * 0.5 - wall / 2  # inside the wall
        x_out = r_top + reach
        b.rod("handle", (x_in, 0.0, z1), (x_out, 0.0, z1), rod)
        b.rod("handle", (x_out, 0.0, z1 + rod), (x_out, 0.0, z0 - rod), rod)
        b.rod("handle", (x_out, 0.0, z0), (x_in, 0.0, z0), rod)
    return dims
