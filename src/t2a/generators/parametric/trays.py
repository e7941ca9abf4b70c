"""Trays and platters: a flat bottom board with a low rim wall, and handles at the ends.

Parts: bottom, wall, handle. Real size (a serving tray about 45 x 32 cm and
4 cm deep); metres in the object frame: z up, x along the tray (the handles
at -x and +x), y across it, centred on the z axis.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.parametric.storage import square_vessel
from t2a.generators.prompt import ObjectRequest

__all__ = ["tray"]


def tray(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A tray: rectangular, or round when asked (a platter); handles when asked
    ("a serving tray" has them), standing out at both ends within its length.

    A size with no dimension word ("a 40 cm tray") is the length.
    """
    round_ = request.shape == "round"
    dims = resolve(
        request,
        rng,
        (0.4, 0.5),
        (0.28, 0.34),
        (0.035, 0.05),
        round_=round_,
        primary="width",
    )
    w, d, h = dims.width, dims.depth, dims.height
    handles = request.feature("handles", False)
    grip = min(0.05, w * 0.1) if handles else 0.0  # how far each handle stands out
    wall = min(0.012, d * 0.05)
    bottom_t = min(0.012, h * 0.35)
    body = w - 2 * grip
    if round_:
        b.cylinder("bottom", body / 2 - wall / 2, 0.0, bottom_t)
        b.tube("wall", body / 2, body / 2, 0.0, h, wall)
    else:
        square_vessel(b, body, d, h, wall, bottom_t, 0.0, lid=False)
    if handles:
        grip_d = d * uniform(rng, 0.35, 0.45)
        z0 = h * 0.35
        for sign in (-1, 1):
            x_in, x_out = sign * (body / 2 - wall / 2), sign * w / 2
            b.box("handle", (min(x_in, x_out), -grip_d / 2, z0), (max(x_in, x_out), grip_d / 2, h))
    return dims
