"""Tables, coffee tables and desks.

Parts: tabletop, leg, apron, base (of a pedestal), shelf (a lower shelf),
stretcher, side and back (a desk's panel ends and modesty panel).
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.layout import circle_points, rectangle_points
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["coffee_table", "desk", "table"]

Range = tuple[float, float]

# variant -> (width, depth, height) ranges for rectangular, and (diameter or side) for round/square
_TABLE_SIZES: dict[str, tuple[Range, Range, Range, Range]] = {
    "dining": ((1.2, 1.6), (0.8, 0.9), (0.72, 0.76), (0.9, 1.2)),
    "side": ((0.45, 0.6), (0.45, 0.6), (0.5, 0.65), (0.45, 0.6)),
    "console": ((1.0, 1.3), (0.3, 0.4), (0.75, 0.82), (0.6, 0.8)),
    "coffee": ((1.0, 1.3), (0.55, 0.7), (0.40, 0.46), (0.8, 1.0)),
    "bar": ((1.2, 1.5), (0.6, 0.75), (1.02, 1.1), (0.6, 0.8)),
}


def _plan_shape(request: ObjectRequest, rng: np.random.Generator, default_square: bool) -> str:
    if request.shape is not None:
        return request.shape
    if default_square:
        return "round" if rng.random() < 0.4 else "square"
    return "rectangular"


def _dims(request: ObjectRequest, rng: np.random.Generator, variant: str, shape: str) -> Dims:
    rect_w, rect_d, height, side = _TABLE_SIZES[variant]
    if shape == "rectangular":
        return resolve(request, rng, rect_w, rect_d, height)
    dims = resolve(request, rng, side, side, height, round_=True)
    return dims


def _top(b: PartsBuilder, shape: str, w: float, d: float, top: float, t: float) -> None:
    if shape == "round":
        b.cylinder("tabletop", w / 2, top - t, top)
    else:
        b.box("tabletop", (-w / 2, -d / 2, top - t), (w / 2, d / 2, top))


def _legs_and_apron(
    b: PartsBuilder,
    rng: np.random.Generator,
    request: ObjectRequest,
    shape: str,
    w: float,
    d: float,
    under: float,
    lower_shelf: bool,
) -> None:
    """Square legs under the top, an apron (frame) joining them, optional lower shelf."""
    n_legs = request.counts.get("legs", 4)
    leg = uniform(rng, 0.045, 0.06) * (1.0 if max(w, d) > 0.7 else 0.8)
    apron_h = uniform(rng, 0.07, 0.1) * (1.0 if under > 0.5 else 0.7)
    apron_t = 0.02
    inset = uniform(rng, 0.03, 0.07)
    if shape == "round":
        r = w / 2 - inset - leg
        points = circle_points(r, n_legs, np.pi / 4 if n_legs == 4 else -np.pi / 2)
        b.tube("apron", r + leg / 2, r + leg / 2, under - apron_h, under, apron_t)
        if lower_shelf:
            z = uniform(rng, 0.1, 0.18)
            b.cylinder("shelf", r + leg / 2, z, z + 0.02)
        if request.feature("stretchers"):
            z = uniform(rng, 0.12, 0.2) + (0.1 if lower_shelf else 0.0)
            b.tube("stretcher", r + leg / 2, r + leg / 2, z - 0.015, z + 0.015, leg)
    else:
        hx, hy = w / 2 - inset - leg / 2, d / 2 - inset - leg / 2
        points = rectangle_points(hx, hy, n_legs)
        z0 = under - apron_h
        b.box("apron", (-hx, -hy - apron_t / 2, z0), (hx, -hy + apron_t / 2, under))
        b.box("apron", (-hx, hy - apron_t / 2, z0), (hx, hy + apron_t / 2, under))
        b.box("apron", (-hx - apron_t / 2, -hy, z0), (-hx + apron_t / 2, hy, under))
        b.box("apron", (hx - apron_t / 2, -hy, z0), (hx + apron_t / 2, hy, under))
        if lower_shelf:
            z = uniform(rng, 0.1, 0.18)
            b.box("shelf", (-hx, -hy, z), (hx, hy, z + 0.02))
        if request.feature("stretchers"):
            z = uniform(rng, 0.12, 0.2) + (0.1 if lower_shelf else 0.0)
            for y in (-hy, hy):
                b.box("stretcher", (-hx, y - 0.015, z - 0.015), (hx, y + 0.015, z + 0.015))
    for x, y in points:
        b.centered_box("leg", (x, y, under / 2), (leg, leg, under))


def _pedestal(
    b: PartsBuilder,
    rng: np.random.Generator,
    w: float,
    d: float,
    under: float,
    shelf: bool = False,
) -> None:
    """One central column ("leg") on a round foot ("base") no wider than the top (``w`` x
    ``d``), with a round shelf if asked."""
    half = min(w, d) / 2
    base_r = min(half, max(0.15, half * uniform(rng, 0.55, 0.7)))
    base_t = uniform(rng, 0.03, 0.05)
    b.frustum("base", base_r, base_r * 0.85, 0.0, base_t)
    col = uniform(rng, 0.045, 0.07)
    b.cylinder("leg", col, base_t, under)
    b.cylinder("apron", min(half * 0.5, col * 2.5), under - 0.03, under)
    if shelf:
        z = max(base_t + 0.05, under * uniform(rng, 0.3, 0.4))
        b.cylinder("shelf", min(half, max(base_r, half * 0.7)), z, z + 0.02)


def _table(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder, variant: str) -> Dims:
    default_square = variant in ("side", "coffee", "bar") and request.variant != "console"
    shape = _plan_shape(request, rng, default_square)
    dims = _dims(request, rng, variant, shape)
    w, d, h = dims.width, dims.depth, dims.height
    if shape == "square":
        d = w if "depth" not in dims.stated else d
    t = uniform(rng, 0.03, 0.045)
    _top(b, shape, w, d, h, t)
    under = h - t
    shelf = request.feature("shelf")
    if shelf is None and request.counts.get("tiers", 1) >= 2:
        shelf = True  # "a two-tier coffee table": a top and a lower shelf
    lower_shelf = bool(shelf) or (shelf is None and variant == "coffee" and rng.random() < 0.4)
    n_legs = request.counts.get("legs")
    want_pedestal = request.feature("pedestal")
    pedestal = n_legs == 1 or bool(want_pedestal)
    free = want_pedestal is None and n_legs is None and not request.feature("stretchers")
    if free and shape == "round" and not lower_shelf:
        pedestal = rng.random() < 0.5
    if pedestal:
        _pedestal(b, rng, w, d, under, lower_shelf)
    else:
        _legs_and_apron(b, rng, request, shape, w, d, under, lower_shelf)
    return dims


def table(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A table: dining (default), side, console or bar height; rectangular, square or round."""
    return _table(request, rng, b, request.variant or "dining")


