"""Lamps: a table lamp (about 0.6 m) or a floor lamp (about 1.6 m) with a shade.

Parts: base, pole, shade (the open shade wall and the spokes holding it).
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.layout import circle_points
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["lamp"]


def _is_floor_lamp(request: ObjectRequest) -> bool:
    if request.variant in ("floor", "table"):
        return request.variant == "floor"
    stated = request.sizes.get("height", request.sizes.get("size"))
    if stated is not None:
        return stated > 1.0
    return request.has("tall")


def lamp(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A lamp: a round base, a pole, and an open shade (round, or square if asked)."""
    floor = _is_floor_lamp(request)
    words = [w for w in request.adjectives if not (floor and w == "tall")]
    req = request.model_copy(update={"adjectives": tuple(words)})
    if floor:
        dims = resolve(req, rng, (0.44, 0.52), (0.44, 0.52), (1.5, 1.7), round_=True)
        base_r = uniform(rng, 0.15, 0.19)
        pole_r = uniform(rng, 0.014, 0.02)
        shade_h = dims.height * uniform(rng, 0.18, 0.22)
    else:
        dims = resolve(req, rng, (0.36, 0.44), (0.36, 0.44), (0.55, 0.7), round_=True)
        base_r = dims.width / 2 * uniform(rng, 0.45, 0.6)
        pole_r = uniform(rng, 0.011, 0.015)
        shade_h = dims.height * uniform(rng, 0.36, 0.42)
    h = dims.height
    r_bottom = dims.width / 2
    r_top = r_bottom * uniform(rng, 0.55, 0.8)
    base_r = min(base_r, r_bottom)
    base_t = uniform(rng, 0.025, 0.04)
    b.frustum("base", base_r, base_r * uniform(rng, 0.8, 0.95), 0.0, base_t)
    shade_z0 = h - shade_h
    # the shade rests on spokes at its bottom rim (a bottom spider): a shade hung from
    # spokes higher up would have to be built from the top down, under what holds it
    hub_z = shade_z0 + 0.005  # the spokes in the same cube layer as the rim
    b.cylinder("pole", pole_r, base_t, hub_z)
    wall = 0.006
    square = request.shape in ("square", "rectangular")
    if square:
        _square_shade(b, r_bottom, r_top, shade_z0, h, wall)
    else:
        b.tube("shade", r_bottom, r_top, shade_z0, h, wall)
    # spokes from the pole top to the shade wall at the same height, four so that
    # the ring stands on them on every side
    frac = (hub_z - shade_z0) / shade_h
    r_at = r_bottom + (r_top - r_bottom) * frac - wall
    for x, y in circle_points(r_at, 4):
        b.rod("shade", (0.0, 0.0, hub_z), (x, y, hub_z), 0.004)
    return dims


def _square_shade(
    b: PartsBuilder, r_bottom: float, r_top: float, z0: float, z1: float, wall: float
) -> None:
    """Four wall boards of a square shade (vertical, as wide as the round one at its bottom)."""
    half = r_bottom
    b.box("shade", (-half, -half, z0), (half, -half + wall, z1))
    b.box("shade", (-half, half - wall, z0), (half, half, z1))
    b.box("shade", (-half, -half, z0), (-half + wall, half, z1))
    b.box("shade", (half - wall, -half, z0), (half, half, z1))
