"""Bowls, vases and planters: thin walls revolved from a profile.

Parts: bottom, wall, rim. Sizes sit at the large end of real objects (a bowl
about 0.5 m across) so that a 0.1 m cube grid still shows the shape.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.parametric.storage import square_vessel
from t2a.generators.prompt import ObjectRequest

__all__ = ["bowl", "vase"]


def _shell(
    b: PartsBuilder, radii: np.ndarray, heights: np.ndarray, wall: float, part: str = "wall"
) -> None:
    """A thin revolved wall whose outer surface passes through (radius, z) points."""
    outer = np.column_stack([radii, heights])
    inner = np.column_stack([np.maximum(radii - wall, 1e-3), heights])[::-1]
    b.revolve(part, np.vstack([outer, inner]))


def _finish(b: PartsBuilder, radii: np.ndarray, heights: np.ndarray, wall: float) -> None:
    """Bottom disc under the first profile point and a rim ring on the last one."""
    b.cylinder("bottom", radii[0], 0.0, heights[0])
    r_top, z_top = radii[-1], heights[-1]
    b.tube("rim", r_top + 0.006, r_top + 0.006, z_top, z_top + 0.015, wall + 0.012)


def bowl(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A bowl with rounded sides on a flat bottom; "wide" is broader, "deep" taller."""
    dims = resolve(
        request, rng, (0.44, 0.54), (0.44, 0.54), (0.17, 0.22), round_=True,
        primary="width", depth_is_height=True,
    )  # fmt: skip
    r_top, h = dims.width / 2, dims.height
    r_foot = r_top * uniform(rng, 0.4, 0.55)
    power = uniform(rng, 0.45, 0.7)
    wall = uniform(rng, 0.01, 0.015)
    bottom_t = 0.015
    s = np.linspace(0.0, 1.0, 9)
    heights = bottom_t + s * (h - 0.015 - bottom_t)
    radii = r_foot + (r_top - r_foot) * s**power
    _shell(b, radii, heights, wall)
    _finish(b, radii, heights, wall)
    return dims


def vase(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A vase (belly, neck and lip) or, for a planter, a straight tapered pot (or a box)."""
    planter = request.variant == "planter"
    wall = uniform(rng, 0.008, 0.012)
    bottom_t = 0.015
    if planter and request.shape in ("square", "rectangular"):
        square = request.shape == "square"
        dims = resolve(
            request, rng, (0.45, 0.6) if square else (0.7, 0.9), (0.3, 0.4), (0.3, 0.4),
            round_=square,
        )  # fmt: skip
        rim_h = uniform(rng, 0.015, 0.025)
        square_vessel(b, dims.width, dims.depth, dims.height, wall, bottom_t, rim_h, False)
        return dims
    if planter:
        dims = resolve(request, rng, (0.40, 0.50), (0.40, 0.50), (0.35, 0.45), round_=True)
        r_top = dims.width / 2
        r_base = r_top * uniform(rng, 0.72, 0.85)
        s = np.linspace(0.0, 1.0, 3)
        heights = bottom_t + s * (dims.height - 0.015 - bottom_t)
        radii = r_base + (r_top - r_base) * s
    else:
        dims = resolve(request, rng, (0.30, 0.36), (0.30, 0.36), (0.45, 0.6), round_=True)
        belly = dims.width / 2
        keys_z = np.array([0.0, uniform(rng, 0.3, 0.45), uniform(rng, 0.75, 0.85), 1.0])
        keys_r = belly * np.array(
            [uniform(rng, 0.55, 0.75), 1.0, uniform(rng, 0.4, 0.55), uniform(rng, 0.55, 0.7)]
        )
        s = np.linspace(0.0, 1.0, 13)
        # smooth (cosine) interpolation between the key radii
        k = np.clip(np.searchsorted(keys_z, s, side="right") - 1, 0, len(keys_z) - 2)
        u = (s - keys_z[k]) / (keys_z[k + 1] - keys_z[k])
        u = (1 - np.cos(np.pi * u)) / 2
        radii = keys_r[k] + (keys_r[k + 1] - keys_r[k]) * u
        heights = bottom_t + s * (dims.height - 0.015 - bottom_t)
    _shell(b, radii, heights, wall)
    _finish(b, radii, heights, wall)
    return dims