def coffee_table(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A low coffee table, round or square (rectangular if asked), perhaps with a lower shelf."""
    return _table(request, rng, b, "coffee")


def desk(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A desk: a top on legs with an apron, or on panel ends with a modesty panel at the back."""
    dims = resolve(request, rng, (1.2, 1.5), (0.6, 0.75), (0.73, 0.76))
    w, d, h = dims.width, dims.depth, dims.height
    t = uniform(rng, 0.025, 0.04)
    b.box("tabletop", (-w / 2, -d / 2, h - t), (w / 2, d / 2, h))
    under = h - t
    panels = "legs" not in request.counts and rng.random() < 0.5
    if not panels or request.feature("stretchers"):
        _legs_and_apron(b, rng, request, "rectangular", w, d, under, False)
        return dims
    side_t = uniform(rng, 0.025, 0.04)
    inset = uniform(rng, 0.0, 0.05)
    for x in (-w / 2 + inset, w / 2 - inset - side_t):
        b.box("side", (x, -d / 2 + 0.02, 0.0), (x + side_t, d / 2 - 0.02, under))
    back_h = under * uniform(rng, 0.35, 0.55)
    y = d / 2 - uniform(rng, 0.05, 0.1)
    b.box(
        "back",
        (-w / 2 + inset + side_t, y - 0.018, under - back_h),
        (w / 2 - inset - side_t, y, under),
    )
    return dims
